#include "stack/io/can_uri.h"

#include <chrono>
#include <filesystem>
#include <stdexcept>
#include <thread>
#include <vector>

#include "stack/io/candump_log.h"
#include "stack/io/socketcan_bus.h"

namespace copilot::bus {
namespace {

class ReplayBus final : public CanBus {
 public:
  explicit ReplayBus(const std::string& path) : path_(path), records_(read_candump_file(path)) {
    if (records_.empty()) throw std::runtime_error("candump://" + path + ": no frames in the log");
    start_ = clock();
  }
  bool send(const can_frame&) override { return true; }
  std::optional<TimedFrame> receive(double timeout_s) override {
    if (next_ >= records_.size()) {
      std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
      return std::nullopt;
    }
    const double due = records_[next_].t_s - records_[0].t_s;
    const double wait = due - now_s();
    if (wait > timeout_s) {
      std::this_thread::sleep_for(std::chrono::duration<double>(std::max(timeout_s, 0.0)));
      return std::nullopt;
    }
    if (wait > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    return TimedFrame{records_[next_++].frame, now_s()};
  }
  double now_s() const override { return clock() - start_; }
  std::string name() const override { return "candump://" + path_; }

 private:
  static double clock() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
  std::string path_;
  std::vector<CandumpRecord> records_;
  std::size_t next_{0};
  double start_{0.0};
};

}  // namespace

std::unique_ptr<CanBus> open_can_bus(const std::string& uri) {
  const auto sep = uri.find("://");
  const std::string scheme = sep == std::string::npos ? "" : uri.substr(0, sep);
  const std::string rest = sep == std::string::npos ? "" : uri.substr(sep + 3);
  if (scheme == "socketcan") {
    if (rest.empty()) throw std::runtime_error("--can '" + uri + "': name the interface, e.g. socketcan://can0");
    return std::make_unique<SocketCanBus>(rest);
  }
  if (scheme == "candump") {
    if (!std::filesystem::is_regular_file(rest)) throw std::runtime_error("candump://" + rest + ": no such log file");
    return std::make_unique<ReplayBus>(rest);
  }
  throw std::runtime_error("--can '" + uri + "': expected socketcan://IFACE, candump://FILE or bridge://SOCKET");
}

}  // namespace copilot::bus
