#pragma once
// The local planner (CoPilot §5.2): (v, w) pairs sampled inside the dynamic
// window that the acceleration limits allow over one planning period, each
// forward-simulated with the chair's polygon footprint over a horizon and
// scored C = C_obst + C_goal + C_path (eq. 6); trajectories whose obstacle cost
// passes C_max (a footprint touching an obstacle) are discarded; the cheapest
// one is issued. From standstill it may also turn on the spot towards the
// centreline (spot_turn_gain_rad); where nothing is admissible at speed, the
// window's turns are tried again braking (brake_fallback). None left: stop.

#include <vector>

#include "stack/core/pose.h"
#include "stack/mapping/costmap.h"
#include "stack/planning/door_path.h"
#include "stack/planning/route_guide.h"

namespace copilot {

class ParamReader;

struct LocalPlannerParams {
  double v_min_mps{0.1};        // forward speed range of the samples
  double v_max_mps{0.4};
  double w_max_rps{0.3};        // turn rate range: -w_max .. w_max
  double acc_mps2{0.5};         // linear acceleration limit (comfort)
  double acc_rps2{1.0};         // angular acceleration limit
  double period_s{0.1};         // planning period: the dynamic window spans what it allows
  int v_samples{20};            // samples per axis (v x w trajectories per cycle)
  int w_samples{21};
  double horizon_s{2.0};        // forward simulation ...
  double goal_margin_m{0.05};   // ... but no farther than this past the goal G (the goal tolerance), where the chair stops
  double step_s{0.1};           // footprint checked at least every step ...
  double check_spacing_m{0.05}; // ... and every this much travel
  double check_angle_rad{0.08}; // ... and every this much turn (the footprint's corners move 4.6 cm)
  double w_obst{1.0};           // C_obst weight (the highest footprint cost along the trajectory, 0..1)
  double w_goal{0.5};           // C_goal weight, per metre still to go to G at the trajectory's end
  double w_path{2.0};           // C_path weight, per metre off the centreline at the end
  double w_heading{0.6};        // ... plus per radian between the heading and the way to the carrot at the end
  double lookahead_m{0.8};      // the carrot: at least this far down the centreline past the end point's projection
  double lookahead_per_offset{2.0};  // ... and at least this many times the end point's distance off the centreline
  double c_max{0.99};           // trajectories with C_obst above this are discarded (1 = footprint overlaps)
  // Where the chair already stands within the costmap's margin of an obstacle (a surface it
  // remembers beside it, or the cells' quantisation), every trajectory starts lethal. Then those
  // that never come nearer anything than the chair is now and end at least escape_gain_m farther
  // from it are admissible (C_obst = c_max): the chair eases out of the corner it is in instead
  // of stopping for good. 0 turns this off.
  double escape_gain_m{0.01};
  // ... judged also by the exact distance from the footprint polygon to where the surfaces near it
  // were last hit: an escape comes no nearer those than this, or than the chair is now if it is
  // nearer already. By the cells' distances alone a chair can slide on with its outline one cell
  // from a leaf's end, "no nearer", for the whole horizon, and touch it: a thin surface's end (a
  // leaf's 4.5 cm, seen edge-on) is not hit, and the chair follows its commands only to a
  // centimetre or so. 0: the cells' distances alone.
  double escape_exact_m{0.065};
  // Turns on the spot (v = 0, each w of the window), sampled only when the chair is slow enough
  // to stop within one period: one is admissible only if its end heading is at least this much
  // nearer the way to the carrot than the chair's heading now, so the chair never turns on the
  // spot without progress (and never dithers in place). Beside a leaf's end, where every arc at
  // v_min_mps swings the nose into it, the chair turns towards the centreline first. 0: no
  // turns on the spot (the paper's forward-only samples).
  double spot_turn_gain_rad{0.05};
  // Where no trajectory above is admissible and the window's lowest speed is above v_min_mps
  // (the chair faster than v_min_mps plus one period's deceleration; v_min_mps > 0), each w of
  // the window is tried once more with the chair braking at acc_mps2 from its speed down to
  // v_min_mps and going on at that speed for the rest of the horizon (the command issued: the
  // window's lowest speed).
  // At speed, beside a leaf's end, every constant arc of the window may run into it while the
  // same turn, slowed, curves clear: the chair slows as it turns instead of stopping. false:
  // stop there, as the paper's planner does.
  bool brake_fallback{true};
  // With a route guide (a detour): C_goal + C_path become w_route x the navigation function at the
  // end point, and the heading term points at the route's carrot instead of the centreline's.
  double w_route{1.0};
};
void load(ParamReader& r, LocalPlannerParams& p);

struct VelocityCommand {
  double v_mps{0.0};
  double w_rps{0.0};
};

struct PlanResult {
  bool valid{false};         // false: no admissible trajectory, stop
  VelocityCommand command;
  double cost{0.0};
  double obstacle_cost{0.0};
  int evaluated{0};
  int discarded{0};          // footprint overlaps an obstacle (C_obst over c_max), or a turn on the spot without progress
  int pruned{0};             // could no longer beat the best (their footprint checks cut short)
  bool braking{false};       // the command is a braking trajectory's (brake_fallback)
  std::vector<Transform2<frame::Odom, frame::Vehicle>> trajectory;  // the chosen one, for drawing
};

class LocalPlanner {
 public:
  explicit LocalPlanner(const LocalPlannerParams& params = {}) : params_(params) {}
  // One planning cycle from pose at the current velocity; with a valid guide, steered by its
  // route instead of the centreline (a detour).
  PlanResult plan(const RollingCostmap& costmap, const DoorPath& path,
                  const Transform2<frame::Odom, frame::Vehicle>& pose, const VelocityCommand& current,
                  const RouteGuide* guide = nullptr) const;
  // The centreline's carrot for a chair at e: lookahead_m (or lookahead_per_offset times e's
  // distance off the centreline) down the centreline past e's projection on it.
  Eigen::Vector2d carrot(const DoorPath& path, const Eigen::Vector2d& e) const;
  const LocalPlannerParams& params() const { return params_; }

 private:
  LocalPlannerParams params_;
};

}  // namespace copilot
