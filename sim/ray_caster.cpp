#include "sim/ray_caster.h"

#include <btBulletCollisionCommon.h>

#include <vector>

namespace copilot::sim {

struct RayCaster::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;

  ~Impl() {
    for (auto& o : objects) world.removeCollisionObject(o.get());
  }
};

RayCaster::RayCaster(const worlds::WorldGeometry& g, bool include_glass) : impl_(std::make_unique<Impl>()) {
  for (const auto& p : g.parts) {
    if (!include_glass && p.material == worlds::Material::kGlass) continue;
    std::unique_ptr<btCollisionShape> shape;
    if (p.shape == worlds::Part::Shape::kBox) {
      shape = std::make_unique<btBoxShape>(btVector3(0.5 * p.size_m.x(), 0.5 * p.size_m.y(), 0.5 * p.size_m.z()));
    } else {
      shape = std::make_unique<btCylinderShapeZ>(btVector3(p.size_m.x(), p.size_m.x(), 0.5 * p.size_m.z()));
    }
    shape->setMargin(0.0);
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    const Eigen::Quaterniond q(p.T_world_part.linear());
    const Eigen::Vector3d t = p.T_world_part.translation();
    obj->setWorldTransform(btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), btVector3(t.x(), t.y(), t.z())));
    impl_->world.addCollisionObject(obj.get());
    impl_->shapes.push_back(std::move(shape));
    impl_->objects.push_back(std::move(obj));
  }
  impl_->world.updateAabbs();
}

RayCaster::~RayCaster() = default;

std::optional<Eigen::Vector3d> RayCaster::cast(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const {
  const btVector3 a(from.x(), from.y(), from.z());
  const btVector3 b(to.x(), to.y(), to.z());
  btCollisionWorld::ClosestRayResultCallback cb(a, b);
  impl_->world.rayTest(a, b, cb);
  if (!cb.hasHit()) return std::nullopt;
  return Eigen::Vector3d(cb.m_hitPointWorld.x(), cb.m_hitPointWorld.y(), cb.m_hitPointWorld.z());
}

}  // namespace copilot::sim
