#pragma once
// Depth frames as 16-bit PNG files in millimetres (0 = no return), the format
// of the simulator's captures and of `png://` recordings.

#include <string>

#include "stack/core/depth_image.h"

namespace copilot {

// Throws std::runtime_error naming the file if it cannot be written.
void write_depth_png(const DepthImage& image, const std::string& path);
// Throws std::runtime_error naming the file if it is missing or not 16-bit single-channel.
DepthImage read_depth_png(const std::string& path);

}  // namespace copilot
