// The DBC file documents the wire format the C++ codec produces: frames encoded
// here are decoded by canmatrix (Debian's python3-canmatrix) from
// stack/io/copilot_chair.dbc alone, and their CRC recomputed in Python from the
// algorithm the DBC's comment states.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "stack/io/chair_protocol.h"
#include "tests/support/run_python.h"

namespace copilot::bus {
namespace {

struct Expect {
  ChairMessage message;
  std::map<std::string, long> raw;  // signal -> raw value canmatrix must read
};

TEST(ChairDbc, CanmatrixDecodesEveryMessageAsTheCodecEncodedIt) {
  const std::vector<Expect> cases = {
      {MotorDemand{0.25, -0.999, true}, {{"demand_left", 250}, {"demand_right", -999}, {"enable", 1}}},
      {MotorDemand{-1.0, 1.0, false}, {{"demand_left", -1000}, {"demand_right", 1000}, {"enable", 0}}},
      {Encoders{-8388608, 8388607}, {{"left_ticks", -8388608}, {"right_ticks", 8388607}}},
      {Encoders{123456, -42}, {{"left_ticks", 123456}, {"right_ticks", -42}}},
      {Joystick{-100, 63}, {{"x", -100}, {"y", 63}}},
      {InputEvent{InputId::kHeadArrayRight, true, DriveMode::kHeadArray}, {{"input", 2}, {"pressed", 1}, {"drive_mode", 1}}},
      {Display{ControlState::kTraversing, StopReason::kSensorsStale, true}, {{"state", 2}, {"stop_reason", 3}, {"door_icon", 1}}},
      {Heartbeat{NodeId::kStack, NodeState::kOperational, 9}, {{"state", 1}, {"error_code", 9}}},
      {Heartbeat{NodeId::kMotorController, NodeState::kFault, 200}, {{"state", 3}, {"error_code", 200}}},
      {Heartbeat{NodeId::kInput, NodeState::kBoot, 0}, {{"state", 0}, {"error_code", 0}}},
      {Heartbeat{NodeId::kDisplay, NodeState::kStopped, 1}, {{"state", 2}, {"error_code", 1}}},
  };
  const std::string frames_path = ::testing::TempDir() + "/dbc_frames.txt";
  {
    std::ofstream out(frames_path);
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const can_frame f = encode(cases[i].message, static_cast<std::uint8_t>(i));
      out << f.can_id << " ";
      for (int b = 0; b < f.len; ++b) {
        char hex[3];
        std::snprintf(hex, sizeof hex, "%02x", f.data[b]);
        out << hex;
      }
      out << "\n";
    }
  }
  const std::string script =
      "import sys, warnings\n"
      "warnings.filterwarnings('ignore')\n"
      "import canmatrix, canmatrix.formats\n"
      "db = canmatrix.formats.loadp_flat(sys.argv[1])\n"
      "def crc8(bs):\n"
      "    c = 0xFF\n"
      "    for b in bs:\n"
      "        c ^= b\n"
      "        for _ in range(8):\n"
      "            c = ((c << 1) ^ 0x1D) & 0xFF if c & 0x80 else (c << 1) & 0xFF\n"
      "    return c ^ 0xFF\n"
      "for line in open(sys.argv[2]):\n"
      "    ident, data = line.split()\n"
      "    ident = int(ident); data = bytes.fromhex(data)\n"
      "    f = db.frame_by_id(canmatrix.ArbitrationId(ident))\n"
      "    crc_ok = crc8(bytes([ident & 0xFF, ident >> 8]) + data[:-1]) == data[-1]\n"
      "    sigs = ' '.join('%s=%d' % (k, v.raw_value) for k, v in f.decode(data).items())\n"
      "    print(f.name, f.size, int(crc_ok), sigs)\n";
  const auto [status, output] = copilot::testing::run_python(
      "dbc_decode", script, COPILOT_SOURCE_DIR "/stack/io/copilot_chair.dbc " + frames_path, false);
  ASSERT_EQ(status, 0) << "canmatrix failed (is python3-canmatrix installed? ./dev deps):\n" << output;

  std::istringstream lines(output);
  std::string line;
  std::size_t i = 0;
  for (; std::getline(lines, line) && i < cases.size(); ++i) {
    std::istringstream fields(line);
    std::string name;
    int size = 0, crc_ok = 0;
    fields >> name >> size >> crc_ok;
    const can_frame f = encode(cases[i].message, static_cast<std::uint8_t>(i));
    EXPECT_EQ(name, message_name(f.can_id)) << line;
    EXPECT_EQ(size, f.len) << line;
    EXPECT_EQ(crc_ok, 1) << "the DBC's stated CRC algorithm disagrees with the codec: " << line;
    std::map<std::string, long> got;
    for (std::string kv; fields >> kv;) {
      const auto eq = kv.find('=');
      got[kv.substr(0, eq)] = std::stol(kv.substr(eq + 1));
    }
    for (const auto& [signal, value] : cases[i].raw) {
      ASSERT_TRUE(got.count(signal)) << signal << " missing in " << line;
      EXPECT_EQ(got[signal], value) << signal << " in " << line;
    }
    EXPECT_EQ(got["counter"], static_cast<long>(i % 16)) << line;
    EXPECT_EQ(got["crc"], f.data[f.len - 1]) << line;
  }
  EXPECT_EQ(i, cases.size()) << output;
}

}  // namespace
}  // namespace copilot::bus
