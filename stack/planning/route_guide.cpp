#include "stack/planning/route_guide.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "stack/core/yaml_params.h"

namespace copilot {

void load(ParamReader& r, RouteGuideParams& p) {
  r.field("enabled", p.enabled);
  r.field("clearance_m", p.clearance_m);
  r.field("penalty", p.penalty);
  r.field("decay_m", p.decay_m);
  r.field("carrot_max_m", p.carrot_max_m);
  r.field("before_sill_m", p.before_sill_m);
  r.ensure(p.clearance_m > 0.0, "clearance_m", "must be positive");
  r.ensure(p.penalty >= 0.0, "penalty", "must not be negative");
  r.ensure(p.decay_m > 0.0, "decay_m", "must be positive");
  r.ensure(p.carrot_max_m > 0.0, "carrot_max_m", "must be positive");
  r.ensure(p.before_sill_m >= 0.0, "before_sill_m", "must not be negative");
}

namespace {
// A cell nearer an obstacle than the clearance may be crossed only this near the chair, at this
// many times the cost (the chair standing beside a wall has a way out); one within kTouching_m
// of an obstacle's edge never.
constexpr double kNearChair_m = 0.3;
constexpr double kInsideFactor = 50.0;
constexpr double kTouching_m = 0.05;
// The search goes this far (in cost, ~metres in the open) past the chair's cell: a trajectory
// ends at most 0.8 m from the chair (2 s at 0.4 m/s).
constexpr float kBeyond = 3.0f;
constexpr double kReach_m = 2.0;
}  // namespace

bool RouteGuide::build(const RollingCostmap& costmap, const Eigen::Vector2d& goal, const Eigen::Vector2d& from,
                       const RouteGuideParams& params) {
  valid_ = false;
  route_.clear();
  n_ = costmap.cells();
  resolution_m_ = costmap.params().resolution_m;
  origin_m_ = costmap.origin_m();
  const auto n = static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_);
  const auto idx = [this](int ix, int iy) { return static_cast<std::size_t>(iy) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(ix); };
  const auto centre = [&](int ix, int iy) -> Eigen::Vector2d { return origin_m_ + resolution_m_ * Eigen::Vector2d(ix + 0.5, iy + 0.5); };
  const auto cell_of = [&](const Eigen::Vector2d& p, int& ix, int& iy) {
    ix = static_cast<int>(std::floor((p.x() - origin_m_.x()) / resolution_m_));
    iy = static_cast<int>(std::floor((p.y() - origin_m_.y()) / resolution_m_));
    return ix >= 0 && iy >= 0 && ix < n_ && iy < n_;
  };
  int gx = 0, gy = 0, fx = 0, fy = 0;
  if (!cell_of(goal, gx, gy) || !cell_of(from, fx, fy)) return false;

  // Per cell, computed when the search first reaches it: its clearance, and from it the factor
  // on a step's length (infinite: impassable).
  const auto clearance_at = [&](int ix, int iy) {
    return static_cast<float>(costmap.distance_m(centre(ix, iy)) - 0.5 * resolution_m_);  // to the obstacle cell's edge
  };
  const float unset = -1.0f;
  factor_.assign(n, unset);
  // Only within kReach_m of the straight line from the chair to the goal: a way round a leaf
  // or a table runs near it, and a route farther out would be no detour to follow.
  const Eigen::Vector2d chord = goal - from;
  const double chord_sq = std::max(chord.squaredNorm(), 1e-12);
  const auto within_reach = [&](int ix, int iy) {
    const Eigen::Vector2d c = centre(ix, iy);
    const double t = std::clamp((c - from).dot(chord) / chord_sq, 0.0, 1.0);
    return (c - from - t * chord).squaredNorm() <= kReach_m * kReach_m;
  };
  const auto factor = [&](int ix, int iy) {
    float& f = factor_[idx(ix, iy)];
    if (f != unset) return f;
    if (!within_reach(ix, iy)) return f = std::numeric_limits<float>::infinity();
    const double d = clearance_at(ix, iy);
    double k = 1.0 + params.penalty * std::exp(-std::max(d - params.clearance_m, 0.0) / params.decay_m);
    // Nearer an obstacle than the clearance: impassable, but round the chair itself (it may
    // stand there, beside a wall) at a heavy cost, so that the route starts where it stands.
    const bool near_chair = (centre(ix, iy) - from).norm() <= kNearChair_m;
    if (d < params.clearance_m) k = near_chair ? k * kInsideFactor : std::numeric_limits<double>::infinity();
    f = d < kTouching_m ? std::numeric_limits<float>::infinity() : static_cast<float>(k);
    return f;
  };

  // Dijkstra from the goal, 8-connected; a step costs its length times the mean of its two
  // cells' factors. It stops kBeyond past the chair's own cost: the planner reads the function
  // only where a trajectory can end, a horizon's travel from the chair.
  cost_.assign(n, std::numeric_limits<float>::infinity());
  // The open set: a min-heap on the reused open_ (no allocation once it has grown).
  open_.clear();
  const auto push = [&](float c, std::size_t i) {
    open_.push_back({c, i});
    std::push_heap(open_.begin(), open_.end(), std::greater<>{});
  };
  const std::size_t g = idx(gx, gy), f0 = idx(fx, fy);
  cost_[g] = 0.0f;
  push(0.0f, g);
  constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float diag = static_cast<float>(resolution_m_ * std::sqrt(2.0)), straight = static_cast<float>(resolution_m_);
  float limit = std::numeric_limits<float>::infinity();
  while (!open_.empty()) {
    std::pop_heap(open_.begin(), open_.end(), std::greater<>{});
    const auto [c, i] = open_.back();
    open_.pop_back();
    if (c > cost_[i]) continue;
    if (c > limit) break;
    if (i == f0) limit = c + kBeyond;
    const int ix = static_cast<int>(i % static_cast<std::size_t>(n_)), iy = static_cast<int>(i / static_cast<std::size_t>(n_));
    const float fi = factor(ix, iy);
    for (int k = 0; k < 8; ++k) {
      const int jx = ix + kDx[k], jy = iy + kDy[k];
      if (jx < 0 || jy < 0 || jx >= n_ || jy >= n_) continue;
      const float fj = factor(jx, jy);
      if (!std::isfinite(fj)) continue;
      const std::size_t j = idx(jx, jy);
      const float step = (k < 4 ? straight : diag) * 0.5f * (fi + fj);
      if (c + step < cost_[j]) {
        cost_[j] = c + step;
        push(cost_[j], j);
      }
    }
  }
  if (!std::isfinite(cost_[f0])) return false;

  // The route: steepest descent from the chair's cell.
  route_.push_back(from);
  double along = 0.0;
  int ix = fx, iy = fy;
  while (along < params.carrot_max_m && !(ix == gx && iy == gy)) {
    int bx = ix, by = iy;
    float best = cost_[idx(ix, iy)];
    for (int k = 0; k < 8; ++k) {
      const int jx = ix + kDx[k], jy = iy + kDy[k];
      if (jx < 0 || jy < 0 || jx >= n_ || jy >= n_) continue;
      const float cj = cost_[idx(jx, jy)];
      if (cj < best) {
        best = cj;
        bx = jx;
        by = jy;
      }
    }
    if (bx == ix && by == iy) break;  // (cannot happen on a Dijkstra field; guards the loop)
    along += resolution_m_ * std::hypot(bx - ix, by - iy);
    ix = bx;
    iy = by;
    route_.push_back(centre(ix, iy));
  }
  // The carrot: the farthest route point the chair sees in a straight line, every sample of it
  // at least the clearance off obstacles (near the chair, where it may stand nearer, as clear as
  // the chair's own cell).
  const float need = static_cast<float>(params.clearance_m), need_near = std::min(need, clearance_at(fx, fy));
  const auto in_sight = [&](const Eigen::Vector2d& q) {
    const double len = (q - from).norm();
    const int samples = std::max(1, static_cast<int>(std::ceil(len / (0.5 * resolution_m_))));
    for (int s = 1; s <= samples; ++s) {
      int sx = 0, sy = 0;
      const Eigen::Vector2d at = from + (q - from) * (static_cast<double>(s) / samples);
      if (!cell_of(at, sx, sy)) return false;
      if (clearance_at(sx, sy) < ((at - from).norm() <= kNearChair_m ? need_near : need)) return false;
    }
    return true;
  };
  // (None in sight: ~0.2 m on. No route point past the chair's: it stands in the goal's cell.)
  carrot_ = route_.size() > 1 ? route_[std::min<std::size_t>(4, route_.size() - 1)] : goal;
  for (std::size_t k = route_.size(); k-- > 1;) {
    if (in_sight(route_[k])) {
      carrot_ = route_[k];
      break;
    }
  }
  valid_ = true;
  return true;
}

double RouteGuide::cost_to_go(const Eigen::Vector2d& p) const {
  if (!valid_) return kUnreachable;
  const double gx = (p.x() - origin_m_.x()) / resolution_m_ - 0.5, gy = (p.y() - origin_m_.y()) / resolution_m_ - 0.5;
  const int x0 = static_cast<int>(std::floor(gx)), y0 = static_cast<int>(std::floor(gy));
  const auto at = [&](int ix, int iy) {
    if (ix < 0 || iy < 0 || ix >= n_ || iy >= n_) return kUnreachable;
    return static_cast<double>(cost_[static_cast<std::size_t>(iy) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(ix)]);
  };
  const double c00 = at(x0, y0), c10 = at(x0 + 1, y0), c01 = at(x0, y0 + 1), c11 = at(x0 + 1, y0 + 1);
  if (std::isfinite(c00) && std::isfinite(c10) && std::isfinite(c01) && std::isfinite(c11)) {
    const double tx = gx - x0, ty = gy - y0;
    return (1 - ty) * ((1 - tx) * c00 + tx * c10) + ty * ((1 - tx) * c01 + tx * c11);
  }
  // Beside an impassable cell: the cell p lies in.
  return at(static_cast<int>(std::floor(gx + 0.5)), static_cast<int>(std::floor(gy + 0.5)));
}

}  // namespace copilot
