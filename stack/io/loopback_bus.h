#pragma once
// In-process chair bus for lockstep simulation: every node connected to one
// hub receives what the others send, after an injectable latency, with seeded
// drops and bit corruption. Time only moves with advance_to(). Single-threaded.

#include <cstdint>
#include <memory>
#include <string>

#include "stack/io/can_bus.h"

namespace copilot {
class ParamReader;
}

namespace copilot::bus {

// Faults applied to the frames one node sends (each frame is dropped or
// corrupted once, for every receiver alike, as on a shared wire).
struct LoopbackFaults {
  double latency_s{0.0};            // fixed delay from send to delivery
  double jitter_s{0.0};             // extra uniform delay in [0, jitter_s); order per sender is kept
  double drop_probability{0.0};     // chance a frame never arrives
  double corrupt_probability{0.0};  // chance one random data bit is flipped (the CRC should catch it)
};
void load(ParamReader& r, LoopbackFaults& f);
// Throws std::invalid_argument naming the field if a value is out of range.
void validate(const LoopbackFaults& f);

struct LoopbackStats {
  std::uint64_t sent{0};
  std::uint64_t dropped{0};
  std::uint64_t corrupted{0};
  std::uint64_t delivered{0};  // per receiver: a frame reaching three nodes counts three
};

class LoopbackHub {
 public:
  // seed: the scenario seed; each node's faults draw from rng_for(seed, "bus.loopback.<node>").
  explicit LoopbackHub(std::uint64_t seed);
  ~LoopbackHub();
  LoopbackHub(const LoopbackHub&) = delete;
  LoopbackHub& operator=(const LoopbackHub&) = delete;

  // A new node on this bus. Nodes share the hub's state, so they stay valid
  // if the hub object goes first. Throws std::invalid_argument for bad faults.
  std::unique_ptr<CanBus> connect(const std::string& node_name, const LoopbackFaults& faults = {});

  // Moves the bus clock forward (never back); frames due by then become receivable.
  void advance_to(double t_s);
  double now_s() const;
  LoopbackStats stats() const;

  struct State;

 private:
  std::shared_ptr<State> state_;
};

}  // namespace copilot::bus
