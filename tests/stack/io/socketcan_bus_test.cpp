#include "stack/io/socketcan_bus.h"

#include <gtest/gtest.h>

#include <net/if.h>

#include "stack/io/chair_protocol.h"

namespace copilot::bus {
namespace {

// The kernel-facing tests need AF_CAN and a vcan0 interface
// (modprobe vcan && ip link add vcan0 type vcan && ip link set up vcan0).
// Returns why the test cannot run here, or "" if it can.
std::string vcan0_missing() {
  std::string why;
  if (!socketcan_supported(&why)) return "SocketCAN unavailable here: " + why;
  if (if_nametoindex("vcan0") == 0) return "no vcan0 interface (ip link add vcan0 type vcan)";
  return "";
}

TEST(SocketCanBus, ErrorNamesTheInterfaceAndReason) {
  // Runs everywhere: without AF_CAN the reason is the kernel; with it, the missing interface.
  try {
    SocketCanBus bus("nosuchcan7");
    FAIL() << "opened a non-existent interface";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("socketcan://nosuchcan7: "), std::string::npos) << what;
    std::string why;
    if (socketcan_supported(&why)) {
      EXPECT_NE(what.find("no such interface"), std::string::npos) << what;
    } else {
      EXPECT_NE(what.find("no CAN support"), std::string::npos) << what;
    }
  }
}

TEST(SocketCanBus, RejectsAnOverlongInterfaceName) {
  EXPECT_THROW(SocketCanBus(std::string(IFNAMSIZ + 4, 'x')), std::runtime_error);
}

TEST(SocketCanBus, FramesCrossVcan0BetweenTwoSockets) {
  if (const std::string why = vcan0_missing(); !why.empty()) GTEST_SKIP() << why;
  SocketCanBus a("vcan0");
  SocketCanBus b("vcan0");
  const can_frame sent = encode(MotorDemand{0.5, -0.5, true}, 3);
  ASSERT_TRUE(a.send(sent));
  const auto got = b.receive(1.0);
  ASSERT_TRUE(got.has_value());
  Decoded d;
  ASSERT_EQ(decode(got->frame, d), DecodeError::kNone);
  EXPECT_DOUBLE_EQ(std::get<MotorDemand>(d.message).left, 0.5);
  EXPECT_GT(got->t_s, 1.6e9);  // kernel timestamp, epoch seconds
  EXPECT_FALSE(b.receive(0.05).has_value());
}

}  // namespace
}  // namespace copilot::bus
