#include "bench/regression.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bench/report.h"
#include "sim/calibration_rig.h"
#include "stack/core/yaml_params.h"
#include "worlds/generator.h"

namespace copilot::bench {

namespace fs = std::filesystem;

KeyValues parse_key_values(const std::string& text, const std::string& flag) {
  KeyValues out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw std::invalid_argument(flag + " '" + text + "': expected KEY=VALUE[,KEY=VALUE...], got '" + item + "'");
    }
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

namespace {

double number(const std::string& flag, const std::string& key, const std::string& v) {
  std::size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || !std::isfinite(x)) throw std::invalid_argument(flag + " " + key + "=" + v + ": not a number");
  return x;
}

void check_probability(const std::string& key, double x) {
  if (x < 0.0 || x > 1.0) throw std::invalid_argument("--faults " + key + ": must be in [0, 1]");
}

}  // namespace

void apply_faults(const KeyValues& faults, worlds::Scenario& s) {
  for (const auto& [k, v] : faults) {
    const double x = number("--faults", k, v);
    if (k == "depth_drop") {
      check_probability(k, x);
      s.faults.depth_drop_probability = x;
    } else if (k == "depth_latency_s") {
      s.faults.depth_latency_s = std::max(0.0, x);
    } else if (k == "can_drop") {
      check_probability(k, x);
      s.faults.can.drop_probability = x;
    } else if (k == "can_latency_s") {
      s.faults.can.latency_s = std::max(0.0, x);
    } else if (k == "can_jitter_s") {
      s.faults.can.jitter_s = std::max(0.0, x);
    } else if (k == "can_corrupt") {
      check_probability(k, x);
      s.faults.can.corrupt_probability = x;
    } else if (k == "encoder_noise_ticks") {
      s.faults.encoder_noise_ticks = std::max(0.0, x);
    } else if (k == "wheel_slip") {
      check_probability(k, x);
      s.faults.wheel_slip = x;
    } else {
      throw std::invalid_argument("--faults: unknown key '" + k +
                                  "' (depth_drop, depth_latency_s, can_drop, can_latency_s, can_jitter_s, can_corrupt, "
                                  "encoder_noise_ticks, wheel_slip)");
    }
  }
}

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Wilson score interval, 95 %.
std::pair<double, double> wilson(int k, int n) {
  if (n == 0) return {0.0, 0.0};
  const double z = 1.959964, p = static_cast<double>(k) / n, z2 = z * z / n;
  const double centre = (p + 0.5 * z2) / (1.0 + z2);
  const double half = z * std::sqrt(p * (1.0 - p) / n + 0.25 * z2 / n) / (1.0 + z2);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

int outcome_index(const std::string& name) {
  for (int i = 0; i < sim::kOutcomeCount; ++i) {
    if (name == sim::name(static_cast<sim::Outcome>(i))) return i;
  }
  return -1;
}

}  // namespace

Summary summarize(const std::vector<nlohmann::json>& results) {
  Summary s;
  std::vector<double> det, trav, clear;
  for (const auto& r : results) {
    ++s.episodes;
    const int o = outcome_index(r.value("outcome", ""));
    if (o >= 0) ++s.outcomes[static_cast<std::size_t>(o)];
    if (o == static_cast<int>(sim::Outcome::kSuccess)) ++s.successes;
    if (r.value("contacts", 0) > 0) ++s.collisions;
    if (r.value("pedestrian_contact", false)) ++s.pedestrian_contacts;
    if (r.value("lined_up", false)) {
      ++s.lined_up;
      if (o == static_cast<int>(sim::Outcome::kSuccess)) ++s.lined_up_successes;
    }
    if (r.value("backed_off", 0) > 0) {
      ++s.backed_off;
      if (o == static_cast<int>(sim::Outcome::kSuccess)) ++s.backed_off_successes;
    }
    if (!r.value("passable", true)) {
      ++s.impassable;
      if (r.value("offered", false)) ++s.impassable_offered;
    }
    if (r.value("detection_distance_m", -1.0) >= 0) det.push_back(r["detection_distance_m"].get<double>());
    if (r.value("time_to_traverse_s", -1.0) >= 0 && o == 0) trav.push_back(r["time_to_traverse_s"].get<double>());
    if (r.value("min_clearance_m", -1.0) >= 0 && o == 0) clear.push_back(r["min_clearance_m"].get<double>());
    s.sim_time_s += r.value("sim_time_s", 0.0);
    s.episode_wall_s += r.value("wall_time_s", 0.0);
    if (r.contains("times")) {
      s.depth_s += r["times"].value("depth_s", 0.0);
      s.stack_s += r["times"].value("stack_s", 0.0);
      s.physics_s += r["times"].value("physics_s", 0.0);
      s.other_s += r["times"].value("other_s", 0.0);
    }
  }
  s.success_rate = s.episodes ? static_cast<double>(s.successes) / s.episodes : 0.0;
  std::tie(s.ci_low, s.ci_high) = wilson(s.successes, s.episodes);
  s.median_detection_distance_m = median(det);
  s.median_time_to_traverse_s = median(trav);
  s.median_min_clearance_m = median(clear);
  return s;
}

nlohmann::json to_json(const Summary& s) {
  nlohmann::json j;
  j["episodes"] = s.episodes;
  j["successes"] = s.successes;
  j["success_rate"] = s.success_rate;
  j["success_ci95"] = {s.ci_low, s.ci_high};
  nlohmann::json o;
  for (int i = 0; i < sim::kOutcomeCount; ++i) o[sim::name(static_cast<sim::Outcome>(i))] = s.outcomes[static_cast<std::size_t>(i)];
  j["outcomes"] = o;
  j["collisions"] = s.collisions;
  j["pedestrian_contacts"] = s.pedestrian_contacts;
  j["impassable"] = s.impassable;
  j["impassable_offered"] = s.impassable_offered;
  j["lined_up"] = s.lined_up;
  j["lined_up_successes"] = s.lined_up_successes;
  j["backed_off"] = s.backed_off;
  j["backed_off_successes"] = s.backed_off_successes;
  j["median_detection_distance_m"] = s.median_detection_distance_m;
  j["median_time_to_traverse_s"] = s.median_time_to_traverse_s;
  j["median_min_clearance_m"] = s.median_min_clearance_m;
  j["sim_time_s"] = s.sim_time_s;
  j["episode_wall_s"] = s.episode_wall_s;
  j["run_wall_s"] = s.run_wall_s;
  j["real_time_factor_per_worker"] = s.episode_wall_s > 0 ? s.sim_time_s / s.episode_wall_s : 0.0;
  j["stage_s"] = {{"depth", s.depth_s}, {"stack", s.stack_s}, {"physics", s.physics_s}, {"other", s.other_s}};
  return j;
}

std::vector<nlohmann::json> read_results(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::vector<nlohmann::json> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    try {
      out.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception& e) {
      // A run killed mid-write leaves a partial last line: that episode simply runs again.
      if (in.peek() == EOF) break;
      throw std::runtime_error(path + ":" + std::to_string(n) + ": not a JSON object (" + e.what() + ")");
    }
  }
  return out;
}

void print_summary(const Summary& s, const std::string& title) {
  std::printf("\n%s\n", title.c_str());
  std::printf("  episodes           %d\n", s.episodes);
  std::printf("  success            %d (%.1f %%, 95 %% CI %.1f-%.1f %%)\n", s.successes, 100.0 * s.success_rate,
              100.0 * s.ci_low, 100.0 * s.ci_high);
  for (int i = 1; i < sim::kOutcomeCount; ++i) {
    const int n = s.outcomes[static_cast<std::size_t>(i)];
    if (n) std::printf("  %-18s %d\n", sim::name(static_cast<sim::Outcome>(i)), n);
  }
  std::printf("  collisions         %d (pedestrians touched: %d)\n", s.collisions, s.pedestrian_contacts);
  if (s.impassable) std::printf("  impassable gaps    %d, door icon offered on %d\n", s.impassable, s.impassable_offered);
  if (s.lined_up) std::printf("  lined up           %d (no icon where the user waited; %d of those episodes succeeded)\n", s.lined_up, s.lined_up_successes);
  if (s.backed_off) std::printf("  backed off         %d (the chair stuck, the user backed it off and tried again; %d of those succeeded)\n", s.backed_off, s.backed_off_successes);
  std::printf("  median             detection at %.2f m, traversal %.1f s, clearance %.1f cm\n", s.median_detection_distance_m,
              s.median_time_to_traverse_s, 100.0 * s.median_min_clearance_m);
  const double cpu = s.depth_s + s.stack_s + s.physics_s + s.other_s;
  std::printf("  time               %.0f s simulated, %.0f s of episodes (%.1fx real time per worker), %.0f s elapsed\n",
              s.sim_time_s, s.episode_wall_s, s.episode_wall_s > 0 ? s.sim_time_s / s.episode_wall_s : 0.0, s.run_wall_s);
  if (cpu > 0) {
    std::printf("  per stage          depth %.0f %%, stack %.0f %%, physics %.0f %%, other %.0f %%\n", 100 * s.depth_s / cpu,
                100 * s.stack_s / cpu, 100 * s.physics_s / cpu, 100 * s.other_s / cpu);
  }
}

namespace {

std::string part_name(int shard, int worker) {
  return "results.part-" + std::to_string(shard) + "-" + std::to_string(worker) + ".jsonl";
}

std::size_t count_lines(const fs::path& p) {
  std::ifstream in(p);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) n += !line.empty();
  return n;
}

std::string clock_text(double s) {
  char b[32];
  if (s >= 3600) std::snprintf(b, sizeof b, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  return b;
}

// One worker process: runs its share of the episodes, one JSON line per episode.
[[noreturn]] void worker(const RunOptions& o, const ChairModel& chair, const std::vector<int>& indices, const fs::path& part) {
  int status = 0;
  try {
    const auto profile = worlds::profile_from_name(o.profile);
    sim::EpisodeParams params;
    params.sensor = sim::structured_light_preset(o.preset);
    if (o.fast_depth) params.sensor.resolution_scale = 0.5;
    if (!o.sensor.empty()) {
      std::string yaml = "preset: " + o.preset + "\n";
      for (const auto& [k, v] : o.sensor) yaml += k + ": " + v + "\n";
      ParamReader r = ParamReader::from_string(yaml, "--param");
      sim::load(r, params.sensor);
      r.finish();
    }
    if (!o.stack_config.empty()) params.stack = load_copilot_config(o.stack_config);
    // The units calibrated once, on the rig, as a real chair's are before it is used (about a second).
    if (o.calibration == "sim") params.luts = sim::calibrate_simulated_chair(chair, params.sensor);
    std::ofstream out(part, std::ios::app);
    for (const int i : indices) {
      worlds::Scenario s = worlds::generate_scenario(*profile, o.seed, i);
      apply_faults(o.faults, s);
      sim::EpisodeResult r = sim::run_episode(s, chair, params);
      std::string record;
      if (r.outcome != sim::Outcome::kSuccess && o.record_failures) {
        record = "records/" + s.name;
        sim::EpisodeParams rp = params;
        rp.record_dir = (fs::path(o.out_dir) / record).string();
        sim::run_episode(s, chair, rp);  // the same episode again (deterministic), with its record
      }
      nlohmann::json j = nlohmann::json::parse(sim::to_json(r));
      j["index"] = i;
      j["profile"] = o.profile;
      j["record"] = record;
      out << j.dump() << '\n';
      out.flush();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copilot-bench worker: %s\n", e.what());
    status = 1;
  }
  std::fflush(nullptr);
  _exit(status);
}

}  // namespace

Summary run_regression(const RunOptions& o, const ChairModel& chair) {
  if (!worlds::profile_from_name(o.profile)) {
    throw std::invalid_argument("--profile '" + o.profile + "': expected one of " + std::string(worlds::kProfileNames));
  }
  if (o.count < 1) throw std::invalid_argument("--count must be at least 1");
  if (o.jobs < 1 || o.jobs > 256) throw std::invalid_argument("--jobs must be in 1..256");
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count) {
    throw std::invalid_argument("--shard i/K: need 0 <= i < K");
  }
  sim::structured_light_preset(o.preset);  // throws naming an unknown preset
  if (o.calibration != "sim" && o.calibration != "none") {
    throw std::invalid_argument("--calibration '" + o.calibration + "': expected sim or none");
  }
  {
    worlds::Scenario probe;
    apply_faults(o.faults, probe);  // throws naming a bad fault key before any worker starts
  }
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir(o.out_dir);
  fs::create_directories(dir);

  // What is done already: results.jsonl and any part files of an interrupted run.
  std::map<int, nlohmann::json> done;
  const auto absorb = [&](const fs::path& p) {
    if (!fs::exists(p)) return;
    for (auto& j : read_results(p.string())) {
      if (j.value("profile", "") != o.profile) {
        throw std::runtime_error(p.string() + ": holds a '" + j.value("profile", "") + "' run, not '" + o.profile +
                                 "'; use another --out");
      }
      const int index = j.value("index", -1);  // (json's operator= takes its argument by value: read first)
      done[index] = std::move(j);
    }
  };
  absorb(dir / "results.jsonl");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("results.part-", 0) == 0) absorb(e.path());
  }
  std::vector<int> todo;
  for (int i = 0; i < o.count; ++i) {
    if (i % o.shard_count == o.shard_index && !done.count(i)) todo.push_back(i);
  }
  const std::size_t already = done.size();
  if (o.progress && already) std::fprintf(stderr, "resuming: %zu episodes already in %s\n", already, o.out_dir.c_str());

  const int jobs = std::max(1, std::min<int>(o.jobs, static_cast<int>(todo.size())));
  std::vector<pid_t> pids;
  std::vector<fs::path> parts;
  if (!todo.empty()) {
    std::fflush(nullptr);
    for (int w = 0; w < jobs; ++w) {
      std::vector<int> mine;
      for (std::size_t k = static_cast<std::size_t>(w); k < todo.size(); k += static_cast<std::size_t>(jobs)) mine.push_back(todo[k]);
      const fs::path part = dir / part_name(o.shard_index, w);
      parts.push_back(part);
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      if (pid == 0) worker(o, chair, mine, part);
      pids.push_back(pid);
    }
    // Progress: count the lines the workers have written.
    std::vector<std::size_t> base;
    for (const auto& p : parts) base.push_back(count_lines(p));
    const bool tty = isatty(fileno(stderr));
    std::size_t last_shown = 0;
    int failed_workers = 0;
    for (std::size_t alive = pids.size(); alive > 0;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      for (auto& pid : pids) {
        int st = 0;
        if (pid > 0 && waitpid(pid, &st, WNOHANG) == pid) {
          pid = -1;
          --alive;
          if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) ++failed_workers;
        }
      }
      if (!o.progress) continue;
      std::size_t n = 0;
      for (std::size_t k = 0; k < parts.size(); ++k) n += count_lines(parts[k]) - base[k];
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = n ? el / static_cast<double>(n) * static_cast<double>(todo.size() - n) : 0.0;
      const int width = 30, fill = static_cast<int>(width * static_cast<double>(n) / static_cast<double>(todo.size()));
      if (tty) {
        std::fprintf(stderr, "\r[%s%s] %zu/%zu  %s elapsed  ETA %s   ", std::string(static_cast<std::size_t>(fill), '#').c_str(),
                     std::string(static_cast<std::size_t>(width - fill), '.').c_str(), n, todo.size(), clock_text(el).c_str(),
                     n ? clock_text(eta).c_str() : "?");
      } else if (n != last_shown && (n == todo.size() || n * 20 / todo.size() != last_shown * 20 / todo.size())) {
        std::fprintf(stderr, "%zu/%zu episodes, %s elapsed, ETA %s\n", n, todo.size(), clock_text(el).c_str(), clock_text(eta).c_str());
      }
      last_shown = n;
    }
    if (o.progress && tty) std::fprintf(stderr, "\n");
    if (failed_workers) throw std::runtime_error(std::to_string(failed_workers) + " worker(s) failed; rerun the same command to resume");
  }

  // Merge: every episode once, in index order.
  done.clear();
  absorb(dir / "results.jsonl");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("results.part-", 0) == 0) absorb(e.path());
  }
  std::vector<nlohmann::json> all;
  for (auto& [i, j] : done) all.push_back(std::move(j));
  {
    std::ofstream out(dir / "results.jsonl.tmp");
    for (const auto& j : all) out << j.dump() << '\n';
  }
  fs::rename(dir / "results.jsonl.tmp", dir / "results.jsonl");
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().filename().string().rfind("results.part-", 0) == 0) fs::remove(e.path());
  }
  Summary s = summarize(all);
  s.run_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json sj = to_json(s);
  sj["profile"] = o.profile;
  sj["count"] = o.count;
  sj["seed"] = o.seed;
  sj["preset"] = o.preset;
  sj["fast_depth"] = o.fast_depth;
  sj["calibration"] = o.calibration;
  sj["shard"] = std::to_string(o.shard_index) + "/" + std::to_string(o.shard_count);
  nlohmann::json f;
  for (const auto& [k, v] : o.faults) f[k] = v;
  sj["faults"] = f;
  std::ofstream(dir / "summary.json") << sj.dump(2) << '\n';
  write_report_html((dir / "report.html").string(), o.title.empty() ? "copilot-bench: " + o.profile : o.title, all, s, {});
  return s;
}

}  // namespace copilot::bench
