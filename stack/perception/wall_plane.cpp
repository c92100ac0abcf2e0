#include "stack/perception/wall_plane.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace copilot {
namespace {

// Least-squares plane through the given points (PCA), normal pointing away from the origin.
void refine(const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::Indices& inliers, Eigen::Vector3d& n, double& d) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto i : inliers) mean += cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>();
  mean /= static_cast<double>(inliers.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto i : inliers) {
    const Eigen::Vector3d q = cloud[static_cast<std::size_t>(i)].getVector3fMap().cast<double>() - mean;
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  n = es.eigenvectors().col(0);
  if (n.dot(mean) < 0.0) n = -n;
  d = n.dot(mean);
}

}  // namespace

WallPlane fit_wall_plane(const DepthImage& depth, const DepthIntrinsics& in, const WallPlaneParams& p) {
  if (depth.width != in.width_px || depth.height != in.height_px ||
      depth.mm.size() != static_cast<std::size_t>(depth.width) * static_cast<std::size_t>(depth.height)) {
    throw std::invalid_argument("wall plane: the frame is " + std::to_string(depth.width) + "x" +
                                std::to_string(depth.height) + ", the sensor " + std::to_string(in.width_px) + "x" +
                                std::to_string(in.height_px));
  }
  const int stride = std::max(1, p.stride_px);
  auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->reserve(static_cast<std::size_t>((depth.width / stride + 1) * (depth.height / stride + 1)));
  std::vector<float> z;
  for (int v = stride / 2; v < depth.height; v += stride) {
    for (int u = stride / 2; u < depth.width; u += stride) {
      if (!depth.at(u, v)) continue;
      const Eigen::Vector3f q = (depth.depth_m(u, v) * in.unproject(u, v)).cast<float>();
      cloud->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
      z.push_back(q.z());
    }
  }
  WallPlane out;
  out.points = cloud->size();
  if (out.points < std::max<std::size_t>(p.min_points, 3)) {
    throw PlaneNotFound("plane not found: " + std::to_string(out.points) + " returns sampled (every " +
                        std::to_string(stride) + " px), at least " + std::to_string(p.min_points) + " needed");
  }
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  const double z_med = z[z.size() / 2];
  const double threshold = p.threshold_m + p.threshold_per_m2 * z_med * z_med;

  auto model = std::make_shared<pcl::SampleConsensusModelPlane<pcl::PointXYZ>>(cloud);  // fixed seed: deterministic
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, threshold);
  ransac.setMaxIterations(p.max_iterations);
  ransac.setProbability(p.probability);
  ransac.setNumberOfThreads(1);
  pcl::Indices inliers;
  Eigen::VectorXf coeff;
  if (ransac.computeModel()) {
    ransac.getInliers(inliers);
    ransac.getModelCoefficients(coeff);
  }
  const auto min_inliers = static_cast<std::size_t>(std::ceil(p.min_inlier_fraction * static_cast<double>(out.points)));
  if (inliers.size() < std::max<std::size_t>(min_inliers, 3) || coeff.size() != 4) {
    throw PlaneNotFound("plane not found: the best plane holds " + std::to_string(inliers.size()) + " of " +
                        std::to_string(out.points) + " sampled returns within " +
                        std::to_string(static_cast<int>(std::lround(1e3 * threshold))) + " mm, at least " +
                        std::to_string(static_cast<int>(std::lround(100.0 * p.min_inlier_fraction))) + " % needed");
  }
  Eigen::Vector3d n = coeff.head<3>().cast<double>();
  double d = -static_cast<double>(coeff[3]);
  const double len = n.norm();
  n /= len;
  d /= len;
  if (d < 0.0) {
    n = -n;
    d = -d;
  }
  if (p.refine_least_squares) {
    for (int round = 0; round < 2; ++round) {
      refine(*cloud, inliers, n, d);
      const Eigen::Vector4f c4(static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z()),
                               static_cast<float>(-d));
      pcl::Indices again;
      model->selectWithinDistance(c4, threshold, again);
      if (again.size() < 3) break;
      inliers.swap(again);
    }
  }
  out.normal = n;
  out.offset_m = d;
  out.inliers = inliers.size();
  out.inlier_fraction = static_cast<double>(inliers.size()) / static_cast<double>(out.points);
  if (out.inliers < min_inliers) {
    throw PlaneNotFound("plane not found: the refined plane holds " + std::to_string(out.inliers) + " of " +
                        std::to_string(out.points) + " sampled returns");
  }
  return out;
}

double optical_axis_angle_rad(const WallPlane& plane) {
  return std::acos(std::clamp(std::abs(plane.normal.z()) / plane.normal.norm(), 0.0, 1.0));
}

}  // namespace copilot
