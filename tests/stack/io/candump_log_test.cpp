#include "stack/io/candump_log.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "stack/io/chair_protocol.h"
#include "tests/support/run_python.h"
#include "stack/io/loopback_bus.h"

namespace copilot::bus {
namespace {

TEST(CandumpLog, FormatsLikeCandumpL) {
  can_frame f{};
  f.can_id = 0x123;
  f.len = 4;
  f.data[0] = 0xDE;
  f.data[1] = 0xAD;
  f.data[2] = 0xBE;
  f.data[3] = 0xEF;
  EXPECT_EQ(format_candump_line(1700000000.123456, "can0", f), "(1700000000.123456) can0 123#DEADBEEF");
  EXPECT_EQ(format_candump_line(0.0000004, "vcan0", f), "(0.000000) vcan0 123#DEADBEEF");
  EXPECT_EQ(format_candump_line(1.9999996, "can0", f), "(2.000000) can0 123#DEADBEEF");
  can_frame ext = f;
  ext.can_id = 0x1ABCDEF0 | CAN_EFF_FLAG;
  EXPECT_EQ(format_candump_line(1.5, "can0", ext), "(1.500000) can0 1ABCDEF0#DEADBEEF");
  can_frame rtr{};
  rtr.can_id = 0x7FF | CAN_RTR_FLAG;
  EXPECT_EQ(format_candump_line(1.5, "can0", rtr), "(1.500000) can0 7FF#R");
  can_frame empty{};
  empty.can_id = 0x010;
  EXPECT_EQ(format_candump_line(2.0, "can0", empty), "(2.000000) can0 010#");
}

TEST(CandumpLog, ParsesWhatItWrites) {
  const can_frame f = encode(Encoders{-5, 70000}, 11);
  CandumpRecord r;
  std::string error;
  ASSERT_TRUE(parse_candump_line(format_candump_line(12.5, "can0", f), r, &error)) << error;
  EXPECT_DOUBLE_EQ(r.t_s, 12.5);
  EXPECT_EQ(r.interface, "can0");
  EXPECT_EQ(r.frame.can_id, f.can_id);
  ASSERT_EQ(r.frame.len, f.len);
  for (int i = 0; i < f.len; ++i) EXPECT_EQ(r.frame.data[i], f.data[i]);
}

TEST(CandumpLog, MalformedLinesSayWhatIsWrong) {
  const std::pair<const char*, const char*> cases[] = {
      {"1.0 can0 123#00", "expected '(timestamp)'"},
      {"(1.0 can0 123#00", "no ')'"},
      {"(abc) can0 123#00", "bad timestamp"},
      {"(1.0) can0 12300", "no '#'"},
      {"(1.0) can0 1234#00", "3 or 8 hex digits"},
      {"(1.0) can0 12G#00", "bad id"},
      {"(1.0) can0 800#00", "exceeds 11 bits"},
      {"(1.0) can0 123#0", "odd number"},
      {"(1.0) can0 123#000102030405060708", "longer than 8 bytes"},
      {"(1.0) can0 123#0X", "bad hex byte"},
      {"(1.0)can0 123#00", "expected a space"},
  };
  for (const auto& [line, expected] : cases) {
    CandumpRecord r;
    std::string error;
    EXPECT_FALSE(parse_candump_line(line, r, &error)) << line;
    EXPECT_NE(error.find(expected), std::string::npos) << line << " -> " << error;
  }
}

TEST(CandumpLog, ReadFileNamesTheBadLine) {
  const std::string path = ::testing::TempDir() + "/bad.log";
  std::ofstream(path) << "(1.000000) can0 123#00\n(1.010000) can0 123#0\n";
  try {
    read_candump_file(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2: not a candump -L line"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_candump_file("/nonexistent/bus.log"), std::runtime_error);
}

// A scripted exchange through LoggingBus on the loopback, logged and then
// read back by python-can (Debian's python3-can), a reader no one here wrote.
TEST(CandumpLog, PythonCanReadsBackEveryIdAndByte) {
  const std::string path = ::testing::TempDir() + "/exchange.log";
  std::vector<can_frame> expected;
  std::vector<double> expected_t;
  {
    std::ofstream out(path);
    CandumpWriter writer(out, "can0");
    LoopbackHub hub(4);
    LoopbackFaults slow;
    slow.latency_s = 0.002;
    auto stack_raw = hub.connect("stack");
    auto motor = hub.connect("motor_controller", slow);
    LoggingBus stack(*stack_raw, writer);
    FrameEncoder stack_tx, motor_tx;
    for (int k = 0; k < 50; ++k) {
      hub.advance_to(0.01 * k + 1700000000.0);
      const can_frame demand = stack_tx.encode(MotorDemand{0.01 * k, -0.01 * k, k % 7 != 0});
      stack.send(demand);
      expected.push_back(demand);
      expected_t.push_back(hub.now_s());
      motor->send(motor_tx.encode(Encoders{k * 1000, -k * 900}));
      hub.advance_to(hub.now_s() + 0.005);
      while (auto got = stack.receive(0.0)) {
        expected.push_back(got->frame);
        expected_t.push_back(got->t_s);
      }
      if (k % 10 == 0) {
        const can_frame hb = stack_tx.encode(Heartbeat{NodeId::kStack, NodeState::kOperational, 0});
        stack.send(hb);
        expected.push_back(hb);
        expected_t.push_back(hub.now_s());
      }
    }
    EXPECT_EQ(writer.lines(), expected.size());
  }
  const std::string script =
      "import can, sys\n"
      "for m in can.CanutilsLogReader(sys.argv[1]):\n"
      "    print('%.6f %s %X %d %s' % (m.timestamp, m.channel, m.arbitration_id, m.dlc, m.data.hex()))\n";
  const auto [status, output] = copilot::testing::run_python("read_log", script, path, true);
  ASSERT_EQ(status, 0) << "python-can failed (is python3-can installed? ./dev deps):\n" << output;
  std::istringstream lines(output);
  std::string line;
  std::size_t i = 0;
  for (; std::getline(lines, line); ++i) {
    ASSERT_LT(i, expected.size()) << "python-can read more frames than were written: " << line;
    std::istringstream fields(line);
    double t = 0;
    std::string channel, data_hex;
    unsigned id = 0;
    int dlc = 0;
    fields >> t >> channel >> std::hex >> id >> std::dec >> dlc >> data_hex;
    const can_frame& f = expected[i];
    EXPECT_NEAR(t, expected_t[i], 1e-5) << line;
    EXPECT_EQ(channel, "can0");
    EXPECT_EQ(id, f.can_id) << line;
    ASSERT_EQ(dlc, f.len) << line;
    char hex[17] = {};
    for (int b = 0; b < f.len; ++b) std::snprintf(hex + 2 * b, 3, "%02x", f.data[b]);
    EXPECT_EQ(data_hex, hex) << line;
  }
  EXPECT_EQ(i, expected.size());
}

}  // namespace
}  // namespace copilot::bus
