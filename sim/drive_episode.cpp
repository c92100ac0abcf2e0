#include "sim/drive_episode.h"

#include <cstdio>
#include <optional>
#include <ostream>

#include "sim/sim_clock.h"
#include "stack/io/candump_log.h"
#include "stack/io/loopback_bus.h"
#include "worlds/world_geometry.h"

namespace copilot::sim {

bus::LoopbackFaults loopback_faults(const worlds::Scenario& scenario) {
  bus::LoopbackFaults faults;
  faults.latency_s = scenario.faults.can.latency_s;
  faults.jitter_s = scenario.faults.can.jitter_s;
  faults.drop_probability = scenario.faults.can.drop_probability;
  faults.corrupt_probability = scenario.faults.can.corrupt_probability;
  return faults;
}

DriveResult run_drive(const worlds::Scenario& scenario, const ChairModel& chair, const DemandScript& script,
                      const DriveOptions& options) {
  const worlds::WorldGeometry geometry = worlds::build_world(scenario);
  PhysicsWorld physics(scenario, geometry, chair, options.physics);

  const bus::LoopbackFaults faults = loopback_faults(scenario);
  bus::LoopbackHub hub(scenario.seed);
  auto stack_bus = hub.connect("stack", faults);
  auto motor_bus = hub.connect("motor_controller", faults);
  auto listener = options.bus_log ? hub.connect("listener") : nullptr;
  std::optional<bus::CandumpWriter> log;
  if (options.bus_log) log.emplace(*options.bus_log, "can0");

  MotorControllerNode controller(*motor_bus, chair.encoder_ticks_per_rev, options.controller);
  bus::FrameEncoder stack_tx;
  bus::FrameReceiver stack_rx;
  bus::Encoders last_encoders;

  const double duration = options.duration_s >= 0.0 ? options.duration_s : script.end_s() + 2.0;
  const auto end_tick = static_cast<std::int64_t>(duration * SimClock::kTicksPerSecond + 0.5);
  DriveResult result;
  result.trajectory.reserve(static_cast<std::size_t>(duration * 100.0) + 2);
  for (SimClock clock; clock.tick <= end_tick; clock.advance()) {
    if (clock.bus_due()) {
      const double t = clock.now_s();
      hub.advance_to(t);
      while (auto f = stack_bus->receive(0.0)) {
        bus::ChairMessage m;
        if (stack_rx.receive(f->frame, m) != bus::DecodeError::kNone) continue;
        if (const auto* e = std::get_if<bus::Encoders>(&m)) {
          last_encoders = *e;
          ++result.encoder_frames;
        }
      }
      const DemandRow row = script.at(t);
      if (row.send) stack_bus->send(stack_tx.encode(bus::MotorDemand{row.left, row.right, true}));
      controller.on_bus_tick(t, physics.wheel_angle_rad(Side::kLeft), physics.wheel_angle_rad(Side::kRight));
      physics.set_command(controller.command());
      if (listener) {
        while (auto f = listener->receive(0.0)) log->write(f->t_s, f->frame);
      }
      const auto pose = physics.chair_pose2();
      result.trajectory.push_back({t, pose.x(), pose.y(), pose.yaw_rad, physics.forward_speed_mps(),
                                   physics.yaw_rate_radps(), last_encoders.left_ticks, last_encoders.right_ticks,
                                   controller.command().brake});
    }
    if (clock.physics_due()) physics.step();
  }
  result.contacts = physics.contacts();
  return result;
}

void write_trajectory_csv(std::ostream& out, const std::vector<TrajectorySample>& trajectory) {
  out << "t_s,x_m,y_m,yaw_rad,speed_mps,yaw_rate_radps,left_ticks,right_ticks,braking\n";
  char line[256];
  for (const auto& s : trajectory) {
    std::snprintf(line, sizeof line, "%.4f,%.6f,%.6f,%.6f,%.5f,%.5f,%d,%d,%d\n", s.t_s, s.x_m, s.y_m, s.yaw_rad,
                  s.speed_mps, s.yaw_rate_radps, s.left_ticks, s.right_ticks, s.braking ? 1 : 0);
    out << line;
  }
}

}  // namespace copilot::sim
