#include "sim/render/depth_renderer.h"

#include <cstdlib>
#include <stdexcept>

#include "sim/render/render_backend.h"

namespace copilot::sim {
namespace {

RenderBackendKind backend_from_env(RenderBackendKind requested) {
  if (requested != RenderBackendKind::kAuto) return requested;
  const char* env = std::getenv("COPILOT_RENDERER");
  if (!env || !*env) return requested;
  const std::string v = env;
  if (v == "auto") return RenderBackendKind::kAuto;
  if (v == "software") return RenderBackendKind::kSoftware;
  if (v == "egl") return RenderBackendKind::kEgl;
  throw std::runtime_error("COPILOT_RENDERER='" + v + "': expected auto, software or egl");
}

}  // namespace

struct DepthRenderer::Impl {
  RendererOptions options;
  SceneMesh mesh;
  std::unique_ptr<RenderBackend> backend;
  std::vector<worlds::Pedestrian> pedestrians;
  std::vector<Eigen::Isometry3d> pedestrian_models;
  bool live_pedestrians{false};  // placed by set_pedestrian_positions, not by the schedule
  bool has_chair{false};
  Eigen::Isometry3d T_world_vehicle{Eigen::Isometry3d::Identity()};
  std::vector<DrawItem> items;  // reused per frame

  void set_time(double t_s) {
    if (live_pedestrians) return;
    pedestrian_models.clear();
    for (const auto& p : pedestrians) pedestrian_models.push_back(pedestrian_model(p, worlds::pedestrian_position(p, t_s)));
  }

  static Eigen::Isometry3d pedestrian_model(const worlds::Pedestrian& p, const Eigen::Vector2d& xy) {
    Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
    M.translate(Eigen::Vector3d(xy.x(), xy.y(), 0.5 * p.height_m));
    return M;
  }

  // The world (opaque, glass if drawn), the pedestrians (the unit cylinder, scaled) and the chair.
  void build_items() {
    items.clear();
    items.push_back({0, mesh.opaque_count, Eigen::Matrix4d::Identity()});
    if (options.glass_visible && mesh.glass_count > 0) {
      items.push_back({mesh.opaque_count, mesh.glass_count, Eigen::Matrix4d::Identity()});
    }
    for (std::size_t i = 0; i < pedestrian_models.size(); ++i) {
      Eigen::Matrix4d M = pedestrian_models[i].matrix();
      M.block<3, 3>(0, 0) *= Eigen::DiagonalMatrix<double, 3>(pedestrians[i].radius_m, pedestrians[i].radius_m,
                                                               pedestrians[i].height_m);
      items.push_back({mesh.cylinder_first, mesh.cylinder_count, M});
    }
    if (has_chair && mesh.chair_count > 0) items.push_back({mesh.chair_first, mesh.chair_count, T_world_vehicle.matrix()});
  }
};

DepthRenderer::DepthRenderer(const worlds::Scenario& scenario, const worlds::WorldGeometry& geometry,
                             const ChairModel* chair, const RendererOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.options = options;
  m.mesh = build_scene_mesh(geometry, chair);
  m.has_chair = chair != nullptr;
  m.pedestrians = scenario.pedestrians;
  RenderBackendKind kind = backend_from_env(options.backend);
  if (kind == RenderBackendKind::kAuto) {
    kind = egl_hardware_device_available() ? RenderBackendKind::kEgl : RenderBackendKind::kSoftware;
  }
  m.backend = kind == RenderBackendKind::kEgl ? make_egl_backend(m.mesh, options.platform) : make_software_backend(m.mesh);
  m.set_time(0.0);
}

DepthRenderer::~DepthRenderer() = default;

const std::string& DepthRenderer::description() const { return impl_->backend->description(); }

void DepthRenderer::set_time(double t_s) { impl_->set_time(t_s); }

void DepthRenderer::set_pedestrian_positions(const std::vector<Eigen::Vector2d>& xy_m) {
  if (xy_m.size() != impl_->pedestrians.size()) {
    throw std::invalid_argument("depth renderer: " + std::to_string(xy_m.size()) + " pedestrian positions for " +
                                std::to_string(impl_->pedestrians.size()) + " pedestrians");
  }
  impl_->live_pedestrians = true;
  impl_->pedestrian_models.clear();
  for (std::size_t i = 0; i < xy_m.size(); ++i) {
    impl_->pedestrian_models.push_back(Impl::pedestrian_model(impl_->pedestrians[i], xy_m[i]));
  }
}

void DepthRenderer::set_chair_pose(const Transform3<frame::World, frame::Vehicle>& T) { impl_->T_world_vehicle = T.iso; }

void DepthRenderer::render(const Transform3<frame::World, frame::Sensor>& T_world_camera, const DepthIntrinsics& in,
                           const Eigen::Vector3d& projector_offset_m, bool projector, RenderedView& out) {
  Impl& m = *impl_;
  m.build_items();
  RenderRequest req;
  req.T_world_camera = T_world_camera.iso;
  req.intrinsics = in;
  req.projector_offset_m = projector_offset_m;
  req.projector = projector;
  req.near_m = m.options.near_m;
  req.far_m = m.options.far_m;
  m.backend->render(m.items, req, out);
}

}  // namespace copilot::sim
