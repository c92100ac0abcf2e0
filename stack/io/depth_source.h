#pragma once
// Where depth frames come from (the `copilot` executable's --depth URIs):
//   png://DIR        a recorded sequence: DIR/*.png (16-bit mm, name order) with
//                    optional DIR/timestamps.txt ("<file> <seconds>" per line; else 30 Hz)
//   openni2://[URI]  a Primesense sensor through OpenNI2 (the first one if URI is empty)
//   oni://FILE       an OpenNI2 recording, played once at its own rate
// (bridge:// — the simulator — is opened by the bridge itself.)

#include <memory>
#include <string>

#include "stack/core/depth_image.h"

namespace copilot {

class DepthSource {
 public:
  virtual ~DepthSource() = default;
  // The next frame if one is due, waiting at most timeout_s; false if none.
  // Recordings release each frame when its time since the first poll has come.
  virtual bool poll(DepthImage& out, double timeout_s) = 0;
  // A recording that has played out (a live sensor never finishes).
  virtual bool finished() const = 0;
  virtual std::string name() const = 0;
};

// Opens a source; throws std::runtime_error with a one-line message naming the
// URI and what is wrong (unknown scheme, no such folder, no PNGs, no device).
std::unique_ptr<DepthSource> open_depth_source(const std::string& uri);

// OpenNI2 sources (openni2_source.cpp).
std::unique_ptr<DepthSource> open_openni2_source(const std::string& uri, bool recording);

}  // namespace copilot
