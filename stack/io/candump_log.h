#pragma once
// Bus logs in the candump -L format of can-utils, one frame a line:
//   (1700000000.123456) can0 123#DEADBEEF
// readable by candump/canplayer, python-can's CanutilsLogReader and Wireshark.

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "stack/io/can_bus.h"

namespace copilot::bus {

// Formats one line (without the newline). Standard ids as 3 hex digits,
// extended as 8; remote frames as "#R".
std::string format_candump_line(double t_s, std::string_view interface, const can_frame& frame);

struct CandumpRecord {
  double t_s{0.0};
  std::string interface;
  can_frame frame{};
};

// Parses one line; returns false and sets *error (what was wrong, where in the line) if malformed.
bool parse_candump_line(std::string_view line, CandumpRecord& out, std::string* error);
// Reads a whole log; throws std::runtime_error naming file and line of the first bad line.
std::vector<CandumpRecord> read_candump_file(const std::string& path);

// Appends frames to a stream, flushing every line so that a crash loses nothing.
class CandumpWriter {
 public:
  explicit CandumpWriter(std::ostream& out, std::string interface = "can0");
  void write(double t_s, const can_frame& frame);
  std::size_t lines() const { return lines_; }

 private:
  std::ostream& out_;
  std::string interface_;
  std::size_t lines_{0};
};

// A bus that logs every frame sent (at the inner bus's now_s()) and received
// (at its arrival time) before passing it on.
class LoggingBus final : public CanBus {
 public:
  LoggingBus(CanBus& inner, CandumpWriter& log);
  bool send(const can_frame& frame) override;
  std::optional<TimedFrame> receive(double timeout_s) override;
  double now_s() const override { return inner_.now_s(); }
  std::string name() const override { return inner_.name(); }

 private:
  CanBus& inner_;
  CandumpWriter& log_;
};

}  // namespace copilot::bus
