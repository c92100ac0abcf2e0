#pragma once
// Internal to sim/render: what DepthRenderer asks of a backend. Two exist: the
// EGL/OpenGL one (depth_renderer_egl.cpp) and the CPU rasteriser
// (software_rasterizer.cpp); both produce the same RenderedView.

#include <memory>
#include <string>
#include <vector>

#include "sim/render/depth_renderer.h"
#include "sim/render/scene_mesh.h"

namespace copilot::sim {

struct RenderRequest {
  Eigen::Isometry3d T_world_camera{Eigen::Isometry3d::Identity()};  // optical frame: x right, y down, z forward
  DepthIntrinsics intrinsics;
  Eigen::Vector3d projector_offset_m{Eigen::Vector3d::Zero()};  // in the camera's optical frame
  bool projector{true};
  double near_m{0.1};
  double far_m{12.0};
};

// The projector's intrinsics: its field of view is a little wider than the camera's, as on the real sensor.
inline DepthIntrinsics projector_intrinsics(const DepthIntrinsics& camera) {
  DepthIntrinsics p = camera;
  p.fx_px *= 0.9;
  p.fy_px *= 0.9;
  return p;
}

// Shadow test tolerance: a point is lit if its projector depth is within this of the projector's nearest surface.
constexpr float kShadowTolerance_m = 0.01f, kShadowTolerancePerM = 0.02f;
inline float shadow_tolerance_m(float z_projector_m) { return kShadowTolerance_m + kShadowTolerancePerM * z_projector_m; }

class RenderBackend {
 public:
  virtual ~RenderBackend() = default;
  virtual const std::string& description() const = 0;
  // Draws `items` (ranges of the mesh given at construction) and fills `out`.
  virtual void render(const std::vector<DrawItem>& items, const RenderRequest& request, RenderedView& out) = 0;
};

// Throws std::runtime_error saying which EGL or GL step failed.
std::unique_ptr<RenderBackend> make_egl_backend(const SceneMesh& mesh, EglPlatform platform);
std::unique_ptr<RenderBackend> make_software_backend(const SceneMesh& mesh);
// True if EGL lists a hardware (non-software) device; loads no driver context.
bool egl_hardware_device_available();

}  // namespace copilot::sim
