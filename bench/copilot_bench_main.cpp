// `copilot-bench`: closed-loop regressions over generated doors (run), noise-model
// studies (sweep), and reports merged from shards (report).

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "bench/regression.h"
#include "bench/report.h"

namespace {

using namespace copilot;
namespace fs = std::filesystem;

void parse_shard(const std::string& text, bench::RunOptions& o) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t a = 0, b = 0;
    o.shard_index = std::stoi(text.substr(0, slash), &a);
    o.shard_count = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard '" + text + "': expected i/K, e.g. 0/4");
  }
  if (o.shard_count < 1 || o.shard_index < 0 || o.shard_index >= o.shard_count) {
    throw std::invalid_argument("--shard '" + text + "': need 0 <= i < K");
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"copilot-bench: the unchanged stack drives simulated chairs through generated doors"};
  app.require_subcommand(1);
  std::string urdf = COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf";
  bench::RunOptions o;
  std::string shard = "0/1", faults, min_text;
  double min_success = -1.0;
  bool no_record = false, quiet = false;
  const auto common = [&](CLI::App* c) {
    c->add_option("--profile", o.profile, "scenario generator profile: paper, hard, negatives")->capture_default_str();
    c->add_option("--count", o.count, "episodes (scenario indices 0..count-1)")->capture_default_str()->check(CLI::Range(1, 10000000));
    c->add_option("--seed", o.seed, "generator seed")->capture_default_str();
    c->add_option("--jobs", o.jobs, "worker processes")->capture_default_str()->check(CLI::Range(1, 256));
    c->add_option("--out", o.out_dir, "output folder (rerun the same command to resume an interrupted run)")->required();
    c->add_option("--faults", faults, "fault overrides on every scenario, e.g. depth_drop=0.1,can_drop=0.05,can_latency_s=0.05");
    c->add_option("--preset", o.preset, "sensor model preset")->capture_default_str();
    c->add_option("--config", o.stack_config, "stack parameters YAML (default: built-in, as config/copilot.yaml)")->check(CLI::ExistingFile);
    c->add_option("--min-success", min_success, "exit 4 if the success rate (0..1) falls below this")->check(CLI::Range(0.0, 1.0));
    c->add_option("--calibration", o.calibration, "the stack's depth LUTs: sim (each worker calibrates the simulated units on the rig first, as a real chair's are) or none (raw depth)")
        ->capture_default_str()->check(CLI::IsMember({"sim", "none"}));
    c->add_flag("--fast-depth", o.fast_depth, "render and model depth at half resolution, replicated to VGA (the stack fuses every 2nd pixel)");
    c->add_flag("--no-record", no_record, "do not re-run failed episodes to keep their records");
    c->add_flag("--quiet", quiet, "no progress bar");
    c->add_option("--urdf", urdf, "chair URDF")->capture_default_str()->check(CLI::ExistingFile);
  };
  auto* run = app.add_subcommand("run", "run (or resume) a regression: results.jsonl, summary.json, report.html in --out");
  common(run);
  run->add_option("--shard", shard, "i/K: run only the episodes with index % K == i (split a run across machines)")->capture_default_str();

  std::string param;
  auto* sweep = app.add_subcommand("sweep", "a noise-model study: one regression per value of a sensor-model parameter");
  common(sweep);
  sweep->add_option("--param", param, "KEY=V1,V2,... with KEY a structured-light model field (noise_scale, dropout_scale, edge_scale, ...)")
      ->required();

  std::vector<std::string> dirs;
  std::string report_out;
  auto* report = app.add_subcommand("report", "merge the results.jsonl of several runs (e.g. shards) into one summary and report");
  report->add_option("dirs", dirs, "run folders")->required()->check(CLI::ExistingDirectory);
  report->add_option("--out", report_out, "output folder")->required();
  report->add_option("--min-success", min_success, "exit 4 if the success rate (0..1) falls below this")->check(CLI::Range(0.0, 1.0));

  CLI11_PARSE(app, argc, argv);
  try {
    o.record_failures = !no_record;
    o.progress = !quiet;
    if (!faults.empty()) o.faults = bench::parse_key_values(faults, "--faults");
    bench::Summary s;
    if (*report) {
      std::vector<nlohmann::json> all;
      for (const auto& d : dirs) {
        for (auto& j : bench::read_results((fs::path(d) / "results.jsonl").string())) all.push_back(std::move(j));
      }
      fs::create_directories(report_out);
      s = bench::summarize(all);
      std::ofstream(fs::path(report_out) / "summary.json") << bench::to_json(s).dump(2) << '\n';
      std::ofstream merged(fs::path(report_out) / "results.jsonl");
      for (const auto& j : all) merged << j.dump() << '\n';
      bench::write_report_html((fs::path(report_out) / "report.html").string(), "copilot-bench: merged report", all, s, {});
      bench::print_summary(s, "merged: " + std::to_string(dirs.size()) + " runs");
      std::printf("  report: %s\n", (fs::path(report_out) / "report.html").c_str());
    } else {
      const ChairModel chair = load_chair_model(urdf);
      if (*run) {
        parse_shard(shard, o);
        s = bench::run_regression(o, chair);
        bench::print_summary(s, "copilot-bench run: " + o.profile + ", " + std::to_string(o.count) + " doors, seed " +
                                    std::to_string(o.seed) + (faults.empty() ? "" : ", faults " + faults));
        std::printf("  results: %s/results.jsonl\n  report:  %s/report.html\n", o.out_dir.c_str(), o.out_dir.c_str());
      } else {
        const auto eq = param.find('=');
        if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--param '" + param + "': expected KEY=V1,V2,...");
        const std::string key = param.substr(0, eq);
        std::vector<std::string> values;
        std::string rest = param.substr(eq + 1), v;
        std::stringstream ss(rest);
        while (std::getline(ss, v, ',')) values.push_back(v);
        if (values.empty()) throw std::invalid_argument("--param '" + param + "': no values");
        bench::SweepCurve curve{key, {}};
        std::vector<nlohmann::json> all;
        const std::string root = o.out_dir;
        for (const auto& value : values) {
          bench::RunOptions ro = o;
          ro.sensor.emplace_back(key, value);
          ro.out_dir = (fs::path(root) / (key + "=" + value)).string();
          ro.title = "copilot-bench sweep: " + key + "=" + value;
          if (o.progress) std::fprintf(stderr, "%s=%s\n", key.c_str(), value.c_str());
          const bench::Summary part = bench::run_regression(ro, chair);
          bench::print_summary(part, key + "=" + value);
          curve.points.push_back({value, part});
          for (auto& j : bench::read_results((fs::path(ro.out_dir) / "results.jsonl").string())) {
            // Records are relative to each value's folder; the sweep's report sits one level up.
            const std::string record = j.value("record", "");
            if (!record.empty()) j["record"] = key + "=" + value + "/" + record;
            all.push_back(std::move(j));
          }
        }
        s = bench::summarize(all);
        nlohmann::json sj = bench::to_json(s);
        for (const auto& p : curve.points) sj["sweep"][key + "=" + p.value] = bench::to_json(p.summary);
        std::ofstream(fs::path(root) / "summary.json") << sj.dump(2) << '\n';
        bench::write_report_html((fs::path(root) / "report.html").string(), "copilot-bench sweep: " + key + " on " + o.profile, all, s,
                                 {curve});
        std::printf("\n  sweep report: %s/report.html\n", root.c_str());
      }
    }
    if (min_success >= 0.0 && s.success_rate < min_success) {
      std::fprintf(stderr, "copilot-bench: success %.1f %% is below --min-success %.1f %%\n", 100 * s.success_rate, 100 * min_success);
      return 4;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "copilot-bench: " << e.what() << "\n";
    return 1;
  }
}
