#pragma once
// Shared control (the CoPilot user interface): the user drives (MANUAL); once
// the door tracker offers a door the display shows the door icon
// (DOOR_AVAILABLE); one press of the CoPilot button, or a tap on a head-array
// switch, hands the chair to the planner (TRAVERSING) until the goal is
// reached (DONE). Any joystick deflection past a threshold, or any head-array
// switch, during a traversal returns control to the user in the same control
// period. A lost door, a blocked path, or stale sensors or encoders stop the
// chair (STOPPED) with the reason shown; the button resumes, the joystick takes over.

#include <cstdint>

#include "stack/planning/local_planner.h"

namespace copilot {

class ParamReader;

// The same values as bus::ControlState / bus::StopReason (checked where they meet).
enum class AidState : std::uint8_t { kManual = 0, kDoorAvailable = 1, kTraversing = 2, kDone = 3, kStopped = 4 };
enum class StopCause : std::uint8_t {
  kNone = 0,
  kDoorLost = 1,
  kPathBlocked = 2,
  kSensorsStale = 3,
  kEncodersStale = 4,
  kUserOverride = 5,
  kFault = 6,
};
const char* name(AidState s);
const char* name(StopCause c);

struct SharedControlParams {
  double manual_max_mps{0.8};       // full forward joystick
  double manual_max_rps{0.8};       // full sideways joystick
  double deadband{0.08};            // joystick fraction ignored around centre
  double override_threshold{0.2};   // joystick fraction that takes control back during a traversal
  double head_array_mps{0.4};       // head array: the back pad drives forward at this speed
  double head_array_rps{0.5};       // ... the side pads turn at this rate
  double tap_max_s{0.6};            // a head-array press released within this is a tap, not driving
  double joystick_timeout_s{0.1};   // older joystick input counts as centred
  double sensors_timeout_s{0.3};    // depth older than this is stale
  double encoders_timeout_s{0.1};   // encoders older than this are stale
  double done_hold_s{2.0};          // DONE returns to MANUAL after this
};
void load(ParamReader& r, SharedControlParams& p);

// What the state machine sees each control period.
struct SharedControlInputs {
  double t_s{0.0};
  double joystick_x{0.0};           // -1 (left) .. 1 (right)
  double joystick_y{0.0};           // -1 (reverse) .. 1 (forward)
  double joystick_stamp_s{-1e9};    // when that was received
  bool head_array_mode{false};      // the input device is in head-array drive mode
  bool pad_back{false}, pad_left{false}, pad_right{false};  // head-array pads held
  bool traverse_pressed{false};     // the CoPilot button went down this period
  bool head_array_tapped{false};    // a head-array tap completed this period
  bool head_array_pressed{false};   // a head-array pad went down this period
  bool door_available{false};       // the tracker offers a door
  bool door_lost{false};            // during a traversal: the committed door is gone
  bool plan_valid{false};           // the local planner has an admissible trajectory
  VelocityCommand plan;             // ... and its command
  bool at_goal{false};              // the chair reached G
  double sensors_stamp_s{-1e9};     // last depth frame
  double encoders_stamp_s{-1e9};    // last ENCODERS frame
  bool fault{false};                // the stack itself is broken (an exception, a bad configuration)
};

struct SharedControlOutput {
  AidState state{AidState::kManual};
  StopCause reason{StopCause::kNone};  // why the last traversal ended or the chair stopped
  bool door_icon{false};
  VelocityCommand command;             // body velocity to the wheel controller
  bool drive{false};                   // false: bring the chair to rest and release the drive
  bool traversal_started{false};       // this period (the planner and path start afresh)
};

class SharedControl {
 public:
  explicit SharedControl(const SharedControlParams& params = {}) : p_(params) {}
  SharedControlOutput step(const SharedControlInputs& in);
  AidState state() const { return state_; }
  StopCause reason() const { return reason_; }

 private:
  VelocityCommand manual_command(const SharedControlInputs& in, bool& deflected) const;

  SharedControlParams p_;
  AidState state_{AidState::kManual};
  StopCause reason_{StopCause::kNone};
  double done_since_s_{0.0};
  bool joystick_released_{true};  // after a stop, the joystick must come back to centre before it drives
};

}  // namespace copilot
