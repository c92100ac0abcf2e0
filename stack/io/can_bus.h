#pragma once
// The narrow interface every chair-bus backend implements (DESIGN.md "The chair bus").

#include <linux/can.h>

#include <optional>
#include <string>

namespace copilot::bus {

struct TimedFrame {
  can_frame frame{};
  double t_s{0.0};  // when it arrived: bus time for lockstep backends, wall-clock seconds otherwise
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  // Puts one frame on the bus for every other node. Returns false if the
  // backend refused it (interface down, queue full); never throws, never blocks long.
  virtual bool send(const can_frame& frame) = 0;
  // The next frame from another node, waiting at most timeout_s; nullopt if
  // none arrived. Lockstep backends never wait: they return what is due now.
  virtual std::optional<TimedFrame> receive(double timeout_s) = 0;
  // The bus's current time, in the same clock as TimedFrame::t_s.
  virtual double now_s() const = 0;
  // What to call this bus in logs and errors ("socketcan://can0").
  virtual std::string name() const = 0;
};

}  // namespace copilot::bus
