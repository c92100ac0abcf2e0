#include "stack/core/depth_intrinsics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "stack/core/yaml_params.h"

namespace copilot {

std::optional<Eigen::Vector2d> DepthIntrinsics::project(const Eigen::Vector3d& p) const {
  if (p.z() <= 0.0) return std::nullopt;
  const Eigen::Vector2d uv(fx_px * p.x() / p.z() + cx_px, fy_px * p.y() / p.z() + cy_px);
  if (uv.x() < -0.5 || uv.y() < -0.5 || uv.x() > width_px - 0.5 || uv.y() > height_px - 0.5) return std::nullopt;
  return uv;
}

std::optional<Eigen::Vector2d> DepthIntrinsics::project_inside_border(const Eigen::Vector3d& p, double margin_px) const {
  const auto uv = project(p);
  const double b = border_px + margin_px;
  if (!uv || uv->x() < b - 0.5 || uv->y() < b - 0.5 || uv->x() > width_px - b - 0.5 || uv->y() > height_px - b - 0.5) {
    return std::nullopt;
  }
  return uv;
}

Eigen::Vector3d DepthIntrinsics::unproject(double u_px, double v_px) const {
  return {(u_px - cx_px) / fx_px, (v_px - cy_px) / fy_px, 1.0};
}

void load(ParamReader& r, DepthIntrinsics& p) {
  r.field("model", p.model);
  r.field("serial", p.serial, Presence::kRequired);
  r.field("width_px", p.width_px, Presence::kRequired);
  r.field("height_px", p.height_px, Presence::kRequired);
  r.field("hfov_deg", p.hfov_deg);
  r.field("vfov_deg", p.vfov_deg);
  const bool has_fx = r.field("fx_px", p.fx_px);
  const bool has_fy = r.field("fy_px", p.fy_px);
  const bool has_cx = r.field("cx_px", p.cx_px);
  const bool has_cy = r.field("cy_px", p.cy_px);
  r.field("baseline_m", p.baseline_m);
  r.field("border_px", p.border_px);
  r.field("rate_hz", p.rate_hz);
  r.field("min_range_m", p.min_range_m);
  r.field("max_range_m", p.max_range_m);

  r.ensure(p.width_px > 0 && p.width_px <= 4096, "width_px", "must be in 1..4096");
  r.ensure(p.height_px > 0 && p.height_px <= 4096, "height_px", "must be in 1..4096");
  r.ensure(p.hfov_deg > 1.0 && p.hfov_deg < 170.0, "hfov_deg", "must be in (1, 170) degrees");
  r.ensure(p.vfov_deg > 1.0 && p.vfov_deg < 170.0, "vfov_deg", "must be in (1, 170) degrees");
  r.ensure(p.baseline_m > 0.0, "baseline_m", "must be positive");
  r.ensure(p.border_px >= 0 && 4 * p.border_px < std::min(p.width_px, p.height_px), "border_px",
           "must be in 0 .. a quarter of the image's smaller side");
  r.ensure(p.rate_hz > 0.0, "rate_hz", "must be positive");
  r.ensure(p.min_range_m > 0.0 && p.min_range_m < p.max_range_m, "max_range_m",
           "must exceed min_range_m, which must be positive");

  const double deg = std::numbers::pi / 180.0;
  if (!has_fx) p.fx_px = 0.5 * p.width_px / std::tan(0.5 * p.hfov_deg * deg);
  if (!has_fy) p.fy_px = 0.5 * p.height_px / std::tan(0.5 * p.vfov_deg * deg);
  if (!has_cx) p.cx_px = 0.5 * (p.width_px - 1);
  if (!has_cy) p.cy_px = 0.5 * (p.height_px - 1);
  r.ensure(p.fx_px > 0.0, "fx_px", "must be positive");
  r.ensure(p.fy_px > 0.0, "fy_px", "must be positive");
}

}  // namespace copilot
