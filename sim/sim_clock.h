#pragma once
// The lockstep clock: integer ticks of 1/1200 s, the least common multiple of
// the physics (240 Hz), bus (100 Hz) and depth sensor (30 Hz) rates, so every
// event lands exactly on a tick and no rounding drifts over a long episode.

#include <cstdint>

namespace copilot::sim {

struct SimClock {
  static constexpr std::int64_t kTicksPerSecond = 1200;
  static constexpr std::int64_t kPhysicsPeriod = kTicksPerSecond / 240;  // 5
  static constexpr std::int64_t kBusPeriod = kTicksPerSecond / 100;      // 12
  static constexpr std::int64_t kSensorPeriod = kTicksPerSecond / 30;    // 40
  static constexpr double kPhysicsDt_s = 1.0 / 240.0;
  static constexpr double kBusDt_s = 1.0 / 100.0;

  std::int64_t tick{0};

  double now_s() const { return static_cast<double>(tick) / kTicksPerSecond; }
  bool physics_due() const { return tick % kPhysicsPeriod == 0; }
  bool bus_due() const { return tick % kBusPeriod == 0; }
  bool sensor_due() const { return tick % kSensorPeriod == 0; }
  void advance() { ++tick; }
};

}  // namespace copilot::sim
