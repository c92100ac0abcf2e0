#pragma once
// report.html for a regression run: one self-contained file (inline SVG, no
// scripts, no CDN) that opens offline in any browser.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/regression.h"

namespace copilot::bench {

struct SweepPoint {
  std::string value;
  Summary summary;
};
struct SweepCurve {
  std::string param;
  std::vector<SweepPoint> points;
};

// Throws std::runtime_error naming the path if it cannot be written.
void write_report_html(const std::string& path, const std::string& title, const std::vector<nlohmann::json>& results,
                       const Summary& summary, const std::vector<SweepCurve>& sweeps);

}  // namespace copilot::bench
