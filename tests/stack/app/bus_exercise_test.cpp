#include "stack/app/bus_exercise.h"

#include <gtest/gtest.h>

#include <sstream>

#include "stack/io/candump_log.h"

namespace copilot {
namespace {

std::uint64_t ok(const BusNodeReport& n) { return n.received[static_cast<std::size_t>(bus::DecodeError::kNone)]; }

TEST(BusExercise, CleanBusDeliversEverything) {
  BusExerciseParams p;
  std::ostringstream log;
  const BusExerciseReport r = run_bus_exercise(p, &log);
  ASSERT_EQ(r.nodes.size(), 3u);
  std::uint64_t sent = 0;
  for (const auto& n : r.nodes) sent += n.sent;
  EXPECT_EQ(r.wire.sent, sent);
  EXPECT_EQ(r.wire.dropped, 0u);
  // Each node receives every frame of the other two, all accepted.
  for (std::size_t i = 0; i < r.nodes.size(); ++i) {
    EXPECT_EQ(ok(r.nodes[i]), sent - r.nodes[i].sent) << r.nodes[i].node;
    EXPECT_EQ(r.nodes[i].lost_inferred, 0u);
  }
  EXPECT_EQ(r.logged_frames, sent);
  // The motor controller integrated the stack's demand; the stack saw the result.
  EXPECT_NE(r.final_left_ticks, 0);
  // The log is valid candump -L.
  std::istringstream lines(log.str());
  std::string line;
  std::size_t n = 0;
  for (; std::getline(lines, line); ++n) {
    bus::CandumpRecord rec;
    ASSERT_TRUE(bus::parse_candump_line(line, rec, nullptr)) << line;
  }
  EXPECT_EQ(n, sent);
}

TEST(BusExercise, InjectedFaultsShowUpAsDropsAndChecksumRejects) {
  BusExerciseParams p;
  p.duration_s = 5.0;
  p.faults.drop_probability = 0.05;
  p.faults.corrupt_probability = 0.02;
  p.faults.latency_s = 0.02;
  const BusExerciseReport r = run_bus_exercise(p, nullptr);
  EXPECT_GT(r.wire.dropped, 0u);
  EXPECT_GT(r.wire.corrupted, 0u);
  std::uint64_t bad_crc = 0;
  std::uint64_t lost = 0;
  for (const auto& n : r.nodes) {
    bad_crc += n.received[static_cast<std::size_t>(bus::DecodeError::kBadChecksum)];
    lost += n.lost_inferred;
  }
  // Every corrupted frame reaches the two other nodes and fails its CRC at both.
  EXPECT_EQ(bad_crc, 2 * r.wire.corrupted);
  // Counters see the gaps left by drops and rejected frames (jumps beyond the
  // tolerance are rejected instead of counted, so lost <= the gaps).
  EXPECT_GT(lost, r.wire.dropped);
  EXPECT_LE(lost, 2 * (r.wire.dropped + r.wire.corrupted));
}

TEST(BusExercise, DeterministicForASeed) {
  BusExerciseParams p;
  p.faults.drop_probability = 0.1;
  std::ostringstream a, b;
  run_bus_exercise(p, &a);
  run_bus_exercise(p, &b);
  EXPECT_EQ(a.str(), b.str());
  p.seed = 2;
  std::ostringstream c;
  run_bus_exercise(p, &c);
  EXPECT_NE(a.str(), c.str());
}

}  // namespace
}  // namespace copilot
