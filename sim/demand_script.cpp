#include "sim/demand_script.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace copilot::sim {

DemandRow DemandScript::at(double t_s) const {
  DemandRow current{0.0, 0.0, 0.0, true};
  for (const auto& r : rows) {
    if (r.t_s > t_s + 1e-9) break;
    current = r;
  }
  return current;
}

DemandScript parse_demand_script(const std::string& text, const std::string& name) {
  DemandScript s;
  std::istringstream in(text);
  std::string line;
  bool header_done = false;  // a "t_s,..." header is allowed before the first row
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    if (!header_done && line.rfind("t_s", 0) == 0) {
      header_done = true;
      continue;
    }
    header_done = true;
    const auto fail = [&](const std::string& what) {
      throw std::runtime_error(name + ":" + std::to_string(n) + ": " + what + " (expected t_s,left,right[,send])");
    };
    std::vector<std::string> fields;
    std::stringstream ls(line);
    for (std::string f; std::getline(ls, f, ',');) fields.push_back(f);
    if (fields.size() < 3 || fields.size() > 4) fail(std::to_string(fields.size()) + " fields");
    double v[4] = {0, 0, 0, 1};
    const char* names[] = {"t_s", "left", "right", "send"};
    for (std::size_t i = 0; i < fields.size(); ++i) {
      char* end = nullptr;
      v[i] = std::strtod(fields[i].c_str(), &end);
      while (end && *end == ' ') ++end;
      if (fields[i].empty() || end == fields[i].c_str() || *end != '\0' || !std::isfinite(v[i])) {
        fail(std::string(names[i]) + " '" + fields[i] + "' is not a number");
      }
    }
    if (std::abs(v[1]) > 1.0 || std::abs(v[2]) > 1.0) fail("demands must be in [-1, 1]");
    if (v[3] != 0.0 && v[3] != 1.0) fail("send must be 0 or 1");
    if (v[0] < 0.0) fail("t_s must be >= 0");
    if (!s.rows.empty() && v[0] < s.rows.back().t_s) fail("t_s must not decrease");
    s.rows.push_back({v[0], v[1], v[2], v[3] != 0.0});
  }
  if (s.rows.empty()) throw std::runtime_error(name + ": no demand rows");
  return s;
}

DemandScript load_demand_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the demand script");
  std::stringstream text;
  text << in.rdbuf();
  return parse_demand_script(text.str(), path);
}

}  // namespace copilot::sim
