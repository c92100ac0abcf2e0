#include "stack/app/copilot.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include "stack/core/yaml_params.h"

namespace copilot {

static_assert(static_cast<int>(AidState::kStopped) == static_cast<int>(bus::ControlState::kStopped));
static_assert(static_cast<int>(StopCause::kFault) == static_cast<int>(bus::StopReason::kFault));

void load(ParamReader& r, CopilotConfig& c) {
  r.section("fused", c.fused);
  r.section("histogram", c.histogram);
  r.section("validation", c.validation);
  r.section("tracker", c.tracker);
  r.section("obstacles", c.obstacles);
  r.section("costmap", c.costmap);
  r.section("path", c.path);
  r.section("planner", c.planner);
  r.section("route", c.route);
  r.section("velocity", c.velocity);
  r.section("shared_control", c.shared);
  r.field("control_period_s", c.control_period_s);
  r.field("planning_period_s", c.planning_period_s);
  r.field("display_period_s", c.display_period_s);
  r.field("heartbeat_period_s", c.heartbeat_period_s);
  r.field("frame_max_age_s", c.frame_max_age_s);
  r.field("commit_distance_m", c.commit_distance_m);
  r.field("presume_leaf", c.presume_leaf);
  r.field("goal_tolerance_m", c.goal_tolerance_m);
  r.field("blocked_cycles", c.blocked_cycles);
  r.ensure(c.control_period_s > 0.0 && c.control_period_s <= 0.05, "control_period_s", "must be in (0, 0.05] s (>= 20 Hz)");
  r.ensure(c.planning_period_s > 0.0 && c.planning_period_s <= 0.1, "planning_period_s", "must be in (0, 0.1] s (>= 10 Hz)");
  r.ensure(c.display_period_s > 0.0 && c.heartbeat_period_s > 0.0, "display_period_s", "periods must be positive");
  r.ensure(c.blocked_cycles >= 1, "blocked_cycles", "must be at least 1");
}

CopilotConfig load_copilot_config(const std::string& path) {
  ParamReader r = ParamReader::from_file(path);
  CopilotConfig c;
  load(r, c);
  r.finish();
  return c;
}

Copilot::Copilot(const ChairModel& chair, const CopilotConfig& config, std::vector<std::optional<DepthLut>> luts)
    : chair_(chair),
      config_(config),
      fuse_(chair.sensors, config.fused),
      tracker_(config.tracker),
      costmap_(config.costmap, chair.footprint),
      odometry_({chair.metres_per_tick(), chair.wheel_separation_m}),
      planner_(config.planner),
      velocity_(config.velocity, chair.wheel_separation_m),
      shared_(config.shared),
      latest_(chair.sensors.size()),
      have_(chair.sensors.size(), false) {
  // Warp & fuse keeps what it needs of each LUT and applies it to the pixels it reads (throws on a
  // LUT of the wrong size); a LUT past the last sensor is ignored.
  for (std::size_t k = 0; k < luts.size() && k < chair.sensors.size(); ++k) {
    if (luts[k]) fuse_.set_lut(k, &*luts[k]);
  }
  fused_ = fuse_.geometry();
  costmap_.refresh();
}

void Copilot::receive(const std::vector<bus::TimedFrame>& rx) {
  for (const bus::TimedFrame& f : rx) {
    bus::ChairMessage m;
    if (receiver_.receive(f.frame, m) != bus::DecodeError::kNone) {
      ++status_.bus_errors;
      continue;
    }
    if (const auto* e = std::get_if<bus::Encoders>(&m)) {
      odometry_.update(e->left_ticks, e->right_ticks, f.t_s);
      encoders_t_ = f.t_s;
    } else if (const auto* j = std::get_if<bus::Joystick>(&m)) {
      joystick_x_ = j->x / 100.0;
      joystick_y_ = j->y / 100.0;
      joystick_t_ = f.t_s;
    } else if (const auto* ev = std::get_if<bus::InputEvent>(&m)) {
      head_array_mode_ = ev->mode == bus::DriveMode::kHeadArray;
      if (ev->input == bus::InputId::kTraverseButton) {
        if (ev->pressed) traverse_pressed_ = true;
        continue;
      }
      int pad = -1;
      if (ev->input == bus::InputId::kHeadArrayBack) pad = 0;
      if (ev->input == bus::InputId::kHeadArrayLeft) pad = 1;
      if (ev->input == bus::InputId::kHeadArrayRight) pad = 2;
      if (pad < 0) continue;
      const auto i = static_cast<std::size_t>(pad);
      if (ev->pressed && !pads_[i]) {
        pads_[i] = true;
        pad_down_t_[i] = f.t_s;
        pad_pressed_ = true;
      } else if (!ev->pressed && pads_[i]) {
        pads_[i] = false;
        if (f.t_s - pad_down_t_[i] <= config_.shared.tap_max_s) tapped_ = true;
      }
    }
    // MOTOR_DEMAND, DISPLAY and heartbeats of other nodes: nothing to do.
  }
}

void Copilot::perceive(double t_s, const std::vector<const DepthImage*>& frames) {
  bool any = false;
  double newest = -1e18;
  for (std::size_t k = 0; k < frames.size() && k < latest_.size(); ++k) {
    const DepthImage* img = frames[k];
    if (!img) continue;
    const auto& in = chair_.sensors[k].intrinsics;
    if (img->width != in.width_px || img->height != in.height_px ||
        img->mm.size() != static_cast<std::size_t>(img->width) * static_cast<std::size_t>(img->height)) {
      ++status_.frames_rejected;
      continue;
    }
    latest_[k].width = img->width;
    latest_[k].height = img->height;
    latest_[k].stamp_s = img->stamp_s;
    latest_[k].mm.assign(img->mm.begin(), img->mm.end());  // raw: fuse_ applies the LUT
    have_[k] = true;
    any = true;
    newest = std::max(newest, img->stamp_s);
  }
  if (!any) return;
  fuse_inputs_.assign(latest_.size(), nullptr);  // no allocation after the first frame
  for (std::size_t k = 0; k < latest_.size(); ++k) {
    if (have_[k] && newest - latest_[k].stamp_s <= config_.frame_max_age_s) fuse_inputs_[k] = &latest_[k];
  }
  fuse_.fuse(fuse_inputs_, fused_);
  ++status_.frames_fused;
  sensors_t_ = t_s;

  const double floor_z = -fused_.origin_vehicle_m.z();
  occupancy_histogram(fused_, config_.histogram, floor_z, columns_, histogram_scratch_);
  const auto door = nearest_door(validate_doors(find_gaps(columns_, config_.histogram), fused_, config_.validation, floor_z));
  status_.last_detection = door;
  const auto T = odometry_.pose();
  tracker_.update(T, door);
  status_.door = tracker_.track();

  obstacle_scan(fused_, floor_z, config_.obstacles, scan_);
  costmap_.update(scan_, T);
}

// A hinged leaf swung out, towards the chair, stands from its hinge at a jamb back along the
// door's normal (square, or opened past square, away from the opening). The costmap shows the part
// the sensors saw from afar, near the hinge; the part beside the chair's nose, under the sensors'
// minimum range or beside them, it may never have seen, and the rays that passed the leaf's edge-on
// face have cleared the cells it shares with the opening's edge (paper_00165 of seed 15: the user
// turned the chair in front of a leaf's end, pressed, and the stack drove the nose into it). Where
// occupied cells line a direction from a jamb, between kInward_rad short of the normal's reverse
// and kOutward_rad past it, over most of kSeen_m from the jamb, the leaf runs on along it as far as
// the opening is wide (a double door's leaves are half as long: there the presumed leaf runs on
// past the real one's end, and the chair goes round it), half a leaf's thickness outside the
// jamb's line. As wide as the door was when first offered (from where the tracker had had eight
// consistent views of both jambs, most often 2-2.5 m out): up close the tracked width can grow
// as one jamb leaves the view (paper_00185 of seed 11: 0.89 to 1.00 m), and the leaf's end would
// move out 11 cm, onto the chair going round it (the search still runs to the tracked width,
// from the tracked jambs). The costmap presumes those cells occupied until
// the next cycle's estimate replaces them: the tracked jambs move by a centimetre or two, and
// cells kept from every estimate would thicken the leaf into the opening.
void Copilot::presume_leaves(const Eigen::Vector2d& along_door) {
  constexpr double kInward_rad = 0.175, kOutward_rad = 0.52, kStep_rad = 0.0436;  // -10 ... 30 deg, 2.5 deg steps
  constexpr double kFrom_m = 0.10, kSeen_m = 0.45, kSample_m = 0.05, kNear_m = 0.08;  // a cell's centre to a leaf's faces
  constexpr double kHalfLeaf_m = 0.02;
  constexpr int kMinSeen = 5;  // of the 8 samples kFrom_m ... kSeen_m
  const Eigen::Vector2d back(-std::cos(committed_->yaw_odom_rad), -std::sin(committed_->yaw_odom_rad));
  const double half_cell = 0.5 * costmap_.params().resolution_m;
  for (const double side : {-1.0, 1.0}) {  // right jamb, left jamb
    const Eigen::Vector2d hinge = committed_->centre_odom_m + 0.5 * side * committed_->width_m * along_door;
    // The leaf's direction: the one along which most of the way out to the door's width lies
    // near what was seen (ties: the nearer, summed); a leaf at all: most of the first kSeen_m.
    int best_seen = -1, best_near = 0;
    double best_a = 0.0, best_off = 0.0;
    for (double a = -kInward_rad; a <= kOutward_rad + 1e-9; a += kStep_rad) {
      const Eigen::Vector2d dir = Eigen::Rotation2Dd(-side * a) * back;  // a > 0 turns away from the opening
      int seen = 0, near = 0;
      double off = 0.0;
      for (double s = kFrom_m; s <= committed_->width_m + 1e-9; s += kSample_m) {
        const double d = costmap_.distance_m(hinge + s * dir);
        seen += d <= kNear_m ? 1 : 0;
        near += d <= kNear_m && s <= kSeen_m + 1e-9 ? 1 : 0;
        off += std::min(d, kNear_m);
      }
      if (seen > best_seen || (seen == best_seen && off < best_off)) {
        best_seen = seen;
        best_near = near;
        best_a = a;
        best_off = off;
      }
    }
    if (best_near < kMinSeen) continue;
    const Eigen::Vector2d dir = Eigen::Rotation2Dd(-side * best_a) * back;
    const Eigen::Vector2d start = hinge + side * kHalfLeaf_m * along_door;  // outward, into the leaf
    for (double s = kFrom_m; s <= offered_width_m_ + half_cell; s += half_cell) presumed_.push_back(start + s * dir);
  }
}

void Copilot::plan(double t_s) {
  if (t_s < next_plan_t_) return;
  next_plan_t_ = std::max(next_plan_t_ + config_.planning_period_s, t_s);
  const auto T = odometry_.pose();
  const auto& track = tracker_.track();
  const AidState state = shared_.state();
  if (state == AidState::kTraversing && committed_) {
    // Follow the tracker's refinements of the committed door while it keeps it.
    if (track && track->id == committed_->id) committed_ = *track;
  } else if (track && track->available) {
    if (!committed_ || committed_->id != track->id) offered_width_m_ = track->width_m;  // first offered
    committed_ = *track;  // the door a press would commit to
  } else if (!resumable_ || !committed_ ||
             (committed_->centre_odom_m - T.translation_m).norm() > config_.commit_distance_m) {
    committed_.reset();  // (a traversal that stopped leaves its door to be pressed again while it is near)
    resumable_ = false;
  }
  if (!committed_) {
    costmap_.set_presumed({});  // no door, no leaf
    status_.path.reset();
    status_.plan = {};
    blocked_ = 0;
    return;
  }
  // The committed door's jambs, where the tracker has them, are obstacles whatever the costmap
  // kept of them: approached at an angle, a jamb's corner is seen edge-on or not at all from up
  // close, and the rays passing through the opening clear its cell (paper_00229 of seed 3: the
  // chair's right wheel touched the near right casing it had lost). They, and a leaf swung out at
  // one (presume_leaves), are presumed occupied until the next cycle's estimate replaces them: cells
  // set from every estimate would lay a trail of the jambs' movements (1-30 cm as the chair comes
  // nearer), which would also look like a leaf swung out. The leaves are sought in what the
  // sensors saw.
  const Eigen::Vector2d along_door(-std::sin(committed_->yaw_odom_rad), std::cos(committed_->yaw_odom_rad));
  presumed_.clear();
  costmap_.set_presumed(presumed_);
  if (config_.presume_leaf) presume_leaves(along_door);
  for (const double side : {-0.5, 0.5}) presumed_.push_back(committed_->centre_odom_m + side * committed_->width_m * along_door);
  costmap_.set_presumed(presumed_);
  // A short room or corridor beyond: the goal comes back along the normal until the footprint fits
  // there, clear of what the costmap has seen ahead of it, but no nearer the sill than
  // min_goal_past_sill_m. Only what is ahead of the footprint's front edge (a corridor's far wall),
  // or touches the footprint, brings it back: something beside it (a leaf leaning over the passage)
  // would not go away nearer the sill, and there, in a thick wall (hard_00020, 00032: 0.44 and
  // 0.33 m), the chair's rear was still in the doorway when the stack said DONE.
  DoorPathParams path_params = config_.path;
  double front_x = -1e9;  // the footprint's front edge (vehicle frame)
  for (const auto& q : costmap_.outline_samples()) front_x = std::max(front_x, q.x());
  // The highest point cost along the front edge of the footprint placed at `at`.
  const auto front_cost = [&](const Transform2<frame::Odom, frame::Vehicle>& at) {
    double c = 0.0;
    for (const auto& q : costmap_.outline_samples()) {
      if (q.x() >= front_x - 0.5 * costmap_.params().resolution_m) c = std::max(c, costmap_.cost_at(at * q));
    }
    return c;
  };
  const Eigen::Vector2d normal(std::cos(committed_->yaw_odom_rad), std::sin(committed_->yaw_odom_rad));
  constexpr double kGoalStep_m = 0.05, kGoalMaxCost = 0.5;  // some room ahead: the planner runs a little past G
  while (path_params.goal_past_sill_m - kGoalStep_m >= path_params.min_goal_past_sill_m) {
    const Eigen::Vector2d g = committed_->centre_odom_m + path_params.goal_past_sill_m * normal;
    const Transform2<frame::Odom, frame::Vehicle> at_g(g.x(), g.y(), committed_->yaw_odom_rad);
    if (!costmap_.footprint_collides(at_g) && front_cost(at_g) < kGoalMaxCost) break;
    path_params.goal_past_sill_m -= kGoalStep_m;
  }
  status_.path = make_door_path(committed_->centre_odom_m, committed_->yaw_odom_rad, committed_->width_m,
                                T.translation_m, path_params);
  // Where something stands on the straight way from the chair to the centreline's carrot, before
  // the door (the end of a leaf swung towards the chair, hinged on its side), the planner steers
  // by the route guide round it: the arcs towards the carrot would run the chair's nose to the
  // leaf's end, where it stops for good. Where no guided trajectory is admissible, the
  // centreline terms steer, as without a guide.
  const VelocityCommand now{odometry_.speed_mps(), odometry_.yaw_rate_rps()};
  const auto in_the_way = [&] {
    const Eigen::Vector2d from = T.translation_m, to = planner_.carrot(*status_.path, from);
    const double len = (to - from).norm(), half_cell = 0.5 * costmap_.params().resolution_m;
    for (double s = half_cell; s < len; s += half_cell) {
      const Eigen::Vector2d q = from + (s / len) * (to - from);
      if (status_.path->past_sill_m(q) > -config_.route.before_sill_m) break;
      if (costmap_.distance_m(q) - half_cell < config_.route.clearance_m) return true;  // from the cell's edge
    }
    return false;
  };
  status_.detour = config_.route.enabled && in_the_way() && guide_.build(costmap_, status_.path->goal_m, T.translation_m, config_.route);
  status_.plan = planner_.plan(costmap_, *status_.path, T, now, status_.detour ? &guide_ : nullptr);
  if (status_.detour && !status_.plan.valid) {
    status_.detour = false;  // no way round from here: the centreline terms, as without a guide
    status_.plan = planner_.plan(costmap_, *status_.path, T, now);
  }
  ++status_.plans;
  blocked_ = status_.plan.valid ? 0 : blocked_ + 1;
}

void Copilot::control(double t_s, std::vector<can_frame>& tx) {
  if (t_s >= next_control_t_) {
    const double dt = next_control_t_ < -1e8 ? config_.control_period_s : std::min(t_s - (next_control_t_ - config_.control_period_s), 0.1);
    next_control_t_ = std::max(next_control_t_ + config_.control_period_s, t_s + 0.5 * config_.control_period_s);

    SharedControlInputs in;
    in.t_s = t_s;
    in.joystick_x = joystick_x_;
    in.joystick_y = joystick_y_;
    in.joystick_stamp_s = joystick_t_;
    in.head_array_mode = head_array_mode_;
    in.pad_back = pads_[0];
    in.pad_left = pads_[1];
    in.pad_right = pads_[2];
    in.traverse_pressed = traverse_pressed_;
    in.head_array_tapped = tapped_;
    in.head_array_pressed = pad_pressed_;
    traverse_pressed_ = tapped_ = pad_pressed_ = false;
    const auto T = odometry_.pose();
    const bool traversing = shared_.state() == AidState::kTraversing;
    // A traversal that stopped (the path blocked, say, with the chair's corner at a jamb) leaves its
    // door offered while the chair stays within commit_distance_m of it, though the tracker, up
    // close, has lost it: the button resumes, or the user backs off and presses again.
    in.door_available = tracker_.available() || (resumable_ && committed_);
    if (traversing && committed_) {
      const auto& track = tracker_.track();
      const bool kept = track && track->id == committed_->id;
      const double dist = (committed_->centre_odom_m - T.translation_m).norm();
      in.door_lost = !kept && dist > config_.commit_distance_m;
      in.door_available = true;  // the committed door
    } else if (traversing) {
      in.door_lost = true;
    }
    in.plan_valid = committed_ && (status_.plan.valid || blocked_ < config_.blocked_cycles);
    in.plan = status_.plan.valid ? status_.plan.command : VelocityCommand{};
    in.at_goal = traversing && status_.path && status_.path->remaining_m(T.translation_m) <= config_.goal_tolerance_m;
    in.sensors_stamp_s = sensors_t_;
    in.encoders_stamp_s = encoders_t_;
    in.fault = fault_;
    const SharedControlOutput out = shared_.step(in);
    if (out.state == AidState::kTraversing) {
      resumable_ = false;  // until it stops; a user who takes over, or DONE, leaves nothing to resume
    } else if (out.state == AidState::kStopped && status_.control.state == AidState::kTraversing && out.reason != StopCause::kFault) {
      resumable_ = committed_.has_value();
    }
    if (out.state == AidState::kDone && status_.control.state != AidState::kDone) {
      tracker_.reset();  // that door is behind the chair now
      committed_.reset();
    }
    status_.control = out;
    status_.pose = T;

    const VelocityCommand target = out.drive ? out.command : VelocityCommand{};
    status_.demand = velocity_.step(target, odometry_.wheel_speeds(), dt);
    tx.push_back(encoder_.encode(bus::MotorDemand{status_.demand.left, status_.demand.right, status_.demand.enable}));
  }
  const bus::Display d{static_cast<bus::ControlState>(status_.control.state), static_cast<bus::StopReason>(status_.control.reason),
                       status_.control.door_icon};
  const bool changed = !display_sent_ || d.state != last_display_.state || d.reason != last_display_.reason ||
                       d.door_icon != last_display_.door_icon;
  if (changed || t_s >= next_display_t_) {
    tx.push_back(encoder_.encode(d));
    last_display_ = d;
    display_sent_ = true;
    next_display_t_ = t_s + config_.display_period_s;
  }
  if (t_s >= next_heartbeat_t_) {
    const bus::NodeState ns = fault_ ? bus::NodeState::kFault
                              : status_.control.state == AidState::kStopped ? bus::NodeState::kStopped
                                                                             : bus::NodeState::kOperational;
    tx.push_back(encoder_.encode(bus::Heartbeat{bus::NodeId::kStack, ns, static_cast<std::uint8_t>(status_.control.reason)}));
    next_heartbeat_t_ = t_s + config_.heartbeat_period_s;
  }
}

std::vector<can_frame> Copilot::step(double t_s, const std::vector<const DepthImage*>& frames,
                                     const std::vector<bus::TimedFrame>& rx) {
  std::vector<can_frame> tx;
  try {
    receive(rx);
    if (!fault_) {
      perceive(t_s, frames);
      plan(t_s);
    }
  } catch (const std::exception&) {
    fault_ = true;  // e.g. out of memory: stop the chair, say so, keep talking
  }
  control(t_s, tx);
  return tx;
}

bus::BridgeTelemetry Copilot::telemetry() const {
  bus::BridgeTelemetry t;
  t.state = static_cast<std::uint8_t>(status_.control.state);
  t.reason = static_cast<std::uint8_t>(status_.control.reason);
  t.door_icon = status_.control.door_icon;
  t.has_path = status_.path.has_value();
  if (status_.path) {
    t.door_x_odom_m = status_.path->centre_m.x();
    t.door_y_odom_m = status_.path->centre_m.y();
    t.door_width_m = status_.path->width_m;
  }
  t.frames_fused = status_.frames_fused;
  return t;
}

std::vector<can_frame> Copilot::stop_frames() {
  std::vector<can_frame> tx;
  tx.push_back(encoder_.encode(bus::MotorDemand{0.0, 0.0, false}));
  tx.push_back(encoder_.encode(bus::Display{bus::ControlState::kStopped, bus::StopReason::kNone, false}));
  tx.push_back(encoder_.encode(bus::Heartbeat{bus::NodeId::kStack, bus::NodeState::kStopped, 0}));
  return tx;
}

}  // namespace copilot
