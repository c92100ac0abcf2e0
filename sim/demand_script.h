#pragma once
// Scripted motor demands for `copilot-sim drive`: a CSV of
//   t_s,left,right[,send]
// one row per change; each row holds until the next. send = 0 stops sending
// MOTOR_DEMAND (to exercise the controller's watchdog). '#' lines are comments;
// a line starting with "t_s" before the first row is a header.

#include <string>
#include <vector>

namespace copilot::sim {

struct DemandRow {
  double t_s{0.0};
  double left{0.0};
  double right{0.0};
  bool send{true};
};

struct DemandScript {
  std::vector<DemandRow> rows;  // by increasing t_s
  // The row in force at t_s (a zero demand before the first row).
  DemandRow at(double t_s) const;
  double end_s() const { return rows.empty() ? 0.0 : rows.back().t_s; }
};

// Parses the CSV text; throws std::runtime_error naming `name`, the line and the problem.
DemandScript parse_demand_script(const std::string& text, const std::string& name);
DemandScript load_demand_script(const std::string& path);

}  // namespace copilot::sim
