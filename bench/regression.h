#pragma once
// `copilot-bench`: regression runs of the closed loop over generated doors.
// Episodes run in worker processes (fork: each has its own EGL context and
// Bullet world), results stream to per-worker JSON-lines files so an
// interrupted run resumes where it stopped, and the merged results.jsonl,
// summary.json and report.html land in the output folder. A failed episode is
// run again with a record (it is deterministic, so the record is that episode).

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/closed_loop.h"
#include "stack/core/chair_model.h"
#include "worlds/scenario.h"

namespace copilot::bench {

using KeyValues = std::vector<std::pair<std::string, std::string>>;

struct RunOptions {
  std::string profile{"paper"};
  int count{20};
  std::uint64_t seed{1};
  int jobs{1};
  std::string out_dir;
  int shard_index{0};          // --shard i/K: this process runs the episodes with index % K == i
  int shard_count{1};
  KeyValues faults;            // scenario fault overrides: depth_drop, depth_latency_s, can_drop, can_latency_s, ...
  KeyValues sensor;            // structured-light model overrides (StructuredLightParams keys)
  std::string preset{"carmine-1.09"};
  bool fast_depth{false};      // sensor model at half resolution, replicated (resolution_scale 0.5)
  std::string calibration{"sim"};  // the stack's depth LUTs: "sim" (each worker calibrates the simulated units), "none"
  std::string stack_config;    // YAML for the stack (empty: defaults)
  bool record_failures{true};
  bool progress{true};
  std::string title;           // for the report
};

// Applies fault overrides to a scenario; throws std::invalid_argument naming an unknown key or a bad value.
void apply_faults(const KeyValues& faults, worlds::Scenario& s);
// Parses "k=v,k=v" (or one "k=v") into pairs; throws std::invalid_argument naming the flag.
KeyValues parse_key_values(const std::string& text, const std::string& flag);

struct Summary {
  int episodes{0};
  std::array<int, sim::kOutcomeCount> outcomes{};
  int successes{0};
  double success_rate{0.0};
  double ci_low{0.0}, ci_high{0.0};   // Wilson 95 %
  int collisions{0};
  int pedestrian_contacts{0};
  int impassable{0};                  // episodes without a passable door
  int impassable_offered{0};          // ... where the door icon was offered anyway
  int lined_up{0};                    // episodes where the user, shown no icon, drove to line up with the door
  int lined_up_successes{0};          // ... and then went through
  int backed_off{0};                  // episodes where the user backed the stuck chair off to try again
  int backed_off_successes{0};        // ... and then went through
  double median_detection_distance_m{0.0};
  double median_time_to_traverse_s{0.0};
  double median_min_clearance_m{0.0};
  double sim_time_s{0.0};
  double episode_wall_s{0.0};         // summed over episodes (CPU-ish time)
  double run_wall_s{0.0};             // this run's elapsed time
  double depth_s{0.0}, stack_s{0.0}, physics_s{0.0}, other_s{0.0};
};

Summary summarize(const std::vector<nlohmann::json>& results);
nlohmann::json to_json(const Summary& s);
// Reads a results.jsonl (one episode per line); throws naming the file and line of a malformed one.
std::vector<nlohmann::json> read_results(const std::string& path);

// Runs (or resumes) a regression; returns its summary. Throws for bad options.
Summary run_regression(const RunOptions& options, const ChairModel& chair);

// Prints the summary table to stdout.
void print_summary(const Summary& s, const std::string& title);

}  // namespace copilot::bench
