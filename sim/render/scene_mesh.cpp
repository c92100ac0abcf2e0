#include "sim/render/scene_mesh.h"

#include <cmath>
#include <numbers>
#include <string>

namespace copilot::sim {
namespace {

struct Mesh {
  std::vector<SceneVertex>& vertices;
  std::vector<std::uint32_t>& indices;

  void add_quad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, const Eigen::Vector3d& d,
                const Eigen::Vector3d& n, float material) {
    const auto base = static_cast<std::uint32_t>(vertices.size());
    for (const auto* p : {&a, &b, &c, &d}) {
      vertices.push_back({{static_cast<float>(p->x()), static_cast<float>(p->y()), static_cast<float>(p->z())},
                          {static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())},
                          material});
    }
    for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) indices.push_back(base + i);
  }
};

// A box of full extents `size` centred at T's origin.
void add_box(Mesh& m, const Eigen::Isometry3d& T, const Eigen::Vector3d& size, float material) {
  const Eigen::Vector3d h = 0.5 * size;
  for (int axis = 0; axis < 3; ++axis) {
    for (double s : {-1.0, 1.0}) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = s;
      const int u = (axis + 1) % 3;
      const int v = (axis + 2) % 3;
      Eigen::Vector3d corner[4];
      const double su[4] = {-1, 1, 1, -1};
      const double sv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        corner[k][axis] = s * h[axis];
        corner[k][u] = su[k] * h[u];
        corner[k][v] = sv[k] * h[v];
        corner[k] = T * corner[k];
      }
      m.add_quad(corner[0], corner[1], corner[2], corner[3], T.linear() * n, material);
    }
  }
}

// A cylinder along T's z axis, centred at T's origin.
void add_cylinder(Mesh& m, const Eigen::Isometry3d& T, double radius, double length, float material, int segments = 24) {
  const double hz = 0.5 * length;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / segments;
    const double a1 = 2.0 * std::numbers::pi * (i + 1) / segments;
    const Eigen::Vector3d r0(std::cos(a0), std::sin(a0), 0.0);
    const Eigen::Vector3d r1(std::cos(a1), std::sin(a1), 0.0);
    const Eigen::Vector3d mid = (0.5 * (r0 + r1)).normalized();
    m.add_quad(T * Eigen::Vector3d(radius * r0 + Eigen::Vector3d(0, 0, -hz)),
               T * Eigen::Vector3d(radius * r1 + Eigen::Vector3d(0, 0, -hz)),
               T * Eigen::Vector3d(radius * r1 + Eigen::Vector3d(0, 0, hz)),
               T * Eigen::Vector3d(radius * r0 + Eigen::Vector3d(0, 0, hz)), T.linear() * mid, material);
    for (double s : {-1.0, 1.0}) {  // caps as degenerate quads (triangles)
      const Eigen::Vector3d c = T * Eigen::Vector3d(0, 0, s * hz);
      m.add_quad(c, T * Eigen::Vector3d(radius * r0 + Eigen::Vector3d(0, 0, s * hz)),
                 T * Eigen::Vector3d(radius * r1 + Eigen::Vector3d(0, 0, s * hz)), c, T.linear() * Eigen::Vector3d(0, 0, s),
                 material);
    }
  }
}

void add_sphere(Mesh& m, const Eigen::Isometry3d& T, double radius, float material) {
  const int rings = 8;
  const int segments = 16;
  const auto point = [&](int r, int s) {
    const double th = std::numbers::pi * r / rings;
    const double ph = 2.0 * std::numbers::pi * s / segments;
    return Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const Eigen::Vector3d a = point(r, s), b = point(r + 1, s), c = point(r + 1, s + 1), d = point(r, s + 1);
      m.add_quad(T * Eigen::Vector3d(radius * a), T * Eigen::Vector3d(radius * b), T * Eigen::Vector3d(radius * c),
                 T * Eigen::Vector3d(radius * d), T.linear() * (a + b + c + d).normalized(), material);
    }
  }
}

float material_code(worlds::Material m) { return static_cast<float>(static_cast<int>(m) + 1); }

}  // namespace

SceneMesh build_scene_mesh(const worlds::WorldGeometry& g, const ChairModel* chair) {
  SceneMesh out;
  Mesh mesh{out.vertices, out.indices};
  const auto size = [&] { return static_cast<std::uint32_t>(out.indices.size()); };
  // Opaque parts, then glass, then the unit cylinder (pedestrians), then the chair.
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& p : g.parts) {
      const bool glass = p.material == worlds::Material::kGlass;
      if (glass != (pass == 1)) continue;
      if (p.shape == worlds::Part::Shape::kBox) {
        add_box(mesh, p.T_world_part, p.size_m, material_code(p.material));
      } else {
        add_cylinder(mesh, p.T_world_part, p.size_m.x(), p.size_m.z(), material_code(p.material));
      }
    }
    if (pass == 0) out.opaque_count = size();
  }
  out.glass_count = size() - out.opaque_count;
  out.cylinder_first = size();
  add_cylinder(mesh, Eigen::Isometry3d::Identity(), 1.0, 1.0, material_code(worlds::Material::kMatte), 16);
  out.cylinder_count = size() - out.cylinder_first;
  out.chair_first = size();
  if (chair) {
    for (const auto& l : chair->links) {
      if (l.name.find("depth") != std::string::npos) continue;  // the sensors do not see their own housings
      for (const auto& s : l.shapes) {
        const Eigen::Isometry3d T = l.T_vehicle_link * s.T_link_shape;
        const float m = material_code(worlds::Material::kDark);
        switch (s.kind) {
          case CollisionShape::Kind::kBox: add_box(mesh, T, s.size_m, m); break;
          case CollisionShape::Kind::kCylinder: add_cylinder(mesh, T, s.size_m.x(), s.size_m.z(), m); break;
          case CollisionShape::Kind::kSphere: add_sphere(mesh, T, s.size_m.x(), m); break;
        }
      }
    }
  }
  out.chair_count = size() - out.chair_first;
  return out;
}

}  // namespace copilot::sim
