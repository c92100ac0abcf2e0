#include "stack/io/candump_log.h"

#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <stdexcept>

namespace copilot::bus {

std::string format_candump_line(double t_s, std::string_view interface, const can_frame& f) {
  char head[64];
  const bool ext = (f.can_id & CAN_EFF_FLAG) != 0;
  // Whole seconds and microseconds separately, so rounding never prints "1.1000000".
  const auto us_total = static_cast<std::int64_t>(std::llround(t_s * 1e6));
  std::snprintf(head, sizeof head, "(%" PRId64 ".%06" PRId64 ") ", us_total / 1000000, us_total % 1000000);
  std::string line = head;
  line += interface;
  char id[16];
  if (ext) {
    std::snprintf(id, sizeof id, " %08X#", f.can_id & CAN_EFF_MASK);
  } else {
    std::snprintf(id, sizeof id, " %03X#", f.can_id & CAN_SFF_MASK);
  }
  line += id;
  if (f.can_id & CAN_RTR_FLAG) return line + "R";
  static constexpr char kHex[] = "0123456789ABCDEF";
  for (int i = 0; i < f.len && i < CAN_MAX_DLEN; ++i) {
    line += kHex[f.data[i] >> 4];
    line += kHex[f.data[i] & 0x0F];
  }
  return line;
}

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

bool parse_candump_line(std::string_view line, CandumpRecord& out, std::string* error) {
  const auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.remove_suffix(1);
  if (line.size() < 2 || line.front() != '(') return fail("expected '(timestamp)' at column 1");
  const auto close = line.find(')');
  if (close == std::string_view::npos) return fail("no ')' after the timestamp");
  const std::string ts(line.substr(1, close - 1));
  char* end = nullptr;
  out.t_s = std::strtod(ts.c_str(), &end);
  if (ts.empty() || end != ts.c_str() + ts.size()) return fail("bad timestamp '" + ts + "'");
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return fail("expected a space after the timestamp");
  rest.remove_prefix(1);
  const auto space = rest.find(' ');
  if (space == std::string_view::npos || space == 0) return fail("expected 'interface id#data' after the timestamp");
  out.interface = std::string(rest.substr(0, space));
  std::string_view frame = rest.substr(space + 1);
  const auto hash = frame.find('#');
  if (hash == std::string_view::npos) return fail("no '#' between id and data in '" + std::string(frame) + "'");
  const std::string_view id_text = frame.substr(0, hash);
  if (id_text.size() != 3 && id_text.size() != 8) return fail("id '" + std::string(id_text) + "' must have 3 or 8 hex digits");
  std::uint32_t id = 0;
  const auto [p, ec] = std::from_chars(id_text.data(), id_text.data() + id_text.size(), id, 16);
  if (ec != std::errc() || p != id_text.data() + id_text.size()) return fail("bad id '" + std::string(id_text) + "'");
  out.frame = can_frame{};
  if (id_text.size() == 8) {
    if (id > CAN_EFF_MASK) return fail("extended id '" + std::string(id_text) + "' exceeds 29 bits");
    out.frame.can_id = id | CAN_EFF_FLAG;
  } else {
    if (id > CAN_SFF_MASK) return fail("standard id '" + std::string(id_text) + "' exceeds 11 bits");
    out.frame.can_id = id;
  }
  std::string_view data = frame.substr(hash + 1);
  if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    out.frame.can_id |= CAN_RTR_FLAG;
    return true;
  }
  if (data.size() % 2 != 0) return fail("data '" + std::string(data) + "' has an odd number of hex digits");
  if (data.size() > 2 * CAN_MAX_DLEN) return fail("data '" + std::string(data) + "' is longer than 8 bytes");
  for (std::size_t i = 0; i < data.size(); i += 2) {
    const int hi = hex_value(data[i]);
    const int lo = hex_value(data[i + 1]);
    if (hi < 0 || lo < 0) return fail("bad hex byte '" + std::string(data.substr(i, 2)) + "' in the data");
    out.frame.data[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  out.frame.len = static_cast<std::uint8_t>(data.size() / 2);
  return true;
}

std::vector<CandumpRecord> read_candump_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the bus log");
  std::vector<CandumpRecord> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line.front() == '#') continue;
    CandumpRecord r;
    std::string error;
    if (!parse_candump_line(line, r, &error)) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": not a candump -L line: " + error);
    }
    out.push_back(std::move(r));
  }
  return out;
}

CandumpWriter::CandumpWriter(std::ostream& out, std::string interface) : out_(out), interface_(std::move(interface)) {}

void CandumpWriter::write(double t_s, const can_frame& frame) {
  out_ << format_candump_line(t_s, interface_, frame) << '\n';
  out_.flush();
  ++lines_;
}

LoggingBus::LoggingBus(CanBus& inner, CandumpWriter& log) : inner_(inner), log_(log) {}

bool LoggingBus::send(const can_frame& frame) {
  log_.write(inner_.now_s(), frame);
  return inner_.send(frame);
}

std::optional<TimedFrame> LoggingBus::receive(double timeout_s) {
  auto f = inner_.receive(timeout_s);
  if (f) log_.write(f->t_s, f->frame);
  return f;
}

}  // namespace copilot::bus
