// OpenNI2 depth: a live Primesense sensor (openni2://) or a recording (oni://).
// The only translation unit that includes OpenNI2.
#include <OpenNI.h>

#include <cstring>
#include <stdexcept>

#include "stack/io/depth_source.h"

namespace copilot {
namespace {

class OpenNi2Source final : public DepthSource {
 public:
  OpenNi2Source(const std::string& uri, bool recording) : name_((recording ? "oni://" : "openni2://") + uri), recording_(recording) {
    if (openni::OpenNI::initialize() != openni::STATUS_OK) fail("OpenNI2 did not initialise");
    const char* device_uri = uri.empty() ? openni::ANY_DEVICE : uri.c_str();
    if (device_.open(device_uri) != openni::STATUS_OK) fail(recording ? "cannot open the recording" : "no such device");
    if (stream_.create(device_, openni::SENSOR_DEPTH) != openni::STATUS_OK) fail("the device has no depth stream");
    if (!recording) {
      openni::VideoMode mode = stream_.getVideoMode();
      mode.setResolution(640, 480);
      mode.setFps(30);
      mode.setPixelFormat(openni::PIXEL_FORMAT_DEPTH_1_MM);
      if (stream_.setVideoMode(mode) != openni::STATUS_OK) fail("cannot set 640x480 at 30 Hz in millimetres");
    } else if (auto* pc = device_.getPlaybackControl()) {
      pc->setRepeatEnabled(false);
      pc->setSpeed(1.0f);
      frames_ = pc->getNumberOfFrames(stream_);
    }
    if (stream_.start() != openni::STATUS_OK) fail("cannot start the depth stream");
  }
  ~OpenNi2Source() override {
    stream_.stop();
    stream_.destroy();
    device_.close();
  }
  bool poll(DepthImage& out, double timeout_s) override {
    openni::VideoStream* streams[] = {&stream_};
    int ready = -1;
    if (openni::OpenNI::waitForAnyStream(streams, 1, &ready, static_cast<int>(timeout_s * 1000.0)) != openni::STATUS_OK) return false;
    openni::VideoFrameRef f;
    if (stream_.readFrame(&f) != openni::STATUS_OK || !f.isValid()) return false;
    if (f.getVideoMode().getPixelFormat() != openni::PIXEL_FORMAT_DEPTH_1_MM) return false;  // counted by the caller as no frame
    out.width = f.getWidth();
    out.height = f.getHeight();
    out.stamp_s = 1e-6 * static_cast<double>(f.getTimestamp());
    out.mm.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
    const auto* row0 = static_cast<const std::uint8_t*>(f.getData());
    for (int v = 0; v < out.height; ++v) {
      std::memcpy(&out.mm[static_cast<std::size_t>(v) * static_cast<std::size_t>(out.width)],
                  row0 + static_cast<std::ptrdiff_t>(v) * f.getStrideInBytes(), static_cast<std::size_t>(out.width) * 2);
    }
    ++read_;
    return true;
  }
  bool finished() const override { return recording_ && frames_ > 0 && read_ >= frames_; }
  std::string name() const override { return name_; }

 private:
  [[noreturn]] void fail(const std::string& what) {
    // OpenNI2's own explanation, folded onto the one line.
    std::string why;
    for (const char* c = openni::OpenNI::getExtendedError(); c && *c; ++c) {
      const bool space = *c == '\n' || *c == '\t' || *c == '\r' || *c == ' ';
      if (space) {
        if (!why.empty() && why.back() != ' ') why += ' ';
      } else {
        why += *c;
      }
    }
    while (!why.empty() && why.back() == ' ') why.pop_back();
    throw std::runtime_error(name_ + ": " + what + (why.empty() ? "" : " (" + why + ")"));
  }
  std::string name_;
  bool recording_;
  openni::Device device_;
  openni::VideoStream stream_;
  int frames_{0};
  int read_{0};
};

}  // namespace

std::unique_ptr<DepthSource> open_openni2_source(const std::string& uri, bool recording) {
  return std::make_unique<OpenNi2Source>(uri, recording);
}

}  // namespace copilot
