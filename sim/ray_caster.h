#pragma once
// Bullet ray casts against a world's static parts: an oracle for the renderer
// on sampled pixels (about 400x slower than EGL per frame; not thread-safe).

#include <Eigen/Core>

#include <memory>
#include <optional>

#include "worlds/world_geometry.h"

namespace copilot::sim {

class RayCaster {
 public:
  explicit RayCaster(const worlds::WorldGeometry& geometry, bool include_glass = true);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // The first hit along from -> to (world frame), or nullopt.
  std::optional<Eigen::Vector3d> cast(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace copilot::sim
