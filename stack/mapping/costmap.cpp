#include "stack/mapping/costmap.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "stack/core/cpu_dispatch.h"
#include "stack/core/simd8.h"
#include "stack/core/yaml_params.h"

namespace copilot {
namespace {

// The local planner's hot loop: the least distance-field value under the outline samples (qx, qy;
// count a multiple of 8) placed in the grid by (x, y) -> (c x - s y + tx, s x + c y + ty), in cell
// units; -1 where a sample falls off the grid. Eight samples at a time, the lookups per lane.
COPILOT_AVX2_CLONE float outline_min_distance(const float* qx, const float* qy, std::size_t count, float c, float s, float tx,
                                              float ty, int n, const float* distance, float none) {
  using namespace simd8;
  const auto nf = static_cast<float>(n);
  VF best = VF{} + none;
  VI off = VI{};
  for (std::size_t i = 0; i < count; i += kLanes) {
    const VF x = load<VF>(qx + i), y = load<VF>(qy + i);
    const VF gx = c * x - s * y + tx, gy = s * x + c * y + ty;
    const VI in = (gx >= 0.0f) & (gy >= 0.0f) & (gx < nf) & (gy < nf);  // false for NaN too
    off |= ~in;
    const VI cell = in ? to_int(gy) * n + to_int(gx) : VI{};
    VF d;
    for (int l = 0; l < kLanes; ++l) d[l] = distance[cell[l]];
    best = vmin(best, d);
  }
  float m = none;
  for (int l = 0; l < kLanes; ++l) {
    if (off[l]) return -1.0f;
    m = std::min(m, best[l]);
  }
  return m;
}

}  // namespace

void load(ParamReader& r, CostmapParams& p) {
  r.field("size_m", p.size_m);
  r.field("resolution_m", p.resolution_m);
  r.field("max_range_m", p.max_range_m);
  r.field("recenter_m", p.recenter_m);
  r.field("margin_m", p.margin_m);
  r.field("decay_m", p.decay_m);
  r.field("hit_weight", p.hit_weight);
  r.field("miss_weight", p.miss_weight);
  r.field("graze_m", p.graze_m);
  r.field("graze_min_hits", p.graze_min_hits);
  r.field("blind_m", p.blind_m);
  r.field("max_log_odds", p.max_log_odds);
  r.field("min_log_odds", p.min_log_odds);
  r.field("occupied_log_odds", p.occupied_log_odds);
  r.field("clear_under_footprint", p.clear_under_footprint);
  r.ensure(p.resolution_m > 0.0 && p.size_m >= 10 * p.resolution_m, "size_m", "must hold at least 10 cells of resolution_m > 0");
  r.ensure(p.size_m / p.resolution_m <= 4000, "size_m", "at most 4000 cells per side");
  r.ensure(p.max_range_m > 0.0 && p.decay_m > 0.0 && p.margin_m >= 0.0, "max_range_m",
           "max_range_m and decay_m must be positive, margin_m not negative");
  r.ensure(p.hit_weight > 0 && p.miss_weight >= 0, "hit_weight", "hit_weight > 0, miss_weight >= 0");
  r.ensure(p.graze_m >= 0.0 && p.graze_min_hits >= 1 && p.graze_min_hits <= 255, "graze_m",
           "graze_m >= 0, graze_min_hits in 1..255");
  r.ensure(p.blind_m >= 0.0 && p.blind_m < p.max_range_m, "blind_m", "must be in [0, max_range_m)");
  r.ensure(p.min_log_odds < 0 && p.max_log_odds > 0 && p.max_log_odds <= 100 && p.min_log_odds >= -100,
           "max_log_odds", "need -100 <= min_log_odds < 0 < max_log_odds <= 100");
  r.ensure(p.occupied_log_odds > 0 && p.occupied_log_odds <= p.max_log_odds, "occupied_log_odds",
           "must be in 1..max_log_odds");
}

RollingCostmap::RollingCostmap(const CostmapParams& params, const Polygon2& footprint)
    : params_(params), footprint_(footprint), footprint_box_(footprint.bounds()) {
  n_ = static_cast<int>(std::lround(params_.size_m / params_.resolution_m));
  assert(n_ >= 10 && !footprint.empty());
  const auto cells = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
  log_odds_.assign(cells, 0);
  seen_.assign(cells, 0);
  presumed_.assign(cells, 0);
  hit_stamp_.assign(cells, 0);
  hit_at_.assign(cells, Eigen::Vector2f(0.5f, 0.5f));
  hits_.assign(cells, 0);
  distance_m_.assign(cells, static_cast<float>(params_.size_m));
  origin_m_ = Eigen::Vector2d::Constant(-0.5 * n_ * params_.resolution_m);
  const AxisBox2 box = footprint.bounds();
  const double half = 0.5 * params_.resolution_m;
  for (double x = box.min_m.x(); x <= box.max_m.x(); x += half) {
    for (double y = box.min_m.y(); y <= box.max_m.y(); y += half) {
      const Eigen::Vector2d q(x, y);
      if (footprint.contains(q) && footprint.boundary_distance_m(q) >= params_.resolution_m) under_.push_back(q);
    }
  }
  // The outline, sampled every 3/4 cell (a point obstacle between two samples is then
  // at most 0.9 cm nearer the outline than the nearer sample says at the 3 cm margin).
  const auto& v = footprint.vertices();
  const double step = 0.75 * params_.resolution_m;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector2d a = v[i], b = v[(i + 1) % v.size()];
    const int k = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int j = 0; j < k; ++j) outline_.push_back(a + (b - a) * (static_cast<double>(j) / k));
  }
  // The same samples as floats for the eight-lane test, padded to a multiple of eight with copies of the first.
  for (std::size_t i = 0; i < outline_.size() || outline_x_.size() % simd8::kLanes != 0; ++i) {
    const Eigen::Vector2d& q = outline_[i < outline_.size() ? i : 0];
    outline_x_.push_back(static_cast<float>(q.x()));
    outline_y_.push_back(static_cast<float>(q.y()));
  }
}

bool RollingCostmap::cell_of(const Eigen::Vector2d& p, int& ix, int& iy) const {
  const Eigen::Vector2d c = (p - origin_m_) / params_.resolution_m;
  if (!(c.x() >= 0.0 && c.y() >= 0.0 && c.x() < n_ && c.y() < n_)) return false;
  ix = static_cast<int>(c.x());
  iy = static_cast<int>(c.y());
  return true;
}

CellState RollingCostmap::cell_state(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= n_ || iy >= n_) return CellState::kUnknown;
  const auto i = static_cast<std::size_t>(index(ix, iy));
  if (presumed_[i]) return CellState::kOccupied;
  if (!seen_[i]) return CellState::kUnknown;
  return occupied(i) ? CellState::kOccupied : CellState::kFree;
}

CellState RollingCostmap::state_at(const Eigen::Vector2d& p) const {
  int ix = 0, iy = 0;
  return cell_of(p, ix, iy) ? cell_state(ix, iy) : CellState::kUnknown;
}

void RollingCostmap::clear() {
  std::fill(log_odds_.begin(), log_odds_.end(), std::int8_t{0});
  std::fill(hits_.begin(), hits_.end(), std::uint8_t{0});
  std::fill(seen_.begin(), seen_.end(), std::uint8_t{0});
  presumed_m_.clear();
  std::fill(presumed_.begin(), presumed_.end(), std::uint8_t{0});
  refresh();
}

void RollingCostmap::recenter(const Eigen::Vector2d& p) {
  const Eigen::Vector2d off = p - centre_m();
  if (std::abs(off.x()) < params_.recenter_m && std::abs(off.y()) < params_.recenter_m) return;
  const int sx = static_cast<int>(std::lround(off.x() / params_.resolution_m));
  const int sy = static_cast<int>(std::lround(off.y() / params_.resolution_m));
  std::vector<std::int8_t> lo(log_odds_.size(), 0);
  std::vector<std::uint8_t> seen(seen_.size(), 0);
  std::vector<Eigen::Vector2f> at(hit_at_.size(), Eigen::Vector2f(0.5f, 0.5f));
  std::vector<std::uint8_t> hits(hits_.size(), 0);
  for (int iy = 0; iy < n_; ++iy) {
    const int oy = iy + sy;
    if (oy < 0 || oy >= n_) continue;
    for (int ix = 0; ix < n_; ++ix) {
      const int ox = ix + sx;
      if (ox < 0 || ox >= n_) continue;
      lo[static_cast<std::size_t>(index(ix, iy))] = log_odds_[static_cast<std::size_t>(index(ox, oy))];
      seen[static_cast<std::size_t>(index(ix, iy))] = seen_[static_cast<std::size_t>(index(ox, oy))];
      at[static_cast<std::size_t>(index(ix, iy))] = hit_at_[static_cast<std::size_t>(index(ox, oy))];
      hits[static_cast<std::size_t>(index(ix, iy))] = hits_[static_cast<std::size_t>(index(ox, oy))];
    }
  }
  log_odds_.swap(lo);
  seen_.swap(seen);
  hit_at_.swap(at);
  hits_.swap(hits);
  std::fill(hit_stamp_.begin(), hit_stamp_.end(), 0u);
  origin_m_ += Eigen::Vector2d(sx, sy) * params_.resolution_m;
  mark_presumed();
}

void RollingCostmap::set_occupied(const Eigen::Vector2d& p, bool occupied) {
  int ix = 0, iy = 0;
  if (!cell_of(p, ix, iy)) return;
  const auto i = static_cast<std::size_t>(index(ix, iy));
  seen_[i] = 1;
  log_odds_[i] = static_cast<std::int8_t>(occupied ? params_.max_log_odds : params_.min_log_odds);
  hits_[i] = occupied ? 255 : 0;
  hit_at_[i] = ((p - origin_m_) / params_.resolution_m - Eigen::Vector2d(ix, iy)).cast<float>();
}

void RollingCostmap::mark_presumed() {
  std::fill(presumed_.begin(), presumed_.end(), std::uint8_t{0});
  for (const Eigen::Vector2d& p : presumed_m_) {
    int ix = 0, iy = 0;
    if (cell_of(p, ix, iy)) presumed_[static_cast<std::size_t>(index(ix, iy))] = 1;
  }
}

void RollingCostmap::set_presumed(const std::vector<Eigen::Vector2d>& points) {
  if (points == presumed_m_) return;
  presumed_m_ = points;
  mark_presumed();
  refresh();
}

void RollingCostmap::mark(int x, int y) {
  if (x < 0 || y < 0 || x >= n_ || y >= n_) return;
  const auto i = static_cast<std::size_t>(index(x, y));
  if (hit_stamp_[i] == scan_) return;  // one hit per cell per scan
  hit_stamp_[i] = scan_;
  seen_[i] = 1;
  if (hits_[i] < 255) ++hits_[i];
  log_odds_[i] = static_cast<std::int8_t>(std::clamp(log_odds_[i] + params_.hit_weight, params_.min_log_odds, params_.max_log_odds));
}

// Bresenham along the ray's cells: misses on the way (and at the end of a free ray), except in
// cells this scan hit, and in occupied cells the ray passes farther than graze_m from their hit.
void RollingCostmap::trace(const RayEnd& ray) {
  const int x0 = ray.x0, y0 = ray.y0, x1 = ray.x, y1 = ray.y;
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int stx = x0 < x1 ? 1 : -1, sty = y0 < y1 ? 1 : -1;
  const float graze = static_cast<float>(params_.graze_m / params_.resolution_m);  // in cells
  const float blind = static_cast<float>(params_.blind_m / params_.resolution_m);
  const Eigen::Vector2f dir = ray.to - ray.from;
  const float len2 = dir.squaredNorm();
  int err = dx + dy;
  int x = x0, y = y0;
  for (;;) {
    const bool last = x == x1 && y == y1;
    if (x >= 0 && y >= 0 && x < n_ && y < n_ && !(last && ray.hit)) {
      const auto i = static_cast<std::size_t>(index(x, y));
      seen_[i] = 1;
      bool clears = hit_stamp_[i] != scan_;
      if (clears && hits_[i] >= params_.graze_min_hits && log_odds_[i] >= params_.occupied_log_odds) {
        const Eigen::Vector2f p = Eigen::Vector2f(static_cast<float>(x), static_cast<float>(y)) + hit_at_[i];
        if ((p - ray.from).squaredNorm() < blind * blind) {
          clears = false;  // in the sensor's blind zone
        } else if (graze > 0.0f && len2 > 0.0f) {
          // The hit's distance from the ray (a segment, in cells).
          const float s = std::clamp((p - ray.from).dot(dir) / len2, 0.0f, 1.0f);
          clears = (ray.from + s * dir - p).norm() <= graze;
        }
      }
      if (clears) {
        log_odds_[i] = static_cast<std::int8_t>(std::clamp(log_odds_[i] - params_.miss_weight, params_.min_log_odds, params_.max_log_odds));
        if (log_odds_[i] < params_.occupied_log_odds) hits_[i] = 0;
      }
    }
    if (last) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += stx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sty;
    }
  }
}

void RollingCostmap::update(const ObstacleScan& scan, const Transform2<frame::Odom, frame::Vehicle>& T) {
  recenter(T.translation_m);
  if (++scan_ == 0) {  // the stamp wrapped (after 4e9 scans): start over
    std::fill(hit_stamp_.begin(), hit_stamp_.end(), 0u);
    scan_ = 1;
  }
  // Rays clipped to the range, as cells; hits first, then the clearing.
  std::vector<RayEnd>& ends = ends_;
  ends.clear();
  for (const ScanRay& ray : scan.rays) {
    const Eigen::Vector2d o = T * ray.origin_m;
    const Eigen::Vector2d oc = (o - origin_m_) / params_.resolution_m;
    Eigen::Vector2d end = T * ray.end_m;
    bool hit = ray.hit;
    const double len = (end - o).norm();
    if (len > params_.max_range_m) {
      end = o + (end - o) * (params_.max_range_m / len);
      hit = false;
    }
    const Eigen::Vector2d ec = (end - origin_m_) / params_.resolution_m;
    ends.push_back({static_cast<int>(std::floor(oc.x())), static_cast<int>(std::floor(oc.y())), static_cast<int>(std::floor(ec.x())),
                    static_cast<int>(std::floor(ec.y())), hit, oc.cast<float>(), ec.cast<float>()});
  }
  for (const RayEnd& c : ends) {
    if (!c.hit) continue;
    mark(c.x, c.y);
    if (c.x >= 0 && c.y >= 0 && c.x < n_ && c.y < n_) {
      hit_at_[static_cast<std::size_t>(index(c.x, c.y))] = c.to - Eigen::Vector2f(static_cast<float>(c.x), static_cast<float>(c.y));
    }
  }
  for (const RayEnd& c : ends) trace(c);
  if (params_.clear_under_footprint) {
    for (const Eigen::Vector2d& q : under_) {
      int ix = 0, iy = 0;
      if (!cell_of(T * q, ix, iy)) continue;
      const auto i = static_cast<std::size_t>(index(ix, iy));
      seen_[i] = 1;
      log_odds_[i] = static_cast<std::int8_t>(params_.min_log_odds);
      hits_[i] = 0;
    }
  }
  refresh();
}

void RollingCostmap::refresh() { field_stale_ = true; }

const float* RollingCostmap::field() const {
  if (!field_stale_) return distance_m_.data();
  field_stale_ = false;
  const auto cells = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
  free_mask_.resize(cells);
  for (std::size_t i = 0; i < cells; ++i) free_mask_[i] = occupied(i) ? 0 : 255;
  // The field depends on the occupied cells alone: most scans of a still or slow scene change none.
  if (free_mask_ == transformed_mask_) return distance_m_.data();
  transformed_mask_.swap(free_mask_);  // free_mask_ is rewritten whole at the next transform
  const cv::Mat free_mask(n_, n_, CV_8U, transformed_mask_.data());
  if (cv::countNonZero(free_mask) == n_ * n_) {  // nothing occupied
    std::fill(distance_m_.begin(), distance_m_.end(), static_cast<float>(params_.size_m));
    return distance_m_.data();
  }
  // Straight into distance_m_ (row-major like the grid: index(ix, iy) = iy n + ix): OpenCV keeps
  // an output of the right size and type, so there is no allocation and no copy.
  cv::Mat dist(n_, n_, CV_32F, distance_m_.data());
  cv::distanceTransform(free_mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  if (dist.data != reinterpret_cast<const std::uint8_t*>(distance_m_.data())) {
    throw std::logic_error("RollingCostmap: OpenCV reallocated the distance field's buffer");
  }
  dist *= static_cast<double>(static_cast<float>(params_.resolution_m));  // cells to metres (the float product)
  return distance_m_.data();
}

double RollingCostmap::distance_m(const Eigen::Vector2d& p) const {
  int ix = 0, iy = 0;
  if (!cell_of(p, ix, iy)) return 0.0;
  return field()[static_cast<std::size_t>(index(ix, iy))];
}

double RollingCostmap::cost_at(const Eigen::Vector2d& p) const {
  const double d = distance_m(p) - 0.5 * params_.resolution_m;  // from the cell's edge, not its centre
  if (d <= params_.margin_m) return 1.0;
  return std::exp(-(d - params_.margin_m) / params_.decay_m);
}

double RollingCostmap::footprint_clearance_m(const Transform2<frame::Odom, frame::Vehicle>& pose) const {
  const double inv = 1.0 / params_.resolution_m;
  const double c = std::cos(pose.yaw_rad) * inv, s = std::sin(pose.yaw_rad) * inv;
  const double tx = (pose.translation_m.x() - origin_m_.x()) * inv, ty = (pose.translation_m.y() - origin_m_.y()) * inv;
  const float best = outline_min_distance(outline_x_.data(), outline_y_.data(), outline_x_.size(), static_cast<float>(c),
                                          static_cast<float>(s), static_cast<float>(tx), static_cast<float>(ty), n_,
                                          field(), static_cast<float>(params_.size_m));
  if (best < 0.0f) return 0.0;  // off the grid: treat as touching
  return std::max(static_cast<double>(best) - 0.5 * params_.resolution_m, 0.0);
}

double RollingCostmap::footprint_distance_vehicle_m(const Eigen::Vector2d& q) const {
  return footprint_.contains(q) ? 0.0 : footprint_.boundary_distance_m(q);
}

std::vector<Eigen::Vector2d> RollingCostmap::surface_points_near(const Transform2<frame::Odom, frame::Vehicle>& pose,
                                                                  double within_m) const {
  const AxisBox2 box = footprint_.transformed(pose).bounds();
  const double r = params_.resolution_m;
  const Eigen::Vector2d lo = ((box.min_m - origin_m_) / r).array().floor() - std::ceil(within_m / r);
  const Eigen::Vector2d hi = ((box.max_m - origin_m_) / r).array().floor() + std::ceil(within_m / r);
  const auto inv = pose.inverse();
  std::vector<Eigen::Vector2d> out;
  for (int iy = std::max(0, static_cast<int>(lo.y())); iy <= std::min(n_ - 1, static_cast<int>(hi.y())); ++iy) {
    for (int ix = std::max(0, static_cast<int>(lo.x())); ix <= std::min(n_ - 1, static_cast<int>(hi.x())); ++ix) {
      const auto i = static_cast<std::size_t>(index(ix, iy));
      if (!seen_occupied(i)) continue;  // a presumed cell's own hit may be stale: its points are below
      const Eigen::Vector2d p = origin_m_ + r * (Eigen::Vector2d(ix, iy) + hit_at_[i].cast<double>());
      if (footprint_distance_vehicle_m(inv * p) < within_m) out.push_back(p);
    }
  }
  for (const Eigen::Vector2d& p : presumed_m_) {
    if (footprint_distance_vehicle_m(inv * p) < within_m) out.push_back(p);
  }
  return out;
}

double RollingCostmap::footprint_distance_m(const Transform2<frame::Odom, frame::Vehicle>& pose,
                                            const std::vector<Eigen::Vector2d>& points) const {
  const auto inv = pose.inverse();
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& p : points) best = std::min(best, footprint_distance_vehicle_m(inv * p));
  return best;
}

bool RollingCostmap::footprint_within_m(const Transform2<frame::Odom, frame::Vehicle>& pose,
                                        const std::vector<Eigen::Vector2d>& points, double d) const {
  const auto inv = pose.inverse();
  for (const Eigen::Vector2d& p : points) {
    const Eigen::Vector2d q = inv * p;
    const Eigen::Vector2d out = (footprint_box_.min_m - q).cwiseMax(q - footprint_box_.max_m).cwiseMax(0.0);
    if (out.squaredNorm() >= d * d) continue;  // the box holds the polygon: at least as far from it
    if (footprint_distance_vehicle_m(q) < d) return true;
  }
  return false;
}

bool RollingCostmap::footprint_collides(const Transform2<frame::Odom, frame::Vehicle>& pose) const {
  return footprint_clearance_m(pose) <= params_.margin_m;
}

double RollingCostmap::footprint_cost(const Transform2<frame::Odom, frame::Vehicle>& pose) const {
  const double d = footprint_clearance_m(pose);
  if (d <= params_.margin_m) return 1.0;
  return std::exp(-(d - params_.margin_m) / params_.decay_m);
}

}  // namespace copilot
