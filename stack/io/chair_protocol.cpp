#include "stack/io/chair_protocol.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace copilot::bus {
namespace {

constexpr std::uint8_t kLenMotorDemand = 7;
constexpr std::uint8_t kLenEncoders = 8;
constexpr std::uint8_t kLenJoystick = 4;
constexpr std::uint8_t kLenInputEvent = 5;
constexpr std::uint8_t kLenDisplay = 5;
constexpr std::uint8_t kLenHeartbeat = 4;
constexpr int kDemandScale = 1000;  // 0.001 per bit
constexpr std::int32_t kTickRange = 1 << 24;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::uint8_t u8(int v) { return static_cast<std::uint8_t>(v & 0xFF); }

void put_i16(std::uint8_t* d, int v) {
  d[0] = u8(v);
  d[1] = u8(v >> 8);
}
int get_i16(const std::uint8_t* d) { return static_cast<std::int16_t>(static_cast<std::uint16_t>(d[0] | (d[1] << 8))); }
void put_i24(std::uint8_t* d, std::int32_t v) {
  d[0] = u8(v);
  d[1] = u8(v >> 8);
  d[2] = u8(v >> 16);
}
std::int32_t get_i24(const std::uint8_t* d) {
  const std::int32_t raw = d[0] | (d[1] << 8) | (d[2] << 16);
  return raw >= (1 << 23) ? raw - kTickRange : raw;
}

int demand_to_raw(double demand) {
  const double d = std::isfinite(demand) ? std::clamp(demand, -1.0, 1.0) : 0.0;
  return static_cast<int>(std::lround(d * kDemandScale));
}

std::uint8_t frame_crc(const can_frame& f) {
  const std::uint8_t id_bytes[2] = {u8(static_cast<int>(f.can_id)), u8(static_cast<int>(f.can_id >> 8))};
  const std::uint8_t crc = crc8_j1850(id_bytes, 2);
  return crc8_j1850(f.data, static_cast<std::size_t>(f.len - 1), crc);
}

bool is_heartbeat(canid_t id) {
  return id > can_id::kHeartbeatBase && id <= can_id::kHeartbeatBase + static_cast<canid_t>(NodeId::kDisplay);
}

}  // namespace

const char* reason(DecodeError e) {
  switch (e) {
    case DecodeError::kNone: return "ok";
    case DecodeError::kWrongId: return "wrong id";
    case DecodeError::kWrongLength: return "wrong length";
    case DecodeError::kBadChecksum: return "bad checksum";
    case DecodeError::kBadValue: return "value out of range";
    case DecodeError::kRepeatedCounter: return "repeated counter";
    case DecodeError::kCounterJump: return "counter jump";
  }
  return "unknown";
}

const char* message_name(canid_t id) {
  switch (id) {
    case can_id::kMotorDemand: return "MOTOR_DEMAND";
    case can_id::kEncoders: return "ENCODERS";
    case can_id::kJoystick: return "JOYSTICK";
    case can_id::kInputEvent: return "INPUT_EVENT";
    case can_id::kDisplay: return "DISPLAY";
    case can_id::kHeartbeatBase + 1: return "HEARTBEAT_STACK";
    case can_id::kHeartbeatBase + 2: return "HEARTBEAT_MOTOR_CONTROLLER";
    case can_id::kHeartbeatBase + 3: return "HEARTBEAT_INPUT";
    case can_id::kHeartbeatBase + 4: return "HEARTBEAT_DISPLAY";
    default: return nullptr;
  }
}

std::uint8_t length_of(canid_t id) {
  switch (id) {
    case can_id::kMotorDemand: return kLenMotorDemand;
    case can_id::kEncoders: return kLenEncoders;
    case can_id::kJoystick: return kLenJoystick;
    case can_id::kInputEvent: return kLenInputEvent;
    case can_id::kDisplay: return kLenDisplay;
    default: return is_heartbeat(id) ? kLenHeartbeat : 0;
  }
}

canid_t id_of(const ChairMessage& m) {
  return std::visit(Overloaded{
                        [](const MotorDemand&) { return can_id::kMotorDemand; },
                        [](const Encoders&) { return can_id::kEncoders; },
                        [](const Joystick&) { return can_id::kJoystick; },
                        [](const InputEvent&) { return can_id::kInputEvent; },
                        [](const Display&) { return can_id::kDisplay; },
                        [](const Heartbeat& h) { return can_id::kHeartbeatBase + static_cast<canid_t>(h.node); },
                    },
                    m);
}

std::uint8_t crc8_j1850(const std::uint8_t* bytes, std::size_t n, std::uint8_t crc) {
  for (std::size_t i = 0; i < n; ++i) {
    crc = static_cast<std::uint8_t>(crc ^ bytes[i]);
    for (int b = 0; b < 8; ++b) {
      crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x1D : crc << 1);
    }
  }
  return crc;
}

// The final XOR of J1850 is applied once at the end of a frame.
can_frame encode(const ChairMessage& m, std::uint8_t counter) {
  can_frame f{};
  f.can_id = id_of(m);
  f.len = length_of(f.can_id);
  std::uint8_t* d = f.data;
  std::visit(Overloaded{
                 [&](const MotorDemand& x) {
                   put_i16(d, demand_to_raw(x.left));
                   put_i16(d + 2, demand_to_raw(x.right));
                   d[4] = x.enable ? 1 : 0;
                 },
                 [&](const Encoders& x) {
                   put_i24(d, x.left_ticks);
                   put_i24(d + 3, x.right_ticks);
                 },
                 [&](const Joystick& x) {
                   d[0] = u8(std::clamp(x.x, -100, 100));
                   d[1] = u8(std::clamp(x.y, -100, 100));
                 },
                 [&](const InputEvent& x) {
                   d[0] = static_cast<std::uint8_t>(x.input);
                   d[1] = x.pressed ? 1 : 0;
                   d[2] = static_cast<std::uint8_t>(x.mode);
                 },
                 [&](const Display& x) {
                   d[0] = static_cast<std::uint8_t>(x.state);
                   d[1] = static_cast<std::uint8_t>(x.reason);
                   d[2] = x.door_icon ? 1 : 0;
                 },
                 [&](const Heartbeat& x) {
                   d[0] = static_cast<std::uint8_t>(x.state);
                   d[1] = x.error_code;
                 },
             },
             m);
  d[f.len - 2] = static_cast<std::uint8_t>(counter & 0x0F);
  d[f.len - 1] = static_cast<std::uint8_t>(frame_crc(f) ^ 0xFF);
  return f;
}

DecodeError decode(const can_frame& f, Decoded& out) {
  if ((f.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) != 0) return DecodeError::kWrongId;
  const canid_t id = f.can_id & CAN_SFF_MASK;
  const std::uint8_t len = length_of(id);
  if (len == 0) return DecodeError::kWrongId;
  if (f.len != len) return DecodeError::kWrongLength;
  if (static_cast<std::uint8_t>(frame_crc(f) ^ 0xFF) != f.data[len - 1]) return DecodeError::kBadChecksum;
  const std::uint8_t* d = f.data;
  if (d[len - 2] > 0x0F) return DecodeError::kBadValue;
  out.counter = d[len - 2];
  const auto is_bool = [](std::uint8_t b) { return b <= 1; };

  switch (id) {
    case can_id::kMotorDemand: {
      const int l = get_i16(d);
      const int r = get_i16(d + 2);
      if (std::abs(l) > kDemandScale || std::abs(r) > kDemandScale || !is_bool(d[4])) return DecodeError::kBadValue;
      out.message = MotorDemand{static_cast<double>(l) / kDemandScale, static_cast<double>(r) / kDemandScale,
                                d[4] == 1};
      return DecodeError::kNone;
    }
    case can_id::kEncoders:
      out.message = Encoders{get_i24(d), get_i24(d + 3)};
      return DecodeError::kNone;
    case can_id::kJoystick: {
      const int x = static_cast<std::int8_t>(d[0]);
      const int y = static_cast<std::int8_t>(d[1]);
      if (std::abs(x) > 100 || std::abs(y) > 100) return DecodeError::kBadValue;
      out.message = Joystick{x, y};
      return DecodeError::kNone;
    }
    case can_id::kInputEvent:
      if (d[0] > static_cast<std::uint8_t>(InputId::kModeSwitch) || !is_bool(d[1]) ||
          d[2] > static_cast<std::uint8_t>(DriveMode::kHeadArray)) {
        return DecodeError::kBadValue;
      }
      out.message = InputEvent{static_cast<InputId>(d[0]), d[1] == 1, static_cast<DriveMode>(d[2])};
      return DecodeError::kNone;
    case can_id::kDisplay:
      if (d[0] > static_cast<std::uint8_t>(ControlState::kStopped) ||
          d[1] > static_cast<std::uint8_t>(StopReason::kFault) || !is_bool(d[2])) {
        return DecodeError::kBadValue;
      }
      out.message = Display{static_cast<ControlState>(d[0]), static_cast<StopReason>(d[1]), d[2] == 1};
      return DecodeError::kNone;
    default:  // heartbeat
      if (d[0] > static_cast<std::uint8_t>(NodeState::kFault)) return DecodeError::kBadValue;
      out.message = Heartbeat{static_cast<NodeId>(id - can_id::kHeartbeatBase), static_cast<NodeState>(d[0]), d[1]};
      return DecodeError::kNone;
  }
}

std::int32_t wrap_ticks(std::int64_t ticks) {
  std::int64_t w = ticks % kTickRange;
  if (w < 0) w += kTickRange;
  return static_cast<std::int32_t>(w >= (1 << 23) ? w - kTickRange : w);
}

std::int32_t tick_delta(std::int32_t prev, std::int32_t cur) {
  return wrap_ticks(static_cast<std::int64_t>(cur) - static_cast<std::int64_t>(prev));
}

can_frame FrameEncoder::encode(const ChairMessage& m) {
  std::uint8_t& c = next_[id_of(m) & CAN_SFF_MASK];
  const can_frame f = bus::encode(m, c);
  c = static_cast<std::uint8_t>((c + 1) & 0x0F);
  return f;
}

FrameReceiver::FrameReceiver(ReceiverParams params) : params_(params) { reset(); }

void FrameReceiver::reset() { last_counter_.fill(-1); }

DecodeError FrameReceiver::receive(const can_frame& frame, ChairMessage& out) {
  Decoded d;
  DecodeError e = decode(frame, d);
  if (e == DecodeError::kNone) {
    std::int8_t& last = last_counter_[frame.can_id & CAN_SFF_MASK];
    const int step = last < 0 ? 1 : (d.counter - last + 16) % 16;
    last = static_cast<std::int8_t>(d.counter);
    if (step == 0) {
      e = DecodeError::kRepeatedCounter;
    } else if (step > params_.max_counter_delta) {
      e = DecodeError::kCounterJump;
    } else {
      lost_ += static_cast<std::uint64_t>(step - 1);
      out = d.message;
    }
  }
  ++counts_[static_cast<std::size_t>(e)];
  return e;
}

std::string to_string(const ChairMessage& m) {
  char buf[160];
  std::visit(Overloaded{
                 [&](const MotorDemand& x) {
                   std::snprintf(buf, sizeof buf, "MOTOR_DEMAND left=%.3f right=%.3f enable=%d", x.left, x.right,
                                 x.enable ? 1 : 0);
                 },
                 [&](const Encoders& x) {
                   std::snprintf(buf, sizeof buf, "ENCODERS left=%d right=%d", x.left_ticks, x.right_ticks);
                 },
                 [&](const Joystick& x) { std::snprintf(buf, sizeof buf, "JOYSTICK x=%d y=%d", x.x, x.y); },
                 [&](const InputEvent& x) {
                   std::snprintf(buf, sizeof buf, "INPUT_EVENT input=%d pressed=%d mode=%d", static_cast<int>(x.input),
                                 x.pressed ? 1 : 0, static_cast<int>(x.mode));
                 },
                 [&](const Display& x) {
                   std::snprintf(buf, sizeof buf, "DISPLAY state=%d reason=%d door_icon=%d", static_cast<int>(x.state),
                                 static_cast<int>(x.reason), x.door_icon ? 1 : 0);
                 },
                 [&](const Heartbeat& x) {
                   std::snprintf(buf, sizeof buf, "%s state=%d error=%d", message_name(id_of(m)),
                                 static_cast<int>(x.state), x.error_code);
                 },
             },
             m);
  return buf;
}

}  // namespace copilot::bus
