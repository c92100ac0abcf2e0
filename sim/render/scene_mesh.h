#pragma once
// The triangles both depth-render backends draw: the world's parts (opaque,
// then glass), a unit cylinder for pedestrians, and the chair's body, as one
// indexed mesh with a flat normal and a material code per vertex.

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "stack/core/chair_model.h"
#include "worlds/world_geometry.h"

namespace copilot::sim {

struct SceneVertex {
  float pos[3];
  float normal[3];
  float material;  // worlds::Material + 1
};

struct SceneMesh {
  std::vector<SceneVertex> vertices;
  std::vector<std::uint32_t> indices;
  // Ranges of `indices`, three per triangle.
  std::uint32_t opaque_count{0};
  std::uint32_t glass_count{0};   // from opaque_count
  std::uint32_t cylinder_first{0};
  std::uint32_t cylinder_count{0};
  std::uint32_t chair_first{0};
  std::uint32_t chair_count{0};
};

// chair: if given, its body (every collision shape but the depth sensors' own housings), in the vehicle frame.
SceneMesh build_scene_mesh(const worlds::WorldGeometry& geometry, const ChairModel* chair);

// One range of the mesh drawn with a model matrix (world from model).
struct DrawItem {
  std::uint32_t first{0};
  std::uint32_t count{0};
  Eigen::Matrix4d model{Eigen::Matrix4d::Identity()};
};

}  // namespace copilot::sim
