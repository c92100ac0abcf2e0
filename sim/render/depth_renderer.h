#pragma once
// Headless depth rendering: renders what a structured-light sensor's camera
// sees (optical-axis depth, the material and incidence angle of the surface)
// and, in a second pass from the projector's pose, whether the projector
// illuminates each point. Two backends give the same view: OpenGL through EGL
// (no display server; a GPU's EGL device, else Mesa's llvmpipe) and a CPU
// rasteriser (one thread, exact inverse depth per triangle plane), which is
// several times faster than llvmpipe on a CPU-only machine.
//
// The world's mesh is built once; pedestrians and the chair's own body move by
// transform. Not thread-safe: one renderer per thread.

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "stack/core/chair_model.h"
#include "stack/core/depth_intrinsics.h"
#include "stack/core/pose.h"
#include "worlds/scenario.h"
#include "worlds/world_geometry.h"

namespace copilot::sim {

// What the camera sees at each pixel (row-major, index v * width + u).
struct RenderedView {
  int width{0};
  int height{0};
  std::vector<float> z_m;                 // optical-axis depth; 0 where nothing is in range
  std::vector<float> inv_z;               // 1 / z_m (1/m), computed without a division; 0 where nothing
  std::vector<std::uint8_t> material;     // worlds::Material + 1; 0 where nothing
  std::vector<std::uint8_t> cos_incidence;  // |cos| of the angle between ray and surface normal, 0..255
  std::vector<std::uint8_t> lit;          // 1 if the projector illuminates the point (after the projector pass)

  // Sizes every buffer for a w x h view (contents unspecified: a backend writes every pixel).
  void resize(int w, int h) {
    width = w;
    height = h;
    const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    z_m.resize(n);
    inv_z.resize(n);
    material.resize(n);
    cos_incidence.resize(n);
    lit.resize(n);
  }
};

enum class EglPlatform { kAuto, kDevice, kSurfaceless };
enum class RenderBackendKind { kAuto, kSoftware, kEgl };

struct RendererOptions {
  // kAuto: the environment variable COPILOT_RENDERER (auto, software, egl) if set, else
  // EGL where it lists a hardware (GPU) device, else the CPU rasteriser.
  RenderBackendKind backend{RenderBackendKind::kAuto};
  // kAuto: a hardware EGL device if there is one, else Mesa surfaceless, else
  // the software device. The environment variable COPILOT_EGL_PLATFORM
  // (auto, device, surfaceless) overrides this field.
  EglPlatform platform{EglPlatform::kAuto};
  double near_m{0.1};
  double far_m{12.0};
  bool glass_visible{false};  // draw glass (the sensor model then drops it); false: see what is behind
};

class DepthRenderer {
 public:
  // Builds the world's mesh and the backend (for EGL: the context, and uploads the mesh).
  // chair: if given, its body (all collision shapes but the depth sensors' own) is drawn at the chair pose.
  // Throws std::runtime_error saying which EGL or GL step failed, or naming a bad COPILOT_RENDERER.
  DepthRenderer(const worlds::Scenario& scenario, const worlds::WorldGeometry& geometry, const ChairModel* chair,
                const RendererOptions& options = {});
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  // "software rasteriser (CPU, one thread)" or
  // "EGL surfaceless: llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6"
  const std::string& description() const;

  // Moves the dynamic parts to time t_s (pedestrians, on their schedule) and the chair to T_world_vehicle.
  void set_time(double t_s);
  // Places the pedestrians (scenario order) where a live simulation has them
  // (PhysicsWorld::pedestrian_positions); from then on set_time leaves them be.
  // Throws std::invalid_argument if the count differs from the scenario's.
  void set_pedestrian_positions(const std::vector<Eigen::Vector2d>& xy_m);
  void set_chair_pose(const Transform3<frame::World, frame::Vehicle>& T_world_vehicle);

  // Renders the camera view. projector_offset_m: the projector's position in
  // the camera's optical frame (a Carmine's is ~7.5 cm along +x); with
  // projector = false the projector pass is skipped and every pixel is lit.
  void render(const Transform3<frame::World, frame::Sensor>& T_world_camera, const DepthIntrinsics& intrinsics,
              const Eigen::Vector3d& projector_offset_m, bool projector, RenderedView& out);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace copilot::sim
