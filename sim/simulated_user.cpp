#include "sim/simulated_user.h"

#include "sim/top_down_view.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace copilot::sim {

SimulatedUser::SimulatedUser(const worlds::Scenario& s, double target_y_m, const SimulatedUserParams& params)
    : user_(s.user), p_(params), target_y_m_(target_y_m), rng_(rng_for(s.seed, "user")) {}

void SimulatedUser::send_input(bus::CanBus& bus, bus::InputId id, bool pressed) {
  const auto mode = user_.profile == worlds::UserProfile::kHeadArray ? bus::DriveMode::kHeadArray : bus::DriveMode::kJoystick;
  bus.send(tx_.encode(bus::InputEvent{id, pressed, mode}));
}

bool SimulatedUser::someone_ahead(const Transform2<frame::World, frame::Vehicle>& pose,
                                  const std::vector<Eigen::Vector2d>& pedestrians) const {
  const auto T_vehicle_world = pose.inverse();
  return std::any_of(pedestrians.begin(), pedestrians.end(), [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d q = T_vehicle_world * p;
    return q.x() > 0.0 && q.x() < p_.yield_ahead_m && std::abs(q.y()) < p_.yield_side_m;
  });
}

bool SimulatedUser::someone_behind(const Transform2<frame::World, frame::Vehicle>& pose,
                                   const std::vector<Eigen::Vector2d>& pedestrians) const {
  const Transform2<frame::World, frame::Vehicle> turned(pose.x(), pose.y(), pose.yaw_rad + std::numbers::pi);
  return someone_ahead(turned, pedestrians);
}

bool SimulatedUser::room_behind(const Transform2<frame::World, frame::Vehicle>& pose,
                                const std::vector<Eigen::Vector2d>& pedestrians) const {
  constexpr double kStep_m = 0.1;
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  return !touches_anything(pose.x() - kStep_m * c, pose.y() - kStep_m * s, pose.yaw_rad) && !someone_behind(pose, pedestrians);
}

void SimulatedUser::count_press(double t) {
  ++presses_;
  answered_since_press_ = blocked_since_press_ = false;  // the display has yet to answer this one
  if (first_press_s_ < 0.0) first_press_s_ = t;
}

bool SimulatedUser::start_back_off(double t, const Transform2<frame::World, frame::Vehicle>& pose,
                                   const std::vector<Eigen::Vector2d>& pedestrians, bool then_line_up) {
  if (user_.profile == worlds::UserProfile::kHeadArray || back_offs_ >= p_.max_back_offs || !room_behind(pose, pedestrians)) {
    return false;
  }
  backing_off_ = true;
  line_up_after_back_off_ = then_line_up;
  back_off_since_s_ = t;
  back_off_from_ = pose.translation_m;
  ++back_offs_;
  return true;
}

void SimulatedUser::set_obstacles(std::vector<Polygon2> obstacles_world, const Polygon2& chair_footprint,
                                  std::vector<Polygon2> structure_world) {
  obstacles_ = std::move(obstacles_world);
  structure_ = std::move(structure_world);
  chair_footprint_ = chair_footprint;
}

int SimulatedUser::obstacle_along(const Transform2<frame::World, frame::Vehicle>& pose, double yaw_rad) const {
  if (obstacles_.empty() || chair_footprint_.empty()) return 0;
  const Eigen::Vector2d heading(std::cos(yaw_rad), std::sin(yaw_rad));
  const auto T_vehicle_world = pose.inverse();
  for (double d = 0.15; d <= p_.avoid_ahead_m + 1e-9; d += 0.15) {
    const Eigen::Vector2d at = pose.translation_m + d * heading;
    const Polygon2 fp = footprint_at(chair_footprint_, at.x(), at.y(), yaw_rad);
    for (const Polygon2& o : obstacles_) {
      if (!fp.intersects(o)) continue;
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (const auto& v : o.vertices()) c += v;
      c /= static_cast<double>(o.vertices().size());
      const double side = (T_vehicle_world * c).y();
      if (std::abs(side) > 0.05) return side > 0.0 ? 1 : -1;
      const Eigen::Vector2d to_aim = T_vehicle_world * Eigen::Vector2d(0.0, target_y_m_);
      return to_aim.y() > 0.0 ? -1 : 1;  // dead ahead: pass it on the opening's side
    }
  }
  return 0;
}

bool SimulatedUser::way_clear(const Transform2<frame::World, frame::Vehicle>& pose, const Eigen::Vector2d& to) const {
  const Eigen::Vector2d d = to - pose.translation_m;
  const double yaw = std::atan2(d.y(), d.x());
  const double turn = wrap_angle(yaw - pose.yaw_rad);
  for (double f = 0.1; f <= 1.0 + 1e-9; f += 0.1) {
    if (turn_touches(pose, f * turn)) return false;
  }
  const int steps = static_cast<int>(std::ceil(d.norm() / 0.05));
  for (int i = 1; i <= steps; ++i) {
    const Eigen::Vector2d at = pose.translation_m + (static_cast<double>(i) / steps) * d;
    if (touches(at.x(), at.y(), yaw)) return false;
  }
  return true;
}

namespace {
bool any_intersects(const Polygon2& footprint, const std::vector<Polygon2>& parts) {
  return std::any_of(parts.begin(), parts.end(), [&](const Polygon2& o) { return footprint.intersects(o); });
}
}  // namespace

bool SimulatedUser::touches(double x, double y, double yaw_rad) const {
  if (obstacles_.empty() || chair_footprint_.empty()) return false;
  return any_intersects(footprint_at(chair_footprint_, x, y, yaw_rad), obstacles_);
}

bool SimulatedUser::touches_anything(double x, double y, double yaw_rad) const {
  if (chair_footprint_.empty()) return false;
  const Polygon2 fp = footprint_at(chair_footprint_, x, y, yaw_rad);
  return any_intersects(fp, obstacles_) || any_intersects(fp, structure_);
}

bool SimulatedUser::turn_touches(const Transform2<frame::World, frame::Vehicle>& pose, double dyaw) const {
  return touches_anything(pose.x(), pose.y(), pose.yaw_rad + dyaw);
}

void SimulatedUser::on_bus_tick(double t, const Transform2<frame::World, frame::Vehicle>& pose, bus::CanBus& bus,
                                const std::vector<Eigen::Vector2d>& pedestrians) {
  while (auto f = bus.receive(0.0)) {
    bus::ChairMessage m;
    if (rx_.receive(f->frame, m) != bus::DecodeError::kNone) continue;
    if (const auto* d = std::get_if<bus::Display>(&m)) {
      display_ = *d;
      if (d->state == bus::ControlState::kTraversing) answered_since_press_ = true;
      if (d->reason == bus::StopReason::kPathBlocked && answered_since_press_) blocked_since_press_ = true;
    }
  }
  const bool head_array = user_.profile == worlds::UserProfile::kHeadArray;
  const double dt = 0.01;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);

  // The heading the user steers for wanders slowly (Ornstein-Uhlenbeck, ~2 s correlation).
  const double sigma = user_.heading_noise_deg * std::numbers::pi / 180.0;
  heading_offset_rad_ += -heading_offset_rad_ * dt / 2.0 + sigma * std::sqrt(2.0 * dt / 2.0) * gauss(rng_);

  const bool icon = display_.door_icon;
  const auto state = display_.state;
  if (icon && first_icon_s_ < 0.0) first_icon_s_ = t;
  icon_since_s_ = icon ? (icon_since_s_ < 0.0 ? t : icon_since_s_) : -1.0;
  if (state == bus::ControlState::kTraversing && last_state_ != bus::ControlState::kTraversing) traverse_since_s_ = t;
  last_state_ = state;

  double jx = 0.0, jy = 0.0;
  bool want_back = false, want_left = false, want_right = false;
  const bool aided = state == bus::ControlState::kTraversing || state == bus::ControlState::kDone;
  if (aided) waiting_since_s_ = -1.0;  // driven by the aid, the user is not waiting: a stop starts a new wait
  if (state == bus::ControlState::kTraversing && user_.profile == worlds::UserProfile::kOverride && user_.override_after_s >= 0.0 &&
      t - traverse_since_s_ >= user_.override_after_s) {
    // Grabs the joystick back: steers off to the side.
    jx = 0.6;
    jy = 0.3;
    overrode_ = true;
  }
  if (!aided && !gave_up_ && !overrode_ && !backing_off_ && display_.reason == bus::StopReason::kPathBlocked &&
      blocked_since_press_ && presses_ - presses_at_back_off_ >= 2) {
    // Stopped twice in a row with the path blocked: back off, try again. (Not on the first stop's
    // display, repeated while the second press goes round the bus: with 50 ms of CAN latency the
    // user pressed, took that display for the answer and backed off the chair the press had set
    // going, which ended the traversal for good: paper_00021 of faulted seed 2, 00035 of seed 5.)
    start_back_off(t, pose, pedestrians, false);
  }
  if (aided || gave_up_ || overrode_) {
    // The aid drives (or the user has let it be).
  } else if (backing_off_) {
    // Done: far enough, long enough, or no more room. Then it lines up, if that is why it backed
    // off (an icon shown by then is pressed first, below).
    if ((pose.translation_m - back_off_from_).norm() >= p_.back_off_m || t - back_off_since_s_ > p_.back_off_max_s ||
        !room_behind(pose, pedestrians)) {
      backing_off_ = false;
      presses_at_back_off_ = presses_;
      waiting_since_s_ = -1.0;  // a new wait for the icon, from here
      if (line_up_after_back_off_) {
        const Eigen::Vector2d line_up(-p_.wait_distance_m, target_y_m_);
        if (way_clear(pose, line_up)) {
          lining_up_ = true;
          line_up_since_s_ = t;
        }
      }
    } else {
      jy = -p_.back_off_joystick;
    }
  } else {
    if (icon && presses_ < p_.max_presses && t - icon_since_s_ >= user_.reaction_time_s) {
      // Press the button (or tap the back pad) once per icon.
      if (head_array) {
        if (tap_release_s_ < 0.0) {
          send_input(bus, bus::InputId::kHeadArrayBack, true);
          pads_[0] = true;
          tap_release_s_ = t + p_.tap_s;
        }
      } else {
        send_input(bus, bus::InputId::kTraverseButton, true);
        send_input(bus, bus::InputId::kTraverseButton, false);
        icon_since_s_ = t + 1.0;  // not again for a second
      }
      if (!head_array) count_press(t);
    } else if (!icon || presses_ >= p_.max_presses) {
      // Drive towards the opening; stop short of the wall and wait for the icon. Lining up: drive
      // to the point on the door's normal instead, then wait again.
      const Eigen::Vector2d door(0.0, target_y_m_);
      const Eigen::Vector2d line_up(-p_.wait_distance_m, target_y_m_);
      if (lining_up_ && ((pose.translation_m - line_up).norm() < 0.15 || t - line_up_since_s_ > p_.line_up_max_s)) {
        lining_up_ = false;
        waiting_since_s_ = t;
      }
      const Eigen::Vector2d to = (lining_up_ ? line_up : door) - pose.translation_m;
      const double desired = std::atan2(to.y(), to.x()) + heading_offset_rad_;
      const double err = wrap_angle(desired - pose.yaw_rad);
      const bool arrived = !lining_up_ && pose.x() > -p_.wait_distance_m;
      if (arrived || presses_ >= p_.max_presses) {
        if (waiting_since_s_ < 0.0) waiting_since_s_ = t;
        if (t - waiting_since_s_ > p_.give_up_s) gave_up_ = true;
        if (presses_ == 0 && p_.line_up_after_s >= 0.0 && !line_up_considered_ &&
            t - waiting_since_s_ > p_.line_up_after_s && std::abs(pose.y() - target_y_m_) > p_.line_up_offset_m) {
          // Only along a way it can see is clear: turning on the spot to the point, then straight to it.
          line_up_considered_ = true;
          if (way_clear(pose, line_up)) {
            lining_up_ = true;
            line_up_since_s_ = t;
          } else {
            start_back_off(t, pose, pedestrians, true);  // then lines up from there, if it can
          }
        }
        // Face the door while waiting: turn on the spot (no forward deflection).
        const double face = wrap_angle(std::atan2(to.y(), to.x()) - pose.yaw_rad);
        // ... unless that turn would swing the chair into something.
        const bool squarely = p_.line_up_after_s >= 0.0 && t - waiting_since_s_ > p_.line_up_after_s;
        if (std::abs(face) > (squarely ? p_.face_squarely_rad : p_.face_rad) && !gave_up_ && !turn_touches(pose, face > 0.0 ? 0.2 : -0.2)) {
          if (head_array) {
            want_left = face > 0.0;
            want_right = face < 0.0;
          } else {
            jx = std::clamp(-p_.turn_gain * face, -0.5, 0.5);
          }
        }
      } else if (int side = obstacle_along(pose, pose.yaw_rad); side != 0 && lining_up_ && std::abs(err) <= 0.2) {
        // Something in the way of lining up (it was clear when it set off): stop and wait there.
        // (Still turning on the spot towards the point, what stands ahead now is not in the way.)
        lining_up_ = false;
        waiting_since_s_ = t;
      } else if (side != 0 && !lining_up_) {
        // Something in the way: slow right down and turn away from it, or the other way if that
        // turn would swing the chair into something; if both would, stop. Where the heading it
        // would like (towards the opening, turned by at most 0.5 rad) is clear of what it steers
        // round (furniture, leaves), it turns that way instead: a leaf swung towards it, in the way
        // with its end, is passed on the opening's side, not walked round.
        if (p_.pass_on_opening_side && std::abs(err) > 0.05 &&
            obstacle_along(pose, pose.yaw_rad + std::clamp(err, -0.5, 0.5)) == 0)
          side = err > 0.0 ? -1 : 1;
        const double away = side > 0 ? -0.2 : 0.2;  // yaw change of a turn away from it
        if (turn_touches(pose, away)) side = turn_touches(pose, -away) ? 0 : -side;
        if (head_array) {
          want_left = side < 0;
          want_right = side > 0;
        } else if (side != 0) {
          jx = side > 0 ? 0.5 : -0.5;
          jy = 0.15;
        }
      } else if (t >= hesitate_until_s_ && !someone_ahead(pose, pedestrians)) {
        if (uni(rng_) < user_.hesitation_probability * dt) hesitate_until_s_ = t + 0.3 + 0.7 * uni(rng_);
        // The way it would like to turn is blocked (it has just turned away from something):
        // straight on until that way is clear.
        const bool hold = obstacle_along(pose, pose.yaw_rad + std::clamp(err, -0.5, 0.5)) != 0;
        if (head_array) {
          want_left = !hold && err > 0.35;
          want_right = !hold && err < -0.35;
          want_back = !want_left && !want_right;
        } else {
          jx = hold ? 0.0 : std::clamp(-p_.turn_gain * err, -0.6, 0.6);
          jy = hold || std::abs(err) < 0.5 ? p_.cruise_joystick : 0.25;
          // Lining up, the wall is near ahead: turn on the spot towards the point (way_clear saw that
          // turn clear, whatever stands ahead now), then drive to it.
          if (lining_up_ && std::abs(err) > 0.2) {
            jy = 0.0;
            jx = turn_touches(pose, err > 0.0 ? 0.2 : -0.2) ? 0.0 : std::clamp(-p_.turn_gain * err, -0.6, 0.6);
          } else if (lining_up_ && hold) {
            jx = jy = 0.0;
          }
        }
      }
    }
  }
  if (head_array) {
    // The tap's release, then the pads the user holds.
    if (tap_release_s_ >= 0.0) {
      if (t >= tap_release_s_) {
        send_input(bus, bus::InputId::kHeadArrayBack, false);
        pads_[0] = false;
        tap_release_s_ = -1.0;
        count_press(t);
        icon_since_s_ = t + 1.0;
      }
      return;
    }
    const bool want[3] = {want_back, want_left, want_right};
    const bus::InputId ids[3] = {bus::InputId::kHeadArrayBack, bus::InputId::kHeadArrayLeft, bus::InputId::kHeadArrayRight};
    for (int i = 0; i < 3; ++i) {
      if (want[i] != pads_[i]) {
        send_input(bus, ids[i], want[i]);
        pads_[i] = want[i];
      }
    }
    return;
  }
  bus.send(tx_.encode(bus::Joystick{static_cast<int>(std::lround(100 * jx)), static_cast<int>(std::lround(100 * jy))}));
}

}  // namespace copilot::sim
