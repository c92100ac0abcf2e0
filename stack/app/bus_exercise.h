#pragma once
// A scripted exchange between the chair-bus nodes on the in-process loopback:
// the stack streams MOTOR_DEMAND, the motor controller answers with ENCODERS,
// the input device sends JOYSTICK and a button press, everyone sends HEARTBEAT.
// Shows how the protocol's counters and checksums see injected faults.

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "stack/io/chair_protocol.h"
#include "stack/io/loopback_bus.h"

namespace copilot {

struct BusExerciseParams {
  double duration_s{2.0};    // simulated time
  std::uint64_t seed{1};     // fault streams
  bus::LoopbackFaults faults;  // applied to every sending node
};

struct BusNodeReport {
  std::string node;
  std::uint64_t sent{0};
  std::array<std::uint64_t, bus::kDecodeErrorCount> received{};  // by decode outcome
  std::uint64_t lost_inferred{0};                                // from counter steps
};

struct BusExerciseReport {
  std::vector<BusNodeReport> nodes;
  bus::LoopbackStats wire;
  std::size_t logged_frames{0};
  std::int32_t final_left_ticks{0};  // what the stack last decoded from ENCODERS
};

// Runs the exchange; if candump_log is given, a listening node writes every
// frame that reached the wire to it in candump -L format.
BusExerciseReport run_bus_exercise(const BusExerciseParams& params, std::ostream* candump_log);

}  // namespace copilot
