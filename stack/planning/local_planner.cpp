#include "stack/planning/local_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stack/core/yaml_params.h"

namespace copilot {

void load(ParamReader& r, LocalPlannerParams& p) {
  r.field("v_min_mps", p.v_min_mps);
  r.field("v_max_mps", p.v_max_mps);
  r.field("w_max_rps", p.w_max_rps);
  r.field("acc_mps2", p.acc_mps2);
  r.field("acc_rps2", p.acc_rps2);
  r.field("period_s", p.period_s);
  r.field("v_samples", p.v_samples);
  r.field("w_samples", p.w_samples);
  r.field("horizon_s", p.horizon_s);
  r.field("goal_margin_m", p.goal_margin_m);
  r.field("step_s", p.step_s);
  r.field("check_spacing_m", p.check_spacing_m);
  r.field("check_angle_rad", p.check_angle_rad);
  r.field("w_obst", p.w_obst);
  r.field("w_goal", p.w_goal);
  r.field("w_path", p.w_path);
  r.field("w_heading", p.w_heading);
  r.field("lookahead_m", p.lookahead_m);
  r.field("lookahead_per_offset", p.lookahead_per_offset);
  r.field("c_max", p.c_max);
  r.field("escape_gain_m", p.escape_gain_m);
  r.field("escape_exact_m", p.escape_exact_m);
  r.field("spot_turn_gain_rad", p.spot_turn_gain_rad);
  r.field("brake_fallback", p.brake_fallback);
  r.field("w_route", p.w_route);
  r.ensure(p.v_min_mps >= 0.0 && p.v_max_mps >= p.v_min_mps, "v_max_mps", "need 0 <= v_min_mps <= v_max_mps");
  r.ensure(p.w_max_rps >= 0.0, "w_max_rps", "must not be negative");
  r.ensure(p.acc_mps2 > 0.0 && p.acc_rps2 > 0.0 && p.period_s > 0.0, "acc_mps2", "acc_mps2, acc_rps2 and period_s must be positive");
  r.ensure(p.v_samples >= 1 && p.w_samples >= 1 && p.v_samples * p.w_samples <= 100000, "v_samples",
           "v_samples and w_samples must be >= 1 (at most 100000 trajectories)");
  r.ensure(p.horizon_s > 0.0 && p.step_s > 0.0 && p.step_s <= p.horizon_s, "step_s", "need 0 < step_s <= horizon_s");
  r.ensure(p.lookahead_m > 0.0, "lookahead_m", "must be positive");
  r.ensure(p.goal_margin_m >= 0.0, "goal_margin_m", "must not be negative");
  r.ensure(p.escape_gain_m >= 0.0, "escape_gain_m", "must not be negative");
  r.ensure(p.escape_exact_m >= 0.0 && p.escape_exact_m <= 0.5, "escape_exact_m", "must be in 0 .. 0.5 m");
  r.ensure(p.spot_turn_gain_rad >= 0.0, "spot_turn_gain_rad", "must not be negative");
  r.ensure(p.w_route >= 0.0, "w_route", "must not be negative");
  r.ensure(p.check_spacing_m > 0.0 && p.check_angle_rad > 0.0, "check_spacing_m", "check_spacing_m and check_angle_rad must be positive");
}

namespace {

// Samples n values evenly over [lo, hi] (one value: the middle).
double sample(double lo, double hi, int i, int n) { return n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * i / (n - 1); }

// Moves q along the constant-(v, w) arc for dt: to its chord's end at the mid heading (the chord
// taken as long as the arc, v dt).
void advance(Transform2<frame::Odom, frame::Vehicle>& q, double v, double w, double dt) {
  const double mid = q.yaw_rad + 0.5 * w * dt;
  q.translation_m += v * dt * Eigen::Vector2d(std::cos(mid), std::sin(mid));
  q.yaw_rad = wrap_angle(q.yaw_rad + w * dt);
}

// A trajectory's speed profile: from v0, down (at acc) to v_end, then v_end (a constant arc:
// v0 = v_end). Distance covered by time t.
struct SpeedProfile {
  double v0{0.0}, v_end{0.0}, acc{1.0};
  double distance(double t) const {
    const double t_brake = std::min(t, (v0 - v_end) / acc);
    return v0 * t_brake - 0.5 * acc * t_brake * t_brake + v_end * (t - t_brake);
  }
  // The time at which distance d is covered (d no more than the distance at infinity).
  double time_for(double d) const {
    const double t_brake = (v0 - v_end) / acc, d_brake = distance(t_brake);
    if (d <= d_brake) return (v0 - std::sqrt(std::max(v0 * v0 - 2.0 * acc * d, 0.0))) / acc;
    return v_end > 0.0 ? t_brake + (d - d_brake) / v_end : t_brake;
  }
};

}  // namespace

Eigen::Vector2d LocalPlanner::carrot(const DoorPath& path, const Eigen::Vector2d& e) const {
  // The carrot runs ahead on the centreline, farther when the chair is far off it, so that it
  // joins the centreline at a shallow angle well before the door.
  const double ahead = std::max(params_.lookahead_m, params_.lookahead_per_offset * std::abs(path.lateral_m(e)));
  return path.centre_m + (path.past_sill_m(e) + ahead) * path.normal;
}

PlanResult LocalPlanner::plan(const RollingCostmap& costmap, const DoorPath& path,
                              const Transform2<frame::Odom, frame::Vehicle>& pose, const VelocityCommand& current,
                              const RouteGuide* guide) const {
  const LocalPlannerParams& p = params_;
  // The dynamic window: what one period's acceleration reaches, inside the sample limits.
  const double v_lo = std::clamp(current.v_mps - p.acc_mps2 * p.period_s, p.v_min_mps, p.v_max_mps);
  const double v_hi = std::clamp(current.v_mps + p.acc_mps2 * p.period_s, p.v_min_mps, p.v_max_mps);
  const double w_lo = std::clamp(current.w_rps - p.acc_rps2 * p.period_s, -p.w_max_rps, p.w_max_rps);
  const double w_hi = std::clamp(current.w_rps + p.acc_rps2 * p.period_s, -p.w_max_rps, p.w_max_rps);
  const int max_steps = std::max(1, static_cast<int>(std::lround(p.horizon_s / p.step_s)));
  // A trajectory runs for the horizon, or until it has covered the way left to the goal (plus a
  // margin): the chair stops there, so what lies beyond (a corridor's far wall) does not matter.
  const double to_goal = std::max(path.remaining_m(pose.translation_m), 0.0) + p.goal_margin_m;
  const auto horizon_for = [&](const SpeedProfile& s) {
    return s.distance(p.horizon_s) > to_goal ? s.time_for(to_goal) : p.horizon_s;
  };
  // Fewer footprint checks on short, straight trajectories: every check_spacing_m or check_angle_rad.
  // The steps are even in time, so a braking trajectory's are counted at its starting speed (its
  // first step is the longest): at most check_spacing_m each.
  const auto steps_for = [&](const SpeedProfile& s, double w, double horizon) {
    const double n = std::max(s.v0 * horizon / p.check_spacing_m, std::abs(w) * horizon / p.check_angle_rad);
    return std::clamp(static_cast<int>(std::ceil(n)), 1, max_steps);
  };
  // Moves q from the trajectory's time t0 on by dt (braking: at the profile's mean speed over it).
  const auto move = [](Transform2<frame::Odom, frame::Vehicle>& q, const SpeedProfile& s, double w, double t0, double dt) {
    advance(q, s.v0 == s.v_end || dt <= 0.0 ? s.v0 : (s.distance(t0 + dt) - s.distance(t0)) / dt, w, dt);
  };

  // Standing within the margin already: only trajectories that ease out of it (escape_gain_m).
  const double clearance_now = costmap.footprint_clearance_m(pose);
  // (Not where it touches: clearance 0 cannot tell touching from overlapping.)
  const bool escaping = p.escape_gain_m > 0.0 && clearance_now > 0.0 && clearance_now <= costmap.params().margin_m;
  // ... and by the exact distance to where the surfaces near it now were seen (escape_exact_m;
  // paper_00142 of closed-loop seed 9 slid on at 0.4 m/s with its outline one cell from a leaf's
  // end and touched it with a drive wheel: the leaf's last 4.5 cm were never hit).
  std::vector<Eigen::Vector2d> near;
  double exact_floor = 0.0;
  const double cell_diagonal = std::sqrt(2.0) * costmap.params().resolution_m;
  if (escaping && p.escape_exact_m > 0.0) {
    near = costmap.surface_points_near(pose, p.escape_exact_m + costmap.params().resolution_m);
    exact_floor = std::min(costmap.footprint_distance_m(pose, near), p.escape_exact_m) - 1e-4;
  }

  PlanResult best;
  best.cost = std::numeric_limits<double>::infinity();
  VelocityCommand best_cmd;
  SpeedProfile best_profile;
  // The heading error to the carrot (the route's, on a detour) at the end of a trajectory ending
  // at e with heading yaw.
  const bool detour = guide != nullptr && guide->valid();
  const auto heading_error = [&](const Eigen::Vector2d& e, double yaw) {
    const Eigen::Vector2d to_carrot = (detour ? guide->carrot() : carrot(path, e)) - e;
    return std::abs(wrap_angle(std::atan2(to_carrot.y(), to_carrot.x()) - yaw));
  };
  // A spot turn must end at least spot_turn_gain_rad nearer the carrot's bearing than this.
  const double spot_turn_limit = heading_error(pose.translation_m, pose.yaw_rad) - p.spot_turn_gain_rad;
  // Each trajectory's end terms first (cheap), then its footprint checks only if it can still
  // beat the best so far: C_obst >= 0 only adds, so this prunes without changing the choice.
  std::vector<Transform2<frame::Odom, frame::Vehicle>> poses(static_cast<std::size_t>(max_steps));
  // A trajectory: speed profile s (a constant arc, or braking), turn rate w, the command it issues.
  const auto consider = [&](const SpeedProfile& s, double w, const VelocityCommand& command, bool spot_turn) {
    ++best.evaluated;
    Transform2<frame::Odom, frame::Vehicle> q = pose;
    const double horizon = horizon_for(s);
    const int steps = steps_for(s, w, horizon);
    const double dt = horizon / steps;
    for (int k = 0; k < steps; ++k) {
      move(q, s, w, k * dt, dt);
      poses[static_cast<std::size_t>(k)] = q;
    }
    const Eigen::Vector2d e = q.translation_m;
    const double remaining = path.remaining_m(e);
    const double lateral = path.lateral_m(e);
    const double heading_err = heading_error(e, q.yaw_rad);
    if (spot_turn && heading_err > spot_turn_limit) {
      ++best.discarded;  // no progress: not a move at all
      return;
    }
    const double progress = detour ? p.w_route * guide->cost_to_go(e)
                                   : p.w_goal * std::max(remaining, 0.0) + p.w_path * std::abs(lateral);
    const auto total = [&](double c_obst) { return p.w_obst * c_obst + progress + p.w_heading * heading_err; };
    if (total(0.0) >= best.cost) {
      ++best.pruned;
      return;
    }
    double c_obst = 0.0;
    bool discarded = false, pruned = false;
    if (escaping) {
      c_obst = p.c_max;
      if (total(c_obst) >= best.cost) {
        ++best.pruned;
        return;
      }
      // Checked every centimetre of travel and every 0.01 rad of turn: this close to an
      // obstacle, the 5 cm / 0.08 rad spacing of the ordinary checks could step over a cell.
      const int fine = std::max(1, static_cast<int>(std::ceil(std::max(s.v0 * horizon / 0.01, std::abs(w) * horizon / 0.01))));
      Transform2<frame::Odom, frame::Vehicle> f = pose;
      const double fdt = horizon / fine;
      for (int k = 0; k < fine && !discarded; ++k) {
        move(f, s, w, k * fdt, fdt);
        const double d = costmap.footprint_clearance_m(f);
        // (The exact distance is at least the cells' less a cell's diagonal: no need to look.)
        discarded = d < clearance_now || (k + 1 == fine && d < clearance_now + p.escape_gain_m) ||
                    (d - cell_diagonal < exact_floor && costmap.footprint_within_m(f, near, exact_floor));
      }
    } else {
      for (int k = 0; k < steps; ++k) {
        c_obst = std::max(c_obst, costmap.footprint_cost(poses[static_cast<std::size_t>(k)]));
        if (c_obst > p.c_max) {
          discarded = true;
          break;
        }
        if (total(c_obst) >= best.cost) {
          pruned = true;
          break;
        }
      }
    }
    if (discarded) {
      ++best.discarded;
      return;
    }
    if (pruned) {
      ++best.pruned;
      return;
    }
    const double c = total(c_obst);
    if (c < best.cost) {
      best.cost = c;
      best.obstacle_cost = c_obst;
      best_cmd = command;
      best_profile = s;
      best.valid = true;
    }
  };
  const auto arc = [&](double v) { return SpeedProfile{v, v, p.acc_mps2}; };
  for (int iv = 0; iv < p.v_samples; ++iv) {
    const double v = sample(v_lo, v_hi, iv, p.v_samples);
    for (int iw = 0; iw < p.w_samples; ++iw) {
      const double w = sample(w_lo, w_hi, iw, p.w_samples);
      consider(arc(v), w, {v, w}, false);
    }
  }
  // Turns on the spot, when the chair can stop within the period (and the samples above do not
  // already hold v = 0).
  if (p.spot_turn_gain_rad > 0.0 && v_lo > 0.0 && std::abs(current.v_mps) <= p.acc_mps2 * p.period_s + 1e-9) {
    for (int iw = 0; iw < p.w_samples; ++iw) {
      const double w = sample(w_lo, w_hi, iw, p.w_samples);
      if (std::abs(w) > 1e-6) consider(arc(0.0), w, {0.0, w}, true);
    }
  }
  // Nothing admissible at speed: the same turns, braking to v_min_mps from the speed the chair
  // has (not clamped to v_max_mps: an overshoot brakes from where it is). Not to a standstill
  // (v_min_mps 0): that trajectory would go on turning on the spot, past spot_turn_gain_rad's rule.
  if (!best.valid && p.brake_fallback && p.v_min_mps > 0.0 && v_lo > p.v_min_mps) {
    const SpeedProfile braking{current.v_mps, p.v_min_mps, p.acc_mps2};
    for (int iw = 0; iw < p.w_samples; ++iw) {
      const double w = sample(w_lo, w_hi, iw, p.w_samples);
      consider(braking, w, {v_lo, w}, false);
    }
    best.braking = best.valid;
  }
  if (!best.valid) return best;
  best.command = best_cmd;
  Transform2<frame::Odom, frame::Vehicle> q = pose;
  best.trajectory.reserve(static_cast<std::size_t>(max_steps) + 1);
  best.trajectory.push_back(q);
  for (int k = 0; k < max_steps; ++k) {
    move(q, best_profile, best_cmd.w_rps, k * p.step_s, p.step_s);
    best.trajectory.push_back(q);
  }
  return best;
}

}  // namespace copilot
