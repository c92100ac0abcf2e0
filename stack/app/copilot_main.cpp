// `copilot`: the driving aid as a real-time process. The same Copilot object the
// simulator steps in-process, here on wall-clock time over real (or recorded) I/O.
// On SIGINT/SIGTERM or any fatal error the chair is commanded to zero first.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>

#include "stack/app/copilot.h"
#include "stack/io/bridge.h"
#include "stack/io/can_uri.h"
#include "stack/io/candump_log.h"
#include "stack/io/depth_source.h"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

void send_all(copilot::bus::CanBus& bus, const std::vector<can_frame>& frames) {
  for (const auto& f : frames) bus.send(f);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace copilot;
  CLI::App app{"copilot: the CoPilot doorway-traversal aid (perception, mapping, planning, shared control) on live or recorded I/O"};
  std::string urdf = COPILOT_SOURCE_DIR "/urdf/copilot_chair.urdf";
  std::string config_path = COPILOT_SOURCE_DIR "/config/copilot.yaml";
  std::vector<std::string> depth_uris, lut_paths;
  std::string can_uri, log_can;
  double duration_s = 0.0;
  app.add_option("--urdf", urdf, "chair model (footprint, wheels, sensor mounts)")->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("--config", config_path, "stack parameters (YAML, every key checked)")->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("--depth", depth_uris,
                 "one per sensor, in the URDF's sensor order: png://DIR, openni2://[DEVICE], oni://FILE, bridge://SOCKET (copilot-sim run --bridge)")
      ->required();
  app.add_option("--can", can_uri, "the chair bus: socketcan://IFACE, candump://FILE (replay) or bridge://SOCKET (with the simulator, lockstep)")->required();
  app.add_option("--log-can", log_can, "write every frame sent and received in candump -L format");
  app.add_option("--lut", lut_paths, "per-sensor depth LUT (copilot-calibrate intrinsic), in sensor order");
  app.add_option("--duration", duration_s, "stop after this many seconds (0: run until SIGINT/SIGTERM or the recordings end)")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);

  std::unique_ptr<bus::CanBus> raw_bus;
  std::ofstream log_file;
  std::unique_ptr<bus::CandumpWriter> writer;
  std::unique_ptr<bus::LoggingBus> logged;
  bus::CanBus* bus = nullptr;
  try {
    const ChairModel chair = load_chair_model(urdf);
    const CopilotConfig config = load_copilot_config(config_path);
    if (depth_uris.size() != chair.sensors.size()) {
      throw std::runtime_error("--depth: " + std::to_string(chair.sensors.size()) + " sensors in " + urdf + ", " +
                               std::to_string(depth_uris.size()) + " URIs given");
    }
    if (!lut_paths.empty() && lut_paths.size() != chair.sensors.size()) {
      throw std::runtime_error("--lut: give one per sensor (" + std::to_string(chair.sensors.size()) + ") or none");
    }
    std::vector<std::optional<DepthLut>> luts(chair.sensors.size());
    for (std::size_t k = 0; k < lut_paths.size(); ++k) luts[k] = load_depth_lut(lut_paths[k]);
    // Lockstep with the simulator: every URI names the same bridge socket.
    const auto bridged = [](const std::string& u) { return u.rfind("bridge://", 0) == 0; };
    if (bridged(can_uri) || std::any_of(depth_uris.begin(), depth_uris.end(), bridged)) {
      for (const auto& u : depth_uris) {
        if (u != can_uri) {
          throw std::runtime_error("--depth '" + u + "' / --can '" + can_uri +
                                   "': the bridge carries depth and CAN together; give the same bridge://SOCKET to all");
        }
      }
      bus::BridgeSocket bridge = bus::BridgeSocket::connect(can_uri.substr(9), 10.0);
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      Copilot stack(chair, config, std::move(luts));
      std::printf("copilot: %s, lockstep over %s\n", chair.name.c_str(), can_uri.c_str());
      std::fflush(stdout);
      std::optional<bus::CandumpWriter> bridge_log;
      if (!log_can.empty()) {
        log_file.open(log_can);
        if (!log_file) throw std::runtime_error("--log-can " + log_can + ": cannot write");
        bridge_log.emplace(log_file);
      }
      bus::BridgeTick tick;
      std::vector<DepthImage> frames(chair.sensors.size());
      std::uint64_t ticks = 0;
      while (!g_stop && bridge.receive(tick) && !tick.done) {
        std::vector<const DepthImage*> ptrs(chair.sensors.size(), nullptr);
        for (auto& [k, img] : tick.depth) {
          if (k < frames.size()) {
            frames[k] = std::move(img);
            ptrs[k] = &frames[k];
          }
        }
        bus::BridgeReply reply;
        reply.tx = stack.step(tick.t_s, ptrs, tick.rx);
        reply.telemetry = stack.telemetry();
        if (bridge_log) {
          for (const auto& f : tick.rx) bridge_log->write(f.t_s, f.frame);
          for (const auto& f : reply.tx) bridge_log->write(tick.t_s, f);
        }
        bridge.send(reply);
        ++ticks;
      }
      std::printf("copilot: the simulator ended the session after %llu ticks (%llu frames fused)\n",
                  static_cast<unsigned long long>(ticks), static_cast<unsigned long long>(stack.status().frames_fused));
      return 0;
    }
    std::vector<std::unique_ptr<DepthSource>> sources;
    for (const auto& uri : depth_uris) sources.push_back(open_depth_source(uri));
    raw_bus = bus::open_can_bus(can_uri);
    bus = raw_bus.get();
    if (!log_can.empty()) {
      log_file.open(log_can);
      if (!log_file) throw std::runtime_error("--log-can " + log_can + ": cannot write");
      writer = std::make_unique<bus::CandumpWriter>(log_file);
      logged = std::make_unique<bus::LoggingBus>(*raw_bus, *writer);
      bus = logged.get();
    }

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    Copilot stack(chair, config, std::move(luts));
    std::printf("copilot: %s, depth %s + %s, bus %s\n", chair.name.c_str(), sources[0]->name().c_str(),
                sources.size() > 1 ? sources[1]->name().c_str() : "-", bus->name().c_str());
    const double t0 = bus->now_s();
    double next_tick = t0, next_report = t0 + 1.0;
    std::vector<DepthImage> frames(sources.size());
    AidState last_state = AidState::kManual;
    while (!g_stop) {
      next_tick += config.control_period_s;
      std::vector<bus::TimedFrame> rx;
      for (;;) {
        const double wait = next_tick - bus->now_s();
        if (wait <= 0.0) break;
        if (auto f = bus->receive(std::min(wait, 0.005))) rx.push_back(*f);
      }
      const double now = bus->now_s();
      std::vector<const DepthImage*> ptrs(sources.size(), nullptr);
      bool all_done = true;
      for (std::size_t k = 0; k < sources.size(); ++k) {
        if (sources[k]->poll(frames[k], 0.0)) {
          frames[k].stamp_s = now;  // one clock for the stack: the bus's
          ptrs[k] = &frames[k];
        }
        all_done = all_done && sources[k]->finished();
      }
      send_all(*bus, stack.step(now, ptrs, rx));
      const auto& st = stack.status();
      if (st.control.state != last_state) {
        std::printf("%8.2f s  %s -> %s (%s)\n", now - t0, name(last_state), name(st.control.state), name(st.control.reason));
        last_state = st.control.state;
      }
      if (now >= next_report) {
        next_report += 1.0;
        std::printf("%8.2f s  %s, frames fused %llu, door %s, bus errors %llu\n", now - t0, name(st.control.state),
                    static_cast<unsigned long long>(st.frames_fused), st.door && st.door->available ? "offered" : "none",
                    static_cast<unsigned long long>(st.bus_errors));
        std::fflush(stdout);
      }
      if (all_done) {
        std::printf("copilot: the depth recordings have played out\n");
        break;
      }
      if (duration_s > 0.0 && now - t0 >= duration_s) break;
    }
    send_all(*bus, stack.stop_frames());
    std::printf("copilot: stopped, chair commanded to zero (%llu frames fused, %llu plans)\n",
                static_cast<unsigned long long>(stack.status().frames_fused), static_cast<unsigned long long>(stack.status().plans));
    return 0;
  } catch (const std::exception& e) {
    if (bus) {
      const can_frame zero = bus::encode(bus::MotorDemand{0.0, 0.0, false}, 0);
      bus->send(zero);
    }
    std::fprintf(stderr, "copilot: %s\n", e.what());
    return 1;
  }
}
