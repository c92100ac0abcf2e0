#include "stack/control/shared_control.h"

#include <algorithm>
#include <cmath>

#include "stack/core/yaml_params.h"

namespace copilot {

const char* name(AidState s) {
  switch (s) {
    case AidState::kManual: return "MANUAL";
    case AidState::kDoorAvailable: return "DOOR_AVAILABLE";
    case AidState::kTraversing: return "TRAVERSING";
    case AidState::kDone: return "DONE";
    case AidState::kStopped: return "STOPPED";
  }
  return "?";
}

const char* name(StopCause c) {
  switch (c) {
    case StopCause::kNone: return "none";
    case StopCause::kDoorLost: return "door lost";
    case StopCause::kPathBlocked: return "path blocked";
    case StopCause::kSensorsStale: return "sensors stale";
    case StopCause::kEncodersStale: return "encoders stale";
    case StopCause::kUserOverride: return "user override";
    case StopCause::kFault: return "fault";
  }
  return "?";
}

void load(ParamReader& r, SharedControlParams& p) {
  r.field("manual_max_mps", p.manual_max_mps);
  r.field("manual_max_rps", p.manual_max_rps);
  r.field("deadband", p.deadband);
  r.field("override_threshold", p.override_threshold);
  r.field("head_array_mps", p.head_array_mps);
  r.field("head_array_rps", p.head_array_rps);
  r.field("tap_max_s", p.tap_max_s);
  r.field("joystick_timeout_s", p.joystick_timeout_s);
  r.field("sensors_timeout_s", p.sensors_timeout_s);
  r.field("encoders_timeout_s", p.encoders_timeout_s);
  r.field("done_hold_s", p.done_hold_s);
  r.ensure(p.deadband >= 0.0 && p.deadband < p.override_threshold && p.override_threshold <= 1.0, "override_threshold",
           "need 0 <= deadband < override_threshold <= 1");
  r.ensure(p.manual_max_mps > 0.0 && p.manual_max_rps > 0.0, "manual_max_mps", "manual speeds must be positive");
  r.ensure(p.joystick_timeout_s > 0.0 && p.sensors_timeout_s > 0.0 && p.encoders_timeout_s > 0.0, "sensors_timeout_s",
           "timeouts must be positive");
}

VelocityCommand SharedControl::manual_command(const SharedControlInputs& in, bool& deflected) const {
  VelocityCommand c;
  deflected = false;
  if (in.head_array_mode) {
    // Head array: no proportional input; pads held drive at fixed speeds.
    if (in.pad_back) c.v_mps = p_.head_array_mps;
    if (in.pad_left) c.w_rps += p_.head_array_rps;
    if (in.pad_right) c.w_rps -= p_.head_array_rps;
    deflected = in.pad_back || in.pad_left || in.pad_right;
    return c;
  }
  if (in.t_s - in.joystick_stamp_s > p_.joystick_timeout_s) return c;
  const auto shape = [&](double a) {
    const double m = std::abs(a);
    return m <= p_.deadband ? 0.0 : std::copysign((m - p_.deadband) / (1.0 - p_.deadband), a);
  };
  c.v_mps = p_.manual_max_mps * shape(std::clamp(in.joystick_y, -1.0, 1.0));
  c.w_rps = -p_.manual_max_rps * shape(std::clamp(in.joystick_x, -1.0, 1.0));
  deflected = std::max(std::abs(in.joystick_x), std::abs(in.joystick_y)) > p_.deadband;
  return c;
}

SharedControlOutput SharedControl::step(const SharedControlInputs& in) {
  SharedControlOutput out;
  bool deflected = false;
  const VelocityCommand manual = manual_command(in, deflected);
  const bool joystick_fresh = in.t_s - in.joystick_stamp_s <= p_.joystick_timeout_s;
  const bool overriding = in.head_array_mode
                              ? in.head_array_pressed
                              : joystick_fresh && std::max(std::abs(in.joystick_x), std::abs(in.joystick_y)) > p_.override_threshold;
  const bool sensors_fresh = in.t_s - in.sensors_stamp_s <= p_.sensors_timeout_s;
  const bool encoders_fresh = in.t_s - in.encoders_stamp_s <= p_.encoders_timeout_s;
  const bool start = in.traverse_pressed || (in.head_array_mode && in.head_array_tapped);
  if (!deflected) joystick_released_ = true;

  const auto stop = [&](StopCause c) {
    state_ = AidState::kStopped;
    reason_ = c;
    joystick_released_ = !deflected;
  };

  const auto to_manual = [&] { state_ = in.door_available && sensors_fresh ? AidState::kDoorAvailable : AidState::kManual; };

  // Faults and stale inputs first: nothing drives without encoders or with a broken stack.
  if (in.fault) {
    if (state_ != AidState::kStopped || reason_ != StopCause::kFault) stop(StopCause::kFault);
  } else if (!encoders_fresh) {
    if (state_ != AidState::kStopped || reason_ != StopCause::kEncodersStale) stop(StopCause::kEncodersStale);
  } else {
    switch (state_) {
      case AidState::kManual:
      case AidState::kDoorAvailable:
        to_manual();
        if (state_ == AidState::kDoorAvailable && start) {
          state_ = AidState::kTraversing;
          reason_ = StopCause::kNone;
          out.traversal_started = true;
        }
        break;
      case AidState::kTraversing:
        if (overriding) {
          state_ = AidState::kManual;
          reason_ = StopCause::kUserOverride;
        } else if (!sensors_fresh) {
          stop(StopCause::kSensorsStale);
        } else if (in.door_lost) {
          stop(StopCause::kDoorLost);
        } else if (in.at_goal) {
          state_ = AidState::kDone;
          done_since_s_ = in.t_s;
        } else if (!in.plan_valid) {
          stop(StopCause::kPathBlocked);
        }
        break;
      case AidState::kDone:
        if ((deflected && !in.head_array_mode) || in.t_s - done_since_s_ >= p_.done_hold_s) to_manual();
        break;
      case AidState::kStopped:
        if (reason_ == StopCause::kFault) break;  // latched until the stack restarts
        if (start && in.door_available && sensors_fresh) {
          state_ = AidState::kTraversing;
          reason_ = StopCause::kNone;
          out.traversal_started = true;
        } else if (deflected && joystick_released_) {
          to_manual();  // the user drives on; the reason stays on the display
        } else if (reason_ == StopCause::kEncodersStale) {
          to_manual();  // encoders are back
          joystick_released_ = !deflected;
        }
        break;
    }
  }

  out.state = state_;
  out.reason = reason_;
  out.door_icon = (state_ == AidState::kDoorAvailable || state_ == AidState::kStopped) && in.door_available && sensors_fresh;
  switch (state_) {
    case AidState::kManual:
    case AidState::kDoorAvailable:
      out.command = joystick_released_ ? manual : VelocityCommand{};
      out.drive = true;
      break;
    case AidState::kTraversing:
      out.command = in.plan;
      out.drive = true;
      break;
    case AidState::kDone:
    case AidState::kStopped:
      out.command = {};
      out.drive = false;
      break;
  }
  return out;
}

}  // namespace copilot
