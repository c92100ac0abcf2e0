#include "stack/app/bus_exercise.h"

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>

#include "stack/io/candump_log.h"

namespace copilot {
namespace {

struct Node {
  Node(bus::LoopbackHub& hub, const std::string& name, const bus::LoopbackFaults& faults)
      : bus(hub.connect(name, faults)) {
    report.node = name;
  }

  BusNodeReport report;
  std::unique_ptr<bus::CanBus> bus;
  bus::FrameEncoder encoder;
  bus::FrameReceiver receiver;

  void send(const bus::ChairMessage& m) {
    bus->send(encoder.encode(m));
    ++report.sent;
  }
  // Drains what is due; calls on_message for each accepted frame.
  template <class F>
  void drain(F&& on_message) {
    while (auto f = bus->receive(0.0)) {
      bus::ChairMessage m;
      const bus::DecodeError e = receiver.receive(f->frame, m);
      ++report.received[static_cast<std::size_t>(e)];
      if (e == bus::DecodeError::kNone) on_message(m);
    }
    report.lost_inferred = receiver.lost_frames();
  }
};

}  // namespace

BusExerciseReport run_bus_exercise(const BusExerciseParams& p, std::ostream* candump_log) {
  bus::LoopbackHub hub(p.seed);
  Node stack(hub, "stack", p.faults);
  Node motor(hub, "motor_controller", p.faults);
  Node input(hub, "input", p.faults);
  auto sniffer = hub.connect("sniffer");
  std::optional<bus::CandumpWriter> log;
  if (candump_log) log.emplace(*candump_log, "can0");

  bus::MotorDemand last_demand;
  double left_ticks = 0.0;
  double right_ticks = 0.0;
  bus::Encoders last_encoders;
  constexpr double kTicksPerSecondAtFull = 8000.0;
  const int steps = static_cast<int>(std::lround(p.duration_s / 0.01));
  for (int k = 0; k < steps; ++k) {
    const double t = 0.01 * k;
    hub.advance_to(t);
    // Every node reads what has arrived by now.
    stack.drain([&](const bus::ChairMessage& m) {
      if (const auto* e = std::get_if<bus::Encoders>(&m)) last_encoders = *e;
    });
    motor.drain([&](const bus::ChairMessage& m) {
      if (const auto* d = std::get_if<bus::MotorDemand>(&m)) last_demand = *d;
    });
    input.drain([](const bus::ChairMessage&) {});
    while (auto f = sniffer->receive(0.0)) {
      if (log) log->write(f->t_s, f->frame);
    }
    // 100 Hz traffic.
    const double demand = 0.4 * std::sin(2.0 * std::numbers::pi * 0.5 * t);
    stack.send(bus::MotorDemand{demand, 0.9 * demand, true});
    if (last_demand.enable) {
      left_ticks += 0.01 * kTicksPerSecondAtFull * last_demand.left;
      right_ticks += 0.01 * kTicksPerSecondAtFull * last_demand.right;
    }
    motor.send(bus::Encoders{bus::wrap_ticks(std::llround(left_ticks)), bus::wrap_ticks(std::llround(right_ticks))});
    input.send(bus::Joystick{0, static_cast<int>(std::lround(30.0 * std::sin(t)))});
    // Events and 10 Hz traffic.
    if (k == steps / 2) input.send(bus::InputEvent{bus::InputId::kTraverseButton, true, bus::DriveMode::kJoystick});
    if (k == steps / 2 + 10) input.send(bus::InputEvent{bus::InputId::kTraverseButton, false, bus::DriveMode::kJoystick});
    if (k % 10 == 0) {
      stack.send(bus::Display{bus::ControlState::kManual, bus::StopReason::kNone, false});
      stack.send(bus::Heartbeat{bus::NodeId::kStack, bus::NodeState::kOperational, 0});
      motor.send(bus::Heartbeat{bus::NodeId::kMotorController, bus::NodeState::kOperational, 0});
      input.send(bus::Heartbeat{bus::NodeId::kInput, bus::NodeState::kOperational, 0});
    }
  }
  // Let everything in flight arrive.
  hub.advance_to(0.01 * steps + p.faults.latency_s + p.faults.jitter_s + 0.01);
  stack.drain([&](const bus::ChairMessage& m) {
    if (const auto* e = std::get_if<bus::Encoders>(&m)) last_encoders = *e;
  });
  motor.drain([](const bus::ChairMessage&) {});
  input.drain([](const bus::ChairMessage&) {});
  while (auto f = sniffer->receive(0.0)) {
    if (log) log->write(f->t_s, f->frame);
  }

  BusExerciseReport r;
  r.nodes = {stack.report, motor.report, input.report};
  r.wire = hub.stats();
  r.logged_frames = log ? log->lines() : 0;
  r.final_left_ticks = last_encoders.left_ticks;
  return r;
}

}  // namespace copilot
