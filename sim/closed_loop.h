#pragma once
// The lockstep closed loop (issue 7): the unchanged stack (stack::Copilot)
// drives the simulated chair. Physics at 240 Hz, bus at 100 Hz, both depth
// sensors at 30 Hz, all on one integer clock; the simulated user and motor
// controller are nodes on the loopback bus; the scenario's faults are applied.
// Same scenario, same seed, same build: the same episode, bit for bit.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "sim/motor_controller.h"
#include "sim/physics_world.h"
#include "sim/sensor/structured_light_model.h"
#include "sim/simulated_user.h"
#include "stack/app/copilot.h"
#include "stack/core/chair_model.h"
#include "worlds/scenario.h"

namespace copilot::sim {

enum class Outcome : std::uint8_t {
  kSuccess,          // through the door to the goal without contact (negatives: never offered, no contact)
  kNeverDetected,    // a passable door, never offered
  kWrongOpening,     // offered or traversed an opening that is not the door (negatives: any offer)
  kCollision,        // the chair touched the world or a pedestrian
  kTimeout,          // the time limit passed first
  kStoppedBlocked,   // the stack stopped for a blocked path and never got going again
  kAbortedByUser,    // the user took control back (the override profile)
  kStackFault,       // the stack stopped for a fault or stale inputs and stayed stopped
};
inline constexpr int kOutcomeCount = 8;
const char* name(Outcome o);

struct EpisodeParams {
  StructuredLightParams sensor{structured_light_preset("carmine-1.09")};
  CopilotConfig stack;
  PhysicsParams physics;
  MotorControllerParams controller;
  SimulatedUserParams user;
  // The stack's depth LUTs, one per chair sensor (calibrate_simulated_chair), or empty: the stack
  // runs on the units' raw depth, their distortion uncorrected.
  std::vector<std::optional<DepthLut>> luts;
  double match_m{0.3};          // a traversed door this close to the true opening's centre is the right one
  std::string record_dir;       // non-empty: keep a replayable record there (see write_record)
  std::string bridge_socket;    // non-empty: the stack runs in a `copilot` process connected at this UNIX socket
  double bridge_timeout_s{30.0};  // how long to wait for it to connect
};

struct EpisodeSample {
  double t_s{0.0};
  double x_m{0.0}, y_m{0.0}, yaw_rad{0.0};  // ground truth, world
  double speed_mps{0.0}, yaw_rate_rps{0.0};
  std::uint8_t state{0};                    // the stack's AidState
  bool door_icon{false};
};

struct StageTimes {
  double depth_s{0.0};    // rendering + structured-light model, both sensors
  double stack_s{0.0};    // Copilot::step
  double physics_s{0.0};  // Bullet
  double other_s{0.0};    // bus, user, motor controller, bookkeeping
};

struct EpisodeResult {
  std::string scenario;
  std::uint64_t seed{0};
  bool passable{false};            // a door the chair should be offered
  double clear_width_m{0.0};
  double start_x_m{0.0}, start_y_m{0.0}, start_yaw_deg{0.0};
  std::string user_profile;
  Outcome outcome{Outcome::kTimeout};
  std::string detail;              // what happened, one line
  double sim_time_s{0.0};
  double wall_time_s{0.0};
  bool offered{false};             // the door icon was shown at some point
  bool lined_up{false};            // no icon while it waited, the user drove to line up with the door
  int backed_off{0};               // times the user backed the stuck chair off to try again
  double detection_distance_m{-1.0};  // chair to the true door centre when the icon first showed
  double time_to_traverse_s{-1.0}; // first press to DONE
  double path_length_m{0.0};
  double min_clearance_m{-1.0};    // footprint to the frame while in the opening (< 0: never in it)
  double peak_lateral_acc_mps2{0.0};
  double door_x_m{0.0}, door_y_m{0.0}, door_width_m{0.0};  // the stack's door (world) when the traversal started
  int contacts{0};
  bool pedestrian_contact{false};
  StageTimes times;
  std::vector<EpisodeSample> trajectory;  // at 100 Hz
};

EpisodeResult run_episode(const worlds::Scenario& scenario, const ChairModel& chair, const EpisodeParams& params);

// One JSON object on one line (results.jsonl), trajectory left out.
std::string to_json(const EpisodeResult& r);
// trajectory.csv
void write_trajectory_csv(std::ostream& out, const std::vector<EpisodeSample>& trajectory);

}  // namespace copilot::sim
