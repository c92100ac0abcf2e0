// copilot-inspect: look at what the stack is built on — the chair model it
// loads, the bus protocol under faults, and recorded bus logs.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "stack/app/bus_exercise.h"
#include "stack/app/chair_svg.h"
#include "stack/core/chair_model.h"
#include "stack/core/yaml_params.h"
#include "stack/io/candump_log.h"
#include "stack/io/chair_protocol.h"

namespace {

using namespace copilot;

int cmd_chair(const std::string& urdf, const std::string& config, const std::string& svg) {
  const ChairModel model = config.empty() ? load_chair_model(urdf) : load_chair_model(urdf, config);
  std::cout << describe(model);
  if (!svg.empty()) {
    std::ofstream out(svg);
    if (!out) throw std::runtime_error(svg + ": cannot write the picture");
    out << chair_svg(model);
    std::cout << "picture: " << svg << "\n";
  }
  return 0;
}

int cmd_bus(const BusExerciseParams& p, const std::string& log_path) {
  bus::validate(p.faults);
  std::ofstream log;
  if (!log_path.empty()) {
    log.open(log_path);
    if (!log) throw std::runtime_error(log_path + ": cannot write the bus log");
  }
  const BusExerciseReport r = run_bus_exercise(p, log_path.empty() ? nullptr : &log);
  std::printf("loopback bus, %.2f s, seed %llu: latency %.1f ms, jitter %.1f ms, drop %.1f %%, corrupt %.1f %%\n",
              p.duration_s, static_cast<unsigned long long>(p.seed), 1e3 * p.faults.latency_s, 1e3 * p.faults.jitter_s,
              100.0 * p.faults.drop_probability, 100.0 * p.faults.corrupt_probability);
  std::printf("wire: %llu sent, %llu dropped, %llu corrupted\n", static_cast<unsigned long long>(r.wire.sent),
              static_cast<unsigned long long>(r.wire.dropped), static_cast<unsigned long long>(r.wire.corrupted));
  std::printf("%-18s %6s", "node", "sent");
  for (std::size_t e = 0; e < bus::kDecodeErrorCount; ++e) std::printf(" %17s", bus::reason(static_cast<bus::DecodeError>(e)));
  std::printf(" %12s\n", "lost (ctr)");
  for (const auto& n : r.nodes) {
    std::printf("%-18s %6llu", n.node.c_str(), static_cast<unsigned long long>(n.sent));
    for (const auto c : n.received) std::printf(" %17llu", static_cast<unsigned long long>(c));
    std::printf(" %12llu\n", static_cast<unsigned long long>(n.lost_inferred));
  }
  if (!log_path.empty()) std::printf("bus log (candump -L): %s, %zu frames\n", log_path.c_str(), r.logged_frames);
  return 0;
}

int cmd_decode(const std::string& path, int max_delta) {
  const auto records = bus::read_candump_file(path);
  bus::FrameReceiver rx({max_delta});
  std::size_t bad = 0;
  for (const auto& rec : records) {
    bus::ChairMessage m;
    const bus::DecodeError e = rx.receive(rec.frame, m);
    std::printf("%-40s ", bus::format_candump_line(rec.t_s, rec.interface, rec.frame).c_str());
    if (e == bus::DecodeError::kNone) {
      std::printf("%s\n", bus::to_string(m).c_str());
    } else {
      ++bad;
      const char* name = bus::message_name(rec.frame.can_id & CAN_SFF_MASK);
      std::printf("REJECTED %s: %s\n", name ? name : "?", bus::reason(e));
    }
  }
  std::printf("%zu frames, %zu rejected, %llu lost (inferred from counters)\n", records.size(), bad,
              static_cast<unsigned long long>(rx.lost_frames()));
  return bad == 0 ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"copilot-inspect: the chair model, the chair bus protocol under faults, and bus logs"};
  app.require_subcommand(1);

  std::string urdf = COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf";
  std::string config;
  std::string svg;
  auto* chair = app.add_subcommand("chair", "load the chair URDF (+ its YAML) and print the model the stack sees");
  chair->add_option("--urdf", urdf, "chair URDF")->capture_default_str()->check(CLI::ExistingFile);
  chair->add_option("--config", config, "chair YAML (default: the URDF's path with .yaml)")->check(CLI::ExistingFile);
  chair->add_option("--svg", svg, "also write a top-down picture (footprint, wheels, sensor fields of view)");

  BusExerciseParams bp;
  double latency_ms = 0.0;
  double jitter_ms = 0.0;
  std::string log_path;
  auto* busc = app.add_subcommand("bus", "run a scripted exchange of all chair-bus nodes on the loopback bus with faults");
  busc->add_option("--seconds", bp.duration_s, "simulated duration")->capture_default_str()->check(CLI::Range(0.01, 3600.0));
  busc->add_option("--seed", bp.seed, "seed of the fault streams")->capture_default_str();
  busc->add_option("--latency-ms", latency_ms, "delivery latency")->capture_default_str()->check(CLI::Range(0.0, 10000.0));
  busc->add_option("--jitter-ms", jitter_ms, "extra uniform delay")->capture_default_str()->check(CLI::Range(0.0, 10000.0));
  busc->add_option("--drop", bp.faults.drop_probability, "probability a frame is lost")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  busc->add_option("--corrupt", bp.faults.corrupt_probability, "probability one data bit flips")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  busc->add_option("--log", log_path, "write every frame on the wire to this candump -L file");

  std::string decode_path;
  int max_delta = bus::ReceiverParams{}.max_counter_delta;
  auto* dec = app.add_subcommand("decode", "decode a candump -L log of the chair bus, checking counters and CRCs");
  dec->add_option("log", decode_path, "candump -L file")->required()->check(CLI::ExistingFile);
  dec->add_option("--max-counter-delta", max_delta, "largest counter step accepted")
      ->capture_default_str()->check(CLI::Range(1, 15));

  CLI11_PARSE(app, argc, argv);
  try {
    if (*chair) return cmd_chair(urdf, config, svg);
    if (*busc) {
      bp.faults.latency_s = 1e-3 * latency_ms;
      bp.faults.jitter_s = 1e-3 * jitter_ms;
      return cmd_bus(bp, log_path);
    }
    if (*dec) return cmd_decode(decode_path, max_delta);
  } catch (const std::exception& e) {
    std::cerr << "copilot-inspect: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
