#pragma once
// Bullet physics of one scenario: the static world from worlds::WorldGeometry,
// kinematic pedestrians, and the chair from the URDF as a Featherstone
// multibody (chassis with seat and user, two drive wheels on revolute joints,
// four swivel casters), driven by a DC motor model per wheel. Every contact
// between the chair and anything but the floor under its wheels is recorded.
// Deterministic: the same scenario and commands give bit-identical states.

#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "sim/motor_model.h"
#include "stack/core/chair_model.h"
#include "stack/core/pose.h"
#include "worlds/scenario.h"
#include "worlds/world_geometry.h"

namespace copilot::sim {

struct PhysicsParams {
  MotorParams motor;
  double wheel_friction{1.0};    // drive tyre on floor (Bullet multiplies the two bodies' values)
  double caster_friction{0.8};
  double floor_friction{1.0};
  double world_friction{0.6};    // walls, furniture
  double caster_damping_nms{0.05};  // swivel and caster-wheel bearings
  // The casters are sprung (as on mid-wheel-drive chairs): without suspension a
  // rigid six-wheeled chassis shares its weight arbitrarily and a drive wheel slips.
  double caster_spring_n_per_m{15000.0};
  double caster_damper_ns_per_m{400.0};
  double caster_preload_fraction{0.08};   // of the chair's weight, over all four casters at rest height
  double caster_travel_m{0.02};           // to the end stops, each way
  double contact_distance_m{0.001}; // closer than this counts as touching
  int solver_iterations{10};       // sequential-impulse iterations per step (with plain friction rows results settle by 10)
  double pedestrian_gap_m{0.15};   // a pedestrian waits rather than step this close to the chair (beyond its radius)
};

enum class Side { kLeft = 0, kRight = 1 };

// What the motor controller applies to the motors.
struct WheelCommand {
  double left{0.0};   // demand, fraction of bus voltage
  double right{0.0};
  bool brake{true};
};

// One touch between the chair and the world: recorded when it begins.
struct Contact {
  double t_s{0.0};
  Eigen::Vector3d position_m{Eigen::Vector3d::Zero()};  // world frame, on the chair's surface
  std::string chair_body;  // "chassis", "left_drive_wheel_joint", ...
  std::string other;       // the world part ("stop_left", "door_leaf_0") or "pedestrian_0"
  double depth_m{0.0};     // penetration (positive) at the first point
};

class PhysicsWorld {
 public:
  // The chair starts at rest at the scenario's start pose. Throws std::runtime_error
  // if the chair model cannot be built (e.g. a body without mass).
  PhysicsWorld(const worlds::Scenario& scenario, const worlds::WorldGeometry& geometry, const ChairModel& chair,
               const PhysicsParams& params = {});
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  void set_command(const WheelCommand& command) { command_ = command; }
  // Advances by one physics period (1/240 s).
  void step();

  double time_s() const { return time_s_; }
  // Ground truth T_world_vehicle (vehicle frame origin: on the ground between the drive wheels).
  Transform3<frame::World, frame::Vehicle> chair_pose() const;
  Transform2<frame::World, frame::Vehicle> chair_pose2() const { return chair_pose().planar(); }
  // Forward speed (m/s) and yaw rate (rad/s) of the vehicle frame.
  double forward_speed_mps() const;
  double yaw_rate_radps() const;
  // Accumulated drive-wheel rotation relative to the chassis since the start (rad, forward positive).
  double wheel_angle_rad(Side side) const;
  double wheel_speed_radps(Side side) const;
  // Where each pedestrian stands now (scenario order). Pedestrians walk their
  // paths on schedule but, like people, do not walk into the chair: one whose
  // next half metre of path passes within PhysicsParams::pedestrian_gap_m of
  // the chair's footprint (and closer than it is now) waits. It does not step
  // aside for a chair that drives into it.
  const std::vector<Eigen::Vector2d>& pedestrian_positions() const { return pedestrian_xy_; }
  // Contacts recorded so far (each begins when a pair starts touching).
  const std::vector<Contact>& contacts() const { return contacts_; }

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  WheelCommand command_;
  double time_s_{0.0};
  std::vector<Contact> contacts_;
  std::vector<Eigen::Vector2d> pedestrian_xy_;
  std::vector<double> pedestrian_walked_m_;
};

}  // namespace copilot::sim
