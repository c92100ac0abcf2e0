#include "stack/perception/depth_lut.h"

#include <opencv2/core.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace copilot {

void DepthLut::correct(DepthImage& image) const {
  if (image.width != width || image.height != height) {
    throw std::invalid_argument("depth LUT of " + serial + " is " + std::to_string(width) + "x" + std::to_string(height) +
                                ", the frame " + std::to_string(image.width) + "x" + std::to_string(image.height));
  }
  for (std::size_t i = 0; i < image.mm.size(); ++i) {
    if (!image.mm[i]) continue;
    const double z = 1e-3 * image.mm[i];
    const double mm = std::round(1000.0 * z * scale(i, z));
    image.mm[i] = mm > 0.0 && mm < 65535.0 ? static_cast<std::uint16_t>(mm) : 0;
  }
}

std::pair<Eigen::Vector3d, double> fit_plane(const DepthImage& d, const DepthIntrinsics& in) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  std::size_t n = 0;
  for (int v = 0; v < d.height; v += 2) {
    for (int u = 0; u < d.width; u += 2) {
      if (!d.at(u, v)) continue;
      const Eigen::Vector3d p = d.depth_m(u, v) * in.unproject(u, v);
      mean += p;
      scatter += p * p.transpose();
      ++n;
    }
  }
  if (n < 100) throw std::invalid_argument("plane fit: too few returns (" + std::to_string(n) + ")");
  mean /= static_cast<double>(n);
  const Eigen::Matrix3d cov = scatter / static_cast<double>(n) - mean * mean.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  Eigen::Vector3d normal = es.eigenvectors().col(0);
  if (normal.dot(mean) < 0.0) normal = -normal;
  return {normal, normal.dot(mean)};
}

DepthLut fit_depth_lut(const std::vector<WallCapture>& captures, const DepthIntrinsics& in, const LutFitParams& p) {
  const int w = in.width_px;
  const int h = in.height_px;
  const auto pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  for (std::size_t k = 0; k < captures.size(); ++k) {
    const auto& c = captures[k];
    if (c.depth.width != w || c.depth.height != h || c.depth.mm.size() != pixels) {
      throw std::invalid_argument("capture " + std::to_string(k) + ": " + std::to_string(c.depth.width) + "x" +
                                  std::to_string(c.depth.height) + ", the sensor is " + std::to_string(w) + "x" +
                                  std::to_string(h));
    }
    std::size_t valid = 0;
    for (const auto v : c.depth.mm) valid += v ? 1 : 0;
    if (valid < pixels / 4) {
      throw std::invalid_argument("capture " + std::to_string(k) + ": only " + std::to_string(valid) +
                                  " returns (a wall should fill the view)");
    }
  }
  DepthLut lut;
  lut.serial = in.serial;
  lut.width = w;
  lut.height = h;
  lut.a.assign(pixels, 0.0f);
  lut.b.assign(pixels, 0.0f);
  lut.c.assign(pixels, 1.0f);
  // Per pixel: normal equations of K = a z^2 + b z + c over the captures that see it.
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto i = static_cast<std::size_t>(v * w + u);
      const Eigen::Vector3d ray = in.unproject(u, v);
      Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
      Eigen::Vector3d Atk = Eigen::Vector3d::Zero();
      int n = 0;
      for (const auto& c : captures) {
        if (!c.depth.mm[i]) continue;
        const double z = 1e-3 * c.depth.mm[i];
        const double z_true = c.offset_m / c.normal.dot(ray);  // where this pixel's ray meets the wall
        const double k = z_true / z;
        if (!(std::abs(k - 1.0) <= p.max_scale_error)) continue;
        const Eigen::Vector3d row(z * z, z, 1.0);
        AtA += row * row.transpose();
        Atk += row * k;
        ++n;
      }
      if (n < p.min_captures) continue;
      // Ridge towards K = 1 keeps pixels with depths bunched together well posed.
      AtA += 1e-6 * Eigen::Matrix3d::Identity();
      Atk += 1e-6 * Eigen::Vector3d(0.0, 0.0, 1.0);
      const Eigen::Vector3d x = AtA.ldlt().solve(Atk);
      lut.a[i] = static_cast<float>(x[0]);
      lut.b[i] = static_cast<float>(x[1]);
      lut.c[i] = static_cast<float>(x[2]);
    }
  }
  return lut;
}

void save_depth_lut(const DepthLut& lut, const std::string& path) {
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot write the depth LUT");
  fs << "serial" << lut.serial << "width_px" << lut.width << "height_px" << lut.height;
  const auto mat = [&](const std::vector<float>& v) {
    return cv::Mat(lut.height, lut.width, CV_32F, const_cast<float*>(v.data())).clone();
  };
  fs << "A" << mat(lut.a) << "B" << mat(lut.b) << "C" << mat(lut.c);
}

DepthLut load_depth_lut(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": not a depth LUT file: " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot open the depth LUT");
  DepthLut lut;
  fs["serial"] >> lut.serial;
  fs["width_px"] >> lut.width;
  fs["height_px"] >> lut.height;
  const auto vec = [&](const char* key, std::vector<float>& out) {
    cv::Mat m;
    fs[key] >> m;
    if (m.rows != lut.height || m.cols != lut.width || m.type() != CV_32F) {
      throw std::runtime_error(path + ": '" + key + "' is not a " + std::to_string(lut.width) + "x" +
                               std::to_string(lut.height) + " float matrix");
    }
    out.assign(m.begin<float>(), m.end<float>());
  };
  if (lut.width <= 0 || lut.height <= 0) throw std::runtime_error(path + ": missing or bad width_px/height_px");
  vec("A", lut.a);
  vec("B", lut.b);
  vec("C", lut.c);
  return lut;
}

}  // namespace copilot
