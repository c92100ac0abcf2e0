#include "stack/io/depth_png.h"

#include <opencv2/imgcodecs.hpp>

#include <cstring>
#include <stdexcept>

namespace copilot {

void write_depth_png(const DepthImage& image, const std::string& path) {
  cv::Mat m(image.height, image.width, CV_16UC1, const_cast<std::uint16_t*>(image.mm.data()));
  bool ok = false;
  try {
    ok = cv::imwrite(path, m);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write the depth PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write the depth PNG");
}

DepthImage read_depth_png(const std::string& path) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw std::runtime_error(path + ": cannot read the depth PNG");
  if (m.type() != CV_16UC1) throw std::runtime_error(path + ": not a 16-bit single-channel PNG (depth in mm)");
  DepthImage d;
  d.width = m.cols;
  d.height = m.rows;
  d.mm.resize(static_cast<std::size_t>(m.cols) * static_cast<std::size_t>(m.rows));
  for (int v = 0; v < m.rows; ++v) {
    std::memcpy(&d.mm[static_cast<std::size_t>(v) * static_cast<std::size_t>(m.cols)], m.ptr<std::uint16_t>(v),
                static_cast<std::size_t>(m.cols) * sizeof(std::uint16_t));
  }
  return d;
}

}  // namespace copilot
