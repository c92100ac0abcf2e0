#pragma once
// The chair bus on a Linux SocketCAN interface (can0 on the chair, vcan0 in tests),
// through a raw CAN socket.

#include <string>

#include "stack/io/can_bus.h"

namespace copilot::bus {

class SocketCanBus final : public CanBus {
 public:
  // Opens and binds a raw CAN socket on `interface`. Throws std::runtime_error
  // naming the interface and the reason (no AF_CAN in this kernel, no such interface).
  explicit SocketCanBus(const std::string& interface);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  bool send(const can_frame& frame) override;
  std::optional<TimedFrame> receive(double timeout_s) override;  // t_s: kernel receive time (epoch seconds)
  double now_s() const override;                                 // wall clock, epoch seconds
  std::string name() const override { return "socketcan://" + interface_; }

 private:
  std::string interface_;
  int fd_{-1};
};

// True if this kernel can open CAN sockets; otherwise false with the reason in *why.
bool socketcan_supported(std::string* why);

}  // namespace copilot::bus
