#pragma once
// The chair bus protocol (DESIGN.md "The chair bus"), documented for CAN tools
// in copilot_chair.dbc next to this file. Classic CAN 2.0, 11-bit ids, Intel
// byte order. Every frame ends with two protection bytes:
//   data[dlc-2]  rolling counter 0..15, +1 per frame sent on that id
//   data[dlc-1]  CRC-8/SAE-J1850 over the id (2 bytes, little-endian) and data[0..dlc-2]
// Decoding never throws: a bad frame yields a DecodeError with a reason.

#include <linux/can.h>

#include <array>
#include <cstdint>
#include <string>
#include <variant>

namespace copilot::bus {

enum class NodeId : std::uint8_t { kStack = 1, kMotorController = 2, kInput = 3, kDisplay = 4 };

namespace can_id {
inline constexpr canid_t kMotorDemand = 0x110;   // stack -> motor controller, 100 Hz
inline constexpr canid_t kEncoders = 0x120;      // motor controller -> stack, 100 Hz
inline constexpr canid_t kJoystick = 0x130;      // input device -> stack, 100 Hz
inline constexpr canid_t kInputEvent = 0x140;    // input device -> stack, on change
inline constexpr canid_t kDisplay = 0x300;       // stack -> LCD, on change and 10 Hz
inline constexpr canid_t kHeartbeatBase = 0x700; // + NodeId, every node, 10 Hz
}  // namespace can_id

// Left and right drive demand as a fraction of full scale, -1..1 (0.001 steps).
// enable = false asks the controller to brake to a stop whatever the demand.
struct MotorDemand {
  double left{0.0};
  double right{0.0};
  bool enable{false};
};

// Cumulative quadrature ticks per drive wheel since power-up. On the wire each
// is 24 bits and wraps; use tick_delta() to difference two readings.
struct Encoders {
  std::int32_t left_ticks{0};
  std::int32_t right_ticks{0};
};

// Joystick deflection in the R-net convention: x -100 (left) .. 100 (right),
// y -100 (reverse) .. 100 (forward).
struct Joystick {
  int x{0};
  int y{0};
};

enum class InputId : std::uint8_t {
  kTraverseButton = 0,  // the one CoPilot button
  kHeadArrayLeft = 1,
  kHeadArrayRight = 2,
  kHeadArrayBack = 3,   // the head-array "centre/back" pad
  kModeSwitch = 4,
};
enum class DriveMode : std::uint8_t { kJoystick = 0, kHeadArray = 1 };

// A button or switch edge, with the drive mode the input device is in.
struct InputEvent {
  InputId input{InputId::kTraverseButton};
  bool pressed{false};
  DriveMode mode{DriveMode::kJoystick};
};

enum class ControlState : std::uint8_t { kManual = 0, kDoorAvailable = 1, kTraversing = 2, kDone = 3, kStopped = 4 };
enum class StopReason : std::uint8_t {
  kNone = 0,
  kDoorLost = 1,
  kPathBlocked = 2,
  kSensorsStale = 3,
  kEncodersStale = 4,
  kUserOverride = 5,
  kFault = 6,
};

// What the LCD shows: the shared-control state, why the chair stopped, and the door icon.
struct Display {
  ControlState state{ControlState::kManual};
  StopReason reason{StopReason::kNone};
  bool door_icon{false};
};

enum class NodeState : std::uint8_t { kBoot = 0, kOperational = 1, kStopped = 2, kFault = 3 };

// Liveness of one node; its CAN id is kHeartbeatBase + node.
struct Heartbeat {
  NodeId node{NodeId::kStack};
  NodeState state{NodeState::kBoot};
  std::uint8_t error_code{0};
};

using ChairMessage = std::variant<MotorDemand, Encoders, Joystick, InputEvent, Display, Heartbeat>;

enum class DecodeError : std::uint8_t {
  kNone = 0,
  kWrongId,          // not a chair-bus id, an extended/remote/error frame, or not the type asked for
  kWrongLength,      // DLC differs from the message's
  kBadChecksum,      // CRC byte does not match
  kBadValue,         // a field outside its range or an unknown enum value
  kRepeatedCounter,  // same counter as the last frame on this id (stuck or replayed sender)
  kCounterJump,      // counter skipped more than the receiver tolerates
};
inline constexpr std::size_t kDecodeErrorCount = 7;

// A short reason for logs and messages ("bad checksum").
const char* reason(DecodeError e);
// The message name for an id ("MOTOR_DEMAND", "HEARTBEAT_STACK"), or nullptr.
const char* message_name(canid_t id);
// The id and data length a message is sent with.
canid_t id_of(const ChairMessage& m);
std::uint8_t length_of(canid_t id);  // 0 for an unknown id

// CRC-8/SAE-J1850 register over bytes (poly 0x1D, init 0xFF). The final XOR
// with 0xFF is left to the caller, so a CRC can run over several buffers.
std::uint8_t crc8_j1850(const std::uint8_t* bytes, std::size_t n, std::uint8_t crc = 0xFF);

// Encodes with the given rolling counter (only its low 4 bits are used).
// Values beyond range are saturated (a demand of 1.7 is sent as 1.0).
can_frame encode(const ChairMessage& m, std::uint8_t counter);

struct Decoded {
  ChairMessage message;
  std::uint8_t counter{0};
};
// Stateless: checks id, length, checksum and value ranges, not the counter.
DecodeError decode(const can_frame& frame, Decoded& out);

// Wraps a tick count to the 24-bit signed range carried on the wire.
std::int32_t wrap_ticks(std::int64_t ticks);
// The signed difference cur - prev of two wrapped readings (|delta| < 2^23).
std::int32_t tick_delta(std::int32_t prev, std::int32_t cur);

// Keeps one rolling counter per id for a sender.
class FrameEncoder {
 public:
  can_frame encode(const ChairMessage& m);

 private:
  std::array<std::uint8_t, CAN_SFF_MASK + 1> next_{};
};

struct ReceiverParams {
  int max_counter_delta{3};  // accept counter steps 1..this (up to 2 lost frames); more is a jump
};

// Decodes frames from the bus and checks each id's rolling counter. A jump is
// rejected and the counter resynchronised, so the next frame in sequence passes.
// Counts every outcome; no allocation per frame.
class FrameReceiver {
 public:
  explicit FrameReceiver(ReceiverParams params = {});
  DecodeError receive(const can_frame& frame, ChairMessage& out);
  // Forget the counter state (a node restarted).
  void reset();
  std::uint64_t count(DecodeError e) const { return counts_[static_cast<std::size_t>(e)]; }
  std::uint64_t lost_frames() const { return lost_; }  // inferred from accepted counter steps > 1

 private:
  ReceiverParams params_;
  std::array<std::int8_t, CAN_SFF_MASK + 1> last_counter_;
  std::array<std::uint64_t, kDecodeErrorCount> counts_{};
  std::uint64_t lost_{0};
};

// One line for humans: "MOTOR_DEMAND left=0.250 right=0.240 enable=1".
std::string to_string(const ChairMessage& m);

}  // namespace copilot::bus
