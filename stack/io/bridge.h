#pragma once
// The lockstep bridge between copilot-sim and the `copilot` process (DESIGN.md:
// the same stack out of process, same outcome). One UNIX stream socket; the
// simulator is the server and drives time: every bus period it sends a Tick
// (the time, the CAN frames the stack received, any depth frames delivered)
// and waits for the Reply (the frames the stack sends, and a few words of
// telemetry for the episode's bookkeeping). A Tick with `done` ends the session.
// Little-endian, length-checked; a malformed message is an error naming what.

#include <linux/can.h>

#include <cstdint>
#include <string>
#include <vector>

#include "stack/core/depth_image.h"
#include "stack/io/can_bus.h"

namespace copilot::bus {

struct BridgeTick {
  double t_s{0.0};
  std::vector<TimedFrame> rx;
  std::vector<std::pair<std::uint32_t, DepthImage>> depth;  // (sensor index, frame)
  bool done{false};
};

// What the simulator needs to know of the stack beyond the bus (all of it is also on
// the DISPLAY frames except the door estimate, which the bench scores).
struct BridgeTelemetry {
  std::uint8_t state{0};
  std::uint8_t reason{0};
  bool door_icon{false};
  bool has_path{false};
  double door_x_odom_m{0.0}, door_y_odom_m{0.0}, door_width_m{0.0};
  std::uint64_t frames_fused{0};
};

struct BridgeReply {
  std::vector<can_frame> tx;
  BridgeTelemetry telemetry;
};

class BridgeSocket {
 public:
  // Server side: binds and listens at path (replacing a stale socket file), then
  // waits up to timeout_s for the client. Throws std::runtime_error naming the path.
  static BridgeSocket serve(const std::string& path, double timeout_s);
  // Client side: connects to path, retrying for up to timeout_s.
  static BridgeSocket connect(const std::string& path, double timeout_s);
  BridgeSocket(BridgeSocket&& other) noexcept;
  BridgeSocket& operator=(BridgeSocket&&) = delete;
  ~BridgeSocket();

  void send(const BridgeTick& tick);
  // False if the peer closed the socket cleanly before a message began.
  bool receive(BridgeTick& tick);
  void send(const BridgeReply& reply);
  bool receive(BridgeReply& reply);
  const std::string& path() const { return path_; }

 private:
  BridgeSocket(int fd, std::string path, bool owner) : fd_(fd), path_(std::move(path)), owner_(owner) {}
  void write_all(const std::vector<std::uint8_t>& bytes);
  bool read_all(void* dst, std::size_t n, bool eof_ok);
  int fd_{-1};
  std::string path_;
  bool owner_{false};  // the server unlinks the socket file
  std::vector<std::uint8_t> buf_;
};

}  // namespace copilot::bus
