#include "stack/io/depth_source.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "stack/io/depth_png.h"

namespace copilot {
namespace {

double steady_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class PngSequence final : public DepthSource {
 public:
  explicit PngSequence(const std::string& dir) : dir_(dir) {
    namespace fs = std::filesystem;
    if (!fs::is_directory(dir)) throw std::runtime_error("png://" + dir + ": no such folder");
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() == ".png") files_.push_back(e.path().filename().string());
    }
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw std::runtime_error("png://" + dir + ": no *.png frames in the folder");
    stamps_.resize(files_.size());
    for (std::size_t i = 0; i < files_.size(); ++i) stamps_[i] = static_cast<double>(i) / 30.0;
    const fs::path ts = fs::path(dir) / "timestamps.txt";
    if (fs::exists(ts)) read_stamps(ts.string());
  }
  bool poll(DepthImage& out, double timeout_s) override {
    if (next_ >= files_.size()) return false;
    const double now = steady_now_s();
    if (start_ < 0.0) start_ = now;
    const double due = start_ + stamps_[next_] - stamps_[0];
    if (due > now + timeout_s) {
      std::this_thread::sleep_for(std::chrono::duration<double>(std::max(timeout_s, 0.0)));
      return false;
    }
    if (due > now) std::this_thread::sleep_for(std::chrono::duration<double>(due - now));
    out = read_depth_png((std::filesystem::path(dir_) / files_[next_]).string());  // throws naming the file
    out.stamp_s = stamps_[next_];
    ++next_;
    return true;
  }
  bool finished() const override { return next_ >= files_.size(); }
  std::string name() const override { return "png://" + dir_; }

 private:
  void read_stamps(const std::string& path) {
    std::ifstream in(path);
    std::map<std::string, double> by_name;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ss(line);
      std::string file;
      double t = 0.0;
      if (!(ss >> file >> t)) throw std::runtime_error(path + ":" + std::to_string(n) + ": expected '<file> <seconds>'");
      by_name[file] = t;
    }
    for (std::size_t i = 0; i < files_.size(); ++i) {
      const auto it = by_name.find(files_[i]);
      if (it == by_name.end()) throw std::runtime_error(path + ": no timestamp for " + files_[i]);
      stamps_[i] = it->second;
      if (i > 0 && !(stamps_[i] > stamps_[i - 1])) {
        throw std::runtime_error(path + ": timestamps must increase (" + files_[i] + ")");
      }
    }
  }

  std::string dir_;
  std::vector<std::string> files_;
  std::vector<double> stamps_;
  std::size_t next_{0};
  double start_{-1.0};
};

}  // namespace

std::unique_ptr<DepthSource> open_depth_source(const std::string& uri) {
  const auto sep = uri.find("://");
  if (sep == std::string::npos) {
    throw std::runtime_error("--depth '" + uri + "': expected SCHEME://..., one of png://DIR, openni2://[DEVICE], oni://FILE, bridge://SOCKET");
  }
  const std::string scheme = uri.substr(0, sep), rest = uri.substr(sep + 3);
  if (scheme == "png") return std::make_unique<PngSequence>(rest);
  if (scheme == "openni2") return open_openni2_source(rest, false);
  if (scheme == "oni") {
    if (!std::filesystem::is_regular_file(rest)) throw std::runtime_error("oni://" + rest + ": no such recording");
    return open_openni2_source(rest, true);
  }
  throw std::runtime_error("--depth '" + uri + "': unknown scheme '" + scheme +
                           "' (png://DIR, openni2://[DEVICE], oni://FILE, bridge://SOCKET)");
}

}  // namespace copilot
