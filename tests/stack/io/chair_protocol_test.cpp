#include "stack/io/chair_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace copilot::bus {
namespace {

Decoded decode_ok(const can_frame& f) {
  Decoded d;
  EXPECT_EQ(decode(f, d), DecodeError::kNone);
  return d;
}

TEST(Crc8, MatchesTheSaeJ1850CheckValue) {
  const char* check = "123456789";
  const auto crc = static_cast<std::uint8_t>(crc8_j1850(reinterpret_cast<const std::uint8_t*>(check), 9) ^ 0xFF);
  EXPECT_EQ(crc, 0x4B);  // the catalogued check value of CRC-8/SAE-J1850
}

TEST(ChairProtocol, MotorDemandRoundTrips) {
  const can_frame f = encode(MotorDemand{0.25, -0.999, true}, 7);
  EXPECT_EQ(f.can_id, can_id::kMotorDemand);
  EXPECT_EQ(f.len, 7);
  const Decoded d = decode_ok(f);
  EXPECT_EQ(d.counter, 7);
  const auto m = std::get<MotorDemand>(d.message);
  EXPECT_DOUBLE_EQ(m.left, 0.25);
  EXPECT_DOUBLE_EQ(m.right, -0.999);
  EXPECT_TRUE(m.enable);
}

TEST(ChairProtocol, MotorDemandSaturatesAndRejectsNonFinite) {
  const auto m = std::get<MotorDemand>(decode_ok(encode(MotorDemand{1.7, -3.0, false}, 0)).message);
  EXPECT_DOUBLE_EQ(m.left, 1.0);
  EXPECT_DOUBLE_EQ(m.right, -1.0);
  EXPECT_FALSE(m.enable);
  const auto n = std::get<MotorDemand>(decode_ok(encode(MotorDemand{std::nan(""), 0.5, true}, 0)).message);
  EXPECT_DOUBLE_EQ(n.left, 0.0);  // a NaN demand goes out as zero, never as garbage
}

TEST(ChairProtocol, EncodersRoundTripIncludingWrap) {
  for (const std::int32_t ticks : {0, 1, -1, 123456, -8388608, 8388607}) {
    const auto e = std::get<Encoders>(decode_ok(encode(Encoders{ticks, -ticks / 2}, 3)).message);
    EXPECT_EQ(e.left_ticks, ticks);
    EXPECT_EQ(e.right_ticks, -ticks / 2);
  }
  EXPECT_EQ(wrap_ticks(8388608), -8388608);
  EXPECT_EQ(wrap_ticks(-8388609), 8388607);
  EXPECT_EQ(wrap_ticks(3LL * (1 << 24) + 5), 5);
  // A wheel turning forward through the wrap still gives a small positive delta.
  EXPECT_EQ(tick_delta(8388600, wrap_ticks(8388600 + 20)), 20);
  EXPECT_EQ(tick_delta(wrap_ticks(-8388600 - 20), -8388600), 20);
}

TEST(ChairProtocol, JoystickInputDisplayHeartbeatRoundTrip) {
  const auto j = std::get<Joystick>(decode_ok(encode(Joystick{-100, 57}, 15)).message);
  EXPECT_EQ(j.x, -100);
  EXPECT_EQ(j.y, 57);
  const auto clamped = std::get<Joystick>(decode_ok(encode(Joystick{300, -300}, 1)).message);
  EXPECT_EQ(clamped.x, 100);
  EXPECT_EQ(clamped.y, -100);

  const auto i = std::get<InputEvent>(decode_ok(encode(InputEvent{InputId::kHeadArrayBack, true, DriveMode::kHeadArray}, 2)).message);
  EXPECT_EQ(i.input, InputId::kHeadArrayBack);
  EXPECT_TRUE(i.pressed);
  EXPECT_EQ(i.mode, DriveMode::kHeadArray);

  const auto d = std::get<Display>(decode_ok(encode(Display{ControlState::kStopped, StopReason::kPathBlocked, true}, 4)).message);
  EXPECT_EQ(d.state, ControlState::kStopped);
  EXPECT_EQ(d.reason, StopReason::kPathBlocked);
  EXPECT_TRUE(d.door_icon);

  for (NodeId n : {NodeId::kStack, NodeId::kMotorController, NodeId::kInput, NodeId::kDisplay}) {
    const can_frame f = encode(Heartbeat{n, NodeState::kFault, 42}, 9);
    EXPECT_EQ(f.can_id, can_id::kHeartbeatBase + static_cast<canid_t>(n));
    const auto h = std::get<Heartbeat>(decode_ok(f).message);
    EXPECT_EQ(h.node, n);
    EXPECT_EQ(h.state, NodeState::kFault);
    EXPECT_EQ(h.error_code, 42);
    EXPECT_NE(message_name(f.can_id), nullptr);
  }
}

TEST(ChairProtocol, CounterUsesLowNibble) {
  EXPECT_EQ(decode_ok(encode(Joystick{}, 0x1F)).counter, 0x0F);
}

TEST(ChairProtocolReject, WrongIdLengthAndFrameKinds) {
  Decoded d;
  can_frame f = encode(Joystick{10, 10}, 0);
  can_frame unknown = f;
  unknown.can_id = 0x555;
  EXPECT_EQ(decode(unknown, d), DecodeError::kWrongId);
  can_frame ext = f;
  ext.can_id |= CAN_EFF_FLAG;
  EXPECT_EQ(decode(ext, d), DecodeError::kWrongId);
  can_frame rtr = f;
  rtr.can_id |= CAN_RTR_FLAG;
  EXPECT_EQ(decode(rtr, d), DecodeError::kWrongId);
  can_frame shorter = f;
  shorter.len = 3;
  EXPECT_EQ(decode(shorter, d), DecodeError::kWrongLength);
  can_frame longer = f;
  longer.len = 9;  // beyond classic CAN: must not read past data[]
  EXPECT_EQ(decode(longer, d), DecodeError::kWrongLength);
  EXPECT_STREQ(reason(DecodeError::kWrongLength), "wrong length");
}

TEST(ChairProtocolReject, EverySingleBitFlipIsCaught) {
  // CRC-8 detects every single-bit error in frames this short, id bits included.
  const ChairMessage messages[] = {MotorDemand{0.3, 0.3, true}, Encoders{1000, -1000}, Joystick{5, 80},
                                   InputEvent{}, Display{}, Heartbeat{NodeId::kInput, NodeState::kOperational, 0}};
  for (const auto& m : messages) {
    const can_frame good = encode(m, 5);
    for (int bit = 0; bit < 8 * good.len; ++bit) {
      can_frame bad = good;
      bad.data[bit / 8] = static_cast<std::uint8_t>(bad.data[bit / 8] ^ (1 << (bit % 8)));
      Decoded d;
      const DecodeError e = decode(bad, d);
      EXPECT_TRUE(e == DecodeError::kBadChecksum) << to_string(m) << " bit " << bit << ": " << reason(e);
    }
  }
  // The id is covered too: MOTOR_DEMAND's payload under ENCODERS' id... different length; use two
  // same-length messages (INPUT_EVENT and DISPLAY) and swap their ids.
  can_frame swapped = encode(InputEvent{}, 1);
  swapped.can_id = can_id::kDisplay;
  Decoded d;
  EXPECT_EQ(decode(swapped, d), DecodeError::kBadChecksum);
}

// Builds a frame with a valid CRC around arbitrary payload bytes.
can_frame with_crc(canid_t id, std::initializer_list<std::uint8_t> payload_and_counter) {
  can_frame f{};
  f.can_id = id;
  f.len = static_cast<std::uint8_t>(payload_and_counter.size() + 1);
  std::memcpy(f.data, payload_and_counter.begin(), payload_and_counter.size());
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(id & 0xFF), static_cast<std::uint8_t>(id >> 8)};
  f.data[f.len - 1] = static_cast<std::uint8_t>(crc8_j1850(f.data, f.len - 1u, crc8_j1850(id_bytes, 2)) ^ 0xFF);
  return f;
}

TEST(ChairProtocolReject, OutOfRangeValuesWithValidCrc) {
  Decoded d;
  ASSERT_EQ(decode(with_crc(can_id::kJoystick, {10, 20, 0}), d), DecodeError::kNone);  // the helper is right
  EXPECT_EQ(decode(with_crc(can_id::kJoystick, {101, 0, 0}), d), DecodeError::kBadValue);
  EXPECT_EQ(decode(with_crc(can_id::kMotorDemand, {0xE9, 0x03, 0, 0, 1, 0}), d), DecodeError::kBadValue);  // 1001
  EXPECT_EQ(decode(with_crc(can_id::kMotorDemand, {0, 0, 0, 0, 2, 0}), d), DecodeError::kBadValue);  // enable=2
  EXPECT_EQ(decode(with_crc(can_id::kInputEvent, {9, 0, 0, 0}), d), DecodeError::kBadValue);
  EXPECT_EQ(decode(with_crc(can_id::kDisplay, {0, 7, 0, 0}), d), DecodeError::kBadValue);
  EXPECT_EQ(decode(with_crc(can_id::kHeartbeatBase + 1, {4, 0, 0}), d), DecodeError::kBadValue);
  EXPECT_EQ(decode(with_crc(can_id::kJoystick, {0, 0, 0x10}), d), DecodeError::kBadValue);  // counter > 15
}

TEST(FrameReceiver, AcceptsSequenceRejectsRepeatAndJumpThenResyncs) {
  FrameReceiver rx({/*max_counter_delta=*/3});
  ChairMessage m;
  for (std::uint8_t c = 0; c < 20; ++c) {  // wraps 15 -> 0
    ASSERT_EQ(rx.receive(encode(Joystick{1, 1}, c), m), DecodeError::kNone) << int(c);
  }
  EXPECT_EQ(rx.receive(encode(Joystick{1, 1}, 19), m), DecodeError::kRepeatedCounter);
  EXPECT_EQ(rx.receive(encode(Joystick{1, 1}, 22), m), DecodeError::kNone);  // step 3: two lost, tolerated
  EXPECT_EQ(rx.lost_frames(), 2u);
  EXPECT_EQ(rx.receive(encode(Joystick{1, 1}, 30), m), DecodeError::kCounterJump);  // step 8
  EXPECT_EQ(rx.receive(encode(Joystick{1, 1}, 31), m), DecodeError::kNone);         // resynchronised
  // Counters are per id: another id starts fresh.
  EXPECT_EQ(rx.receive(encode(Encoders{}, 9), m), DecodeError::kNone);
  EXPECT_EQ(rx.count(DecodeError::kNone), 23u);
  EXPECT_EQ(rx.count(DecodeError::kRepeatedCounter), 1u);
  EXPECT_EQ(rx.count(DecodeError::kCounterJump), 1u);
}

TEST(FrameReceiver, StrictModeRejectsAnyGap) {
  FrameReceiver rx({/*max_counter_delta=*/1});
  ChairMessage m;
  ASSERT_EQ(rx.receive(encode(Joystick{}, 4), m), DecodeError::kNone);
  EXPECT_EQ(rx.receive(encode(Joystick{}, 6), m), DecodeError::kCounterJump);
  rx.reset();
  EXPECT_EQ(rx.receive(encode(Joystick{}, 6), m), DecodeError::kNone);
}

TEST(FrameReceiver, RejectedFrameLeavesOutputUntouched) {
  FrameReceiver rx;
  ChairMessage m = Joystick{7, 7};
  can_frame bad = encode(Joystick{1, 2}, 0);
  bad.data[0] ^= 0x01;
  EXPECT_EQ(rx.receive(bad, m), DecodeError::kBadChecksum);
  EXPECT_EQ(std::get<Joystick>(m).x, 7);
  EXPECT_EQ(rx.count(DecodeError::kBadChecksum), 1u);
}

TEST(FrameEncoder, CountsPerIdAndWraps) {
  FrameEncoder tx;
  for (int i = 0; i < 17; ++i) {
    EXPECT_EQ(decode_ok(tx.encode(Joystick{})).counter, i % 16);
  }
  EXPECT_EQ(decode_ok(tx.encode(Encoders{})).counter, 0);
}

TEST(ChairProtocol, ToStringNamesTheMessage) {
  EXPECT_EQ(to_string(MotorDemand{0.25, 0.5, true}), "MOTOR_DEMAND left=0.250 right=0.500 enable=1");
  EXPECT_EQ(to_string(Heartbeat{NodeId::kMotorController, NodeState::kOperational, 0}),
            "HEARTBEAT_MOTOR_CONTROLLER state=1 error=0");
}

}  // namespace
}  // namespace copilot::bus
