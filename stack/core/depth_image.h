#pragma once
// A depth frame at the I/O boundary (DESIGN.md): uint16 millimetres along the
// optical axis, 0 = no return (the OpenNI convention), row-major in the
// sensor's native (unrotated) image.

#include <cstdint>
#include <vector>

namespace copilot {

struct DepthImage {
  int width{0};
  int height{0};
  double stamp_s{0.0};             // capture time
  std::vector<std::uint16_t> mm;   // width * height values, index v * width + u

  std::uint16_t at(int u, int v) const { return mm[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)]; }
  double depth_m(int u, int v) const { return 1e-3 * at(u, v); }
};

}  // namespace copilot
