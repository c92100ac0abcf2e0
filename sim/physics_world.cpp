#include "sim/physics_world.h"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btMultiSphereShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <LinearMath/btDefaultMotionState.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace copilot::sim {
namespace {

constexpr int kWorldGroup = 1 << 6;
constexpr int kChairGroup = 1 << 7;
constexpr int kPedestrianGroup = 1 << 8;
constexpr int kKindWorld = 0;
constexpr int kKindFloor = 1;
constexpr int kKindPedestrian = 2;
constexpr int kKindChair = 3;
constexpr double kShapeMargin_m = 0.004;

btVector3 bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btTransform bt(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), bt(Eigen::Vector3d(T.translation())));
}
Eigen::Isometry3d eig(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  T.translation() = eig(t.getOrigin());
  return T;
}
btQuaternion bt_quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return {q.x(), q.y(), q.z(), q.w()};
}

// A rigid body of the chair: the links that move together, as one mass.
struct BodySpec {
  std::string name;
  double mass_kg{0.0};
  Eigen::Vector3d com_m{Eigen::Vector3d::Zero()};  // vehicle frame
  Eigen::Isometry3d T_vehicle_body{Eigen::Isometry3d::Identity()};  // COM, principal axes
  Eigen::Vector3d principal_inertia{Eigen::Vector3d::Zero()};
  std::vector<std::pair<CollisionShape, Eigen::Isometry3d>> shapes;  // shape, T_vehicle_shape
  bool is_wheel{false};  // rolls on the floor (contacts with the floor are not collisions)
};

std::vector<BodySpec> body_specs(const ChairModel& chair) {
  std::vector<BodySpec> bodies;
  const auto find = [&](const std::string& n) -> BodySpec& {
    for (auto& b : bodies) {
      if (b.name == n) return b;
    }
    bodies.push_back({});
    bodies.back().name = n;
    return bodies.back();
  };
  find(std::string(kChassisBody));
  for (const auto& j : chair.joints) find(j.name);
  for (const auto& l : chair.links) {
    BodySpec& b = find(l.body);
    const Eigen::Vector3d c = l.T_vehicle_link * l.com_link_m;
    b.com_m = (b.com_m * b.mass_kg + c * l.mass_kg) / std::max(1e-12, b.mass_kg + l.mass_kg);
    b.mass_kg += l.mass_kg;
    for (const auto& s : l.shapes) b.shapes.emplace_back(s, l.T_vehicle_link * s.T_link_shape);
  }
  for (auto& b : bodies) {
    if (b.mass_kg <= 0.0) throw std::runtime_error("chair body '" + b.name + "' has no mass");
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    for (const auto& l : chair.links) {
      if (l.body != b.name) continue;
      const Eigen::Matrix3d R = l.T_vehicle_link.linear();
      const Eigen::Vector3d d = l.T_vehicle_link * l.com_link_m - b.com_m;
      I += R * l.inertia_link_kgm2 * R.transpose() +
           l.mass_kg * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    Eigen::Matrix3d axes = es.eigenvectors();
    if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
    b.principal_inertia = es.eigenvalues().cwiseMax(1e-6);
    b.T_vehicle_body = Eigen::Isometry3d::Identity();
    b.T_vehicle_body.linear() = axes;
    b.T_vehicle_body.translation() = b.com_m;
    for (const auto& j : chair.joints) {
      if (j.name == b.name) b.is_wheel = std::abs(j.axis.z()) < 0.5;  // horizontal axle
    }
  }
  return bodies;
}

}  // namespace

struct PhysicsWorld::Impl {
  PhysicsParams params;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> statics;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> pedestrians;
  std::vector<worlds::Pedestrian> pedestrian_specs;
  Polygon2 footprint;  // the chair's, vehicle frame
  std::unique_ptr<btMultiBody> chair;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;

  std::vector<std::string> world_names;  // by user index of world objects
  std::vector<BodySpec> bodies;          // 0 = chassis (the multibody's base), then link i+1
  Eigen::Isometry3d T_chassis_vehicle{Eigen::Isometry3d::Identity()};
  int wheel_link[2]{-1, -1};
  double wheel_sign[2]{1.0, 1.0};
  std::vector<int> caster_links;      // swivels and caster wheels: bearing damping
  std::vector<int> suspension_links;  // sprung sliders above the swivels
  double caster_preload_n{0.0};
  std::set<std::pair<int, int>> touching;  // (chair body, world object) pairs touching after the last step

  ~Impl() {
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    if (chair) world.removeMultiBody(chair.get());
    for (auto& p : pedestrians) world.removeRigidBody(p.get());
    for (auto& s : statics) world.removeCollisionObject(s.get());
  }

  // A tyre: an ellipsoid of revolution with the wheel's radius and width. A
  // cylinder on its side touches the floor along a line, Bullet keeps one end of
  // it, and the left and right tyres then bear on opposite edges: the chair pulls
  // to one side. The ellipsoid's contact is the centre of the tread, and its
  // section through the axle is the wheel's circle, so it rolls true.
  btCollisionShape* make_tyre(const CollisionShape& s) {
    const btVector3 centre(0, 0, 0);
    const btScalar radius = s.size_m.x();
    auto shape = std::make_unique<btMultiSphereShape>(&centre, &radius, 1);
    shape->setLocalScaling(btVector3(1.0, 1.0, 0.5 * s.size_m.z() / s.size_m.x()));  // cylinder axis = shape z
    shapes.push_back(std::move(shape));
    return shapes.back().get();
  }

  btCollisionShape* make_shape(const CollisionShape& s) {
    std::unique_ptr<btCollisionShape> shape;
    switch (s.kind) {
      case CollisionShape::Kind::kBox: shape = std::make_unique<btBoxShape>(bt(Eigen::Vector3d(0.5 * s.size_m))); break;
      case CollisionShape::Kind::kCylinder:
        shape = std::make_unique<btCylinderShapeZ>(btVector3(s.size_m.x(), s.size_m.x(), 0.5 * s.size_m.z()));
        break;
      case CollisionShape::Kind::kSphere: shape = std::make_unique<btSphereShape>(s.size_m.x()); break;
    }
    if (s.kind != CollisionShape::Kind::kSphere) shape->setMargin(kShapeMargin_m);
    shapes.push_back(std::move(shape));
    return shapes.back().get();
  }

  void add_world(const worlds::WorldGeometry& g) {
    for (std::size_t i = 0; i < g.parts.size(); ++i) {
      const worlds::Part& p = g.parts[i];
      CollisionShape cs;
      cs.kind = p.shape == worlds::Part::Shape::kBox ? CollisionShape::Kind::kBox : CollisionShape::Kind::kCylinder;
      cs.size_m = p.size_m;
      // The floor is a plane for Bullet: GJK between a 30 m box and a small wheel loses precision.
      btCollisionShape* shape = nullptr;
      if (p.is_floor) {
        shapes.push_back(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), p.top_z_m()));
        shape = shapes.back().get();
      } else {
        shape = make_shape(cs);
      }
      auto obj = std::make_unique<btCollisionObject>();
      obj->setCollisionShape(shape);
      obj->setWorldTransform(p.is_floor ? btTransform::getIdentity() : bt(p.T_world_part));
      obj->setFriction(p.is_floor ? params.floor_friction : params.world_friction);
      obj->setUserIndex(static_cast<int>(world_names.size()));
      obj->setUserIndex2(p.is_floor ? kKindFloor : kKindWorld);
      world_names.push_back(p.name);
      world.addCollisionObject(obj.get(), kWorldGroup, kChairGroup);
      statics.push_back(std::move(obj));
    }
  }

  void add_pedestrians(const worlds::Scenario& s) {
    for (std::size_t i = 0; i < s.pedestrians.size(); ++i) {
      const auto& p = s.pedestrians[i];
      CollisionShape cs;
      cs.kind = CollisionShape::Kind::kCylinder;
      cs.size_m = {p.radius_m, p.radius_m, p.height_m};
      btCollisionShape* shape = make_shape(cs);
      motion_states.push_back(std::make_unique<btDefaultMotionState>(pedestrian_transform(p, worlds::pedestrian_position(p, 0.0))));
      btRigidBody::btRigidBodyConstructionInfo info(0.0, motion_states.back().get(), shape);
      auto body = std::make_unique<btRigidBody>(info);
      body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      body->setActivationState(DISABLE_DEACTIVATION);
      body->setUserIndex(static_cast<int>(world_names.size()));
      body->setUserIndex2(kKindPedestrian);
      world_names.push_back("pedestrian_" + std::to_string(i));
      world.addRigidBody(body.get(), kPedestrianGroup, kChairGroup);
      pedestrians.push_back(std::move(body));
      pedestrian_specs.push_back(p);
    }
  }

  static btTransform pedestrian_transform(const worlds::Pedestrian& p, const Eigen::Vector2d& xy) {
    return btTransform(btQuaternion::getIdentity(), btVector3(xy.x(), xy.y(), 0.5 * p.height_m));
  }

  void add_chair(const ChairModel& model, const worlds::ChairStart& start) {
    bodies = body_specs(model);
    // The links of the multibody: the URDF's moving joints, plus a sprung
    // vertical slider above each caster swivel.
    struct SimJoint {
      std::string name;
      std::string parent_body;
      Eigen::Vector3d pivot_m;
      Eigen::Vector3d axis;
      bool prismatic;
    };
    std::vector<SimJoint> joints;
    for (const auto& j : model.joints) {
      SimJoint sj{j.name, j.parent_body, j.pivot_m, j.axis, false};
      if (std::abs(j.axis.z()) > 0.9 && j.parent_body == kChassisBody) {
        const std::string susp = j.name + "_suspension";
        joints.push_back({susp, std::string(kChassisBody), j.pivot_m, Eigen::Vector3d::UnitZ(), true});
        BodySpec b;
        b.name = susp;
        b.mass_kg = 0.2;
        b.com_m = j.pivot_m;
        b.T_vehicle_body.translation() = j.pivot_m;
        b.principal_inertia = Eigen::Vector3d::Constant(1e-3);
        bodies.push_back(b);
        sj.parent_body = susp;
      }
      joints.push_back(sj);
    }
    // Links in an order where every parent precedes its children.
    std::vector<const SimJoint*> order;
    std::vector<std::string> placed{std::string(kChassisBody)};
    while (order.size() < joints.size()) {
      const std::size_t before = order.size();
      for (const auto& j : joints) {
        const bool done = std::find(placed.begin(), placed.end(), j.name) != placed.end();
        const bool parent_ready = std::find(placed.begin(), placed.end(), j.parent_body) != placed.end();
        if (!done && parent_ready) {
          order.push_back(&j);
          placed.push_back(j.name);
        }
      }
      if (order.size() == before) throw std::runtime_error("chair joints do not form a tree from the chassis");
    }
    const auto body_of = [&](const std::string& n) -> const BodySpec& {
      for (const auto& b : bodies) {
        if (b.name == n) return b;
      }
      throw std::runtime_error("chair body '" + n + "' missing");
    };
    const auto link_index = [&](const std::string& n) {
      for (std::size_t i = 0; i < order.size(); ++i) {
        if (order[i]->name == n) return static_cast<int>(i);
      }
      return -1;
    };
    // Reorder bodies to match: chassis, then links.
    std::vector<BodySpec> ordered{body_of(std::string(kChassisBody))};
    for (const auto* j : order) ordered.push_back(body_of(j->name));
    bodies = std::move(ordered);
    double total_mass = 0.0;
    for (const auto& b : bodies) total_mass += b.mass_kg;
    caster_preload_n = params.caster_preload_fraction * total_mass * 9.81 / 4.0;

    const BodySpec& base = bodies[0];
    chair = std::make_unique<btMultiBody>(static_cast<int>(order.size()), base.mass_kg, bt(base.principal_inertia),
                                          false, false);
    for (std::size_t i = 0; i < order.size(); ++i) {
      const SimJoint& j = *order[i];
      const BodySpec& child = bodies[i + 1];
      const int parent_index = link_index(j.parent_body);
      const BodySpec& parent = bodies[static_cast<std::size_t>(parent_index + 1)];
      const Eigen::Matrix3d R_parent = parent.T_vehicle_body.linear();
      const Eigen::Matrix3d R_child = child.T_vehicle_body.linear();
      const btQuaternion rot = bt_quat(R_child.transpose() * R_parent);
      const btVector3 axis = bt(Eigen::Vector3d(R_child.transpose() * j.axis));
      const btVector3 parent_to_pivot = bt(Eigen::Vector3d(R_parent.transpose() * (j.pivot_m - parent.com_m)));
      const btVector3 pivot_to_com = bt(Eigen::Vector3d(R_child.transpose() * (child.com_m - j.pivot_m)));
      if (j.prismatic) {
        chair->setupPrismatic(static_cast<int>(i), child.mass_kg, bt(child.principal_inertia), parent_index, rot, axis,
                              parent_to_pivot, pivot_to_com, true);
        suspension_links.push_back(static_cast<int>(i));
        continue;
      }
      chair->setupRevolute(static_cast<int>(i), child.mass_kg, bt(child.principal_inertia), parent_index, rot, axis,
                           parent_to_pivot, pivot_to_com, true);
      if (j.name == model.left_wheel.joint || j.name == model.right_wheel.joint) {
        const int side = j.name == model.left_wheel.joint ? 0 : 1;
        wheel_link[side] = static_cast<int>(i);
        wheel_sign[side] = j.axis.y() >= 0.0 ? 1.0 : -1.0;
      } else {
        caster_links.push_back(static_cast<int>(i));
      }
    }
    if (wheel_link[0] < 0 || wheel_link[1] < 0) throw std::runtime_error("chair drive wheels missing from the joints");
    chair->finalizeMultiDof();
    chair->setLinearDamping(0.0);
    chair->setAngularDamping(0.0);
    chair->setHasSelfCollision(false);
    chair->setUseGyroTerm(true);

    Eigen::Isometry3d T_world_vehicle = Eigen::Isometry3d::Identity();
    T_world_vehicle.translate(Eigen::Vector3d(start.x_m, start.y_m, 0.0005));
    T_world_vehicle.rotate(Eigen::AngleAxisd(start.yaw_deg * std::numbers::pi / 180.0, Eigen::Vector3d::UnitZ()));
    T_chassis_vehicle = base.T_vehicle_body.inverse();
    chair->setBaseWorldTransform(bt(Eigen::Isometry3d(T_world_vehicle * base.T_vehicle_body)));
    world.addMultiBody(chair.get());

    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const BodySpec& spec = bodies[b];
      if (spec.shapes.empty()) continue;  // caster forks, suspension sliders: mass only
      auto compound = std::make_unique<btCompoundShape>();
      for (const auto& [shape, T_vehicle_shape] : spec.shapes) {
        btCollisionShape* child = spec.is_wheel && shape.kind == CollisionShape::Kind::kCylinder ? make_tyre(shape)
                                                                                                 : make_shape(shape);
        compound->addChildShape(bt(Eigen::Isometry3d(spec.T_vehicle_body.inverse() * T_vehicle_shape)), child);
      }
      btCompoundShape* cs = compound.get();
      shapes.push_back(std::move(compound));
      const int link = static_cast<int>(b) - 1;
      auto col = std::make_unique<btMultiBodyLinkCollider>(chair.get(), link);
      col->setCollisionShape(cs);
      col->setWorldTransform(bt(Eigen::Isometry3d(T_world_vehicle * spec.T_vehicle_body)));
      col->setFriction(spec.is_wheel ? (spec.name == model.left_wheel.joint || spec.name == model.right_wheel.joint
                                            ? params.wheel_friction
                                            : params.caster_friction)
                                     : params.world_friction);
      col->setUserIndex(static_cast<int>(b));
      col->setUserIndex2(kKindChair);
      world.addCollisionObject(col.get(), kChairGroup, kWorldGroup | kPedestrianGroup);
      if (link < 0) {
        chair->setBaseCollider(col.get());
      } else {
        chair->getLink(link).m_collider = col.get();
      }
      colliders.push_back(std::move(col));
    }
    btAlignedObjectArray<btQuaternion> q;
    btAlignedObjectArray<btVector3> v;
    chair->forwardKinematics(q, v);
    chair->updateCollisionObjectWorldTransforms(q, v);
  }
};

PhysicsWorld::PhysicsWorld(const worlds::Scenario& scenario, const worlds::WorldGeometry& geometry,
                           const ChairModel& chair, const PhysicsParams& params)
    : impl_(std::make_unique<Impl>()) {
  impl_->params = params;
  impl_->world.setGravity(btVector3(0, 0, -9.81));
  impl_->world.getSolverInfo().m_numIterations = params.solver_iterations;
  // Plain friction rows instead of the implicit cone: converges in fewer
  // iterations (odometry-vs-truth settles at 10 instead of drifting with the count).
  impl_->world.getSolverInfo().m_solverMode |= SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;
  impl_->add_world(geometry);
  impl_->add_pedestrians(scenario);
  impl_->footprint = chair.footprint;
  impl_->add_chair(chair, scenario.chair);
  for (const auto& p : scenario.pedestrians) pedestrian_xy_.push_back(worlds::pedestrian_position(p, 0.0));
  pedestrian_walked_m_.assign(scenario.pedestrians.size(), 0.0);
}

PhysicsWorld::~PhysicsWorld() = default;

void PhysicsWorld::step() {
  Impl& m = *impl_;
  btMultiBody& mb = *m.chair;
  const double demand[2] = {command_.left, command_.right};
  for (int side = 0; side < 2; ++side) {
    const int link = m.wheel_link[side];
    const double omega = m.wheel_sign[side] * mb.getJointVel(link);
    mb.addJointTorque(link, m.wheel_sign[side] * wheel_torque_nm(m.params.motor, demand[side], omega, command_.brake));
  }
  for (const int link : m.caster_links) mb.addJointTorque(link, -m.params.caster_damping_nms * mb.getJointVel(link));
  for (const int link : m.suspension_links) {
    // q > 0: the caster pushed up into the chassis. A preloaded spring, a damper and stiff end stops.
    const double q = mb.getJointPos(link);
    const double v = mb.getJointVel(link);
    const double travel = m.params.caster_travel_m;
    double f = -m.caster_preload_n - m.params.caster_spring_n_per_m * q - m.params.caster_damper_ns_per_m * v;
    if (q > travel) f -= 50.0 * m.params.caster_spring_n_per_m * (q - travel);
    if (q < -travel) f -= 50.0 * m.params.caster_spring_n_per_m * (q + travel);
    mb.addJointTorque(link, f);
  }
  if (!m.pedestrians.empty()) {
    // Each pedestrian takes its next step on schedule unless that step walks it into the chair.
    const Polygon2 chair_now = m.footprint.transformed(chair_pose2());
    const auto clearance = [&](const Eigen::Vector2d& p) {
      return chair_now.contains(p) ? -chair_now.boundary_distance_m(p) : chair_now.boundary_distance_m(p);
    };
    for (std::size_t i = 0; i < m.pedestrians.size(); ++i) {
      const worlds::Pedestrian& spec = m.pedestrian_specs[i];
      if (time_s_ + 1.0 / 240.0 < spec.start_time_s) continue;
      const double walked = pedestrian_walked_m_[i] + spec.speed_mps / 240.0;
      const Eigen::Vector2d next = worlds::pedestrian_position_along(spec, walked);
      // Looking half a metre along its path: would it pass closer than is comfortable, and closer than it is now?
      const double keep = std::min(spec.radius_m + m.params.pedestrian_gap_m, clearance(pedestrian_xy_[i]));
      bool blocked = false;
      for (int k = 0; k <= 5 && !blocked; ++k) {
        blocked = clearance(worlds::pedestrian_position_along(spec, walked + 0.1 * k)) < keep - 1e-6;
      }
      if (blocked) continue;  // waits
      pedestrian_walked_m_[i] = walked;
      pedestrian_xy_[i] = next;
      m.motion_states[i]->setWorldTransform(Impl::pedestrian_transform(spec, next));
    }
  }
  m.world.stepSimulation(1.0 / 240.0, 0, 1.0 / 240.0);
  time_s_ += 1.0 / 240.0;

  // Contacts: a chair body within contact_distance of a non-chair object, except wheels on the floor.
  std::set<std::pair<int, int>> now;
  const int n = m.dispatcher.getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* manifold = m.dispatcher.getManifoldByIndexInternal(i);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* b = manifold->getBody1();
    const bool a_chair = a->getUserIndex2() == kKindChair;
    if (a_chair == (b->getUserIndex2() == kKindChair)) continue;
    const btCollisionObject* chair_obj = a_chair ? a : b;
    const btCollisionObject* other = a_chair ? b : a;
    const BodySpec& body = m.bodies[static_cast<std::size_t>(chair_obj->getUserIndex())];
    if (other->getUserIndex2() == kKindFloor && body.is_wheel) continue;
    int deepest = -1;
    double min_d = m.params.contact_distance_m;
    for (int k = 0; k < manifold->getNumContacts(); ++k) {
      const double d = manifold->getContactPoint(k).getDistance();
      if (d < min_d) {
        min_d = d;
        deepest = k;
      }
    }
    if (deepest < 0) continue;
    const std::pair<int, int> key{chair_obj->getUserIndex(), other->getUserIndex()};
    now.insert(key);
    if (!m.touching.contains(key)) {
      const btManifoldPoint& pt = manifold->getContactPoint(deepest);
      contacts_.push_back({time_s_, eig(a_chair ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB()), body.name,
                           m.world_names[static_cast<std::size_t>(other->getUserIndex())], -min_d});
    }
  }
  m.touching = std::move(now);
}

Transform3<frame::World, frame::Vehicle> PhysicsWorld::chair_pose() const {
  return Transform3<frame::World, frame::Vehicle>(eig(impl_->chair->getBaseWorldTransform()) * impl_->T_chassis_vehicle);
}

double PhysicsWorld::forward_speed_mps() const {
  const auto T = chair_pose();
  const btMultiBody& mb = *impl_->chair;
  const Eigen::Vector3d com = eig(mb.getBasePos());
  const Eigen::Vector3d v_origin = eig(mb.getBaseVel()) + eig(mb.getBaseOmega()).cross(T.translation() - com);
  return v_origin.dot(T.rotation().col(0));
}

double PhysicsWorld::yaw_rate_radps() const {
  return eig(impl_->chair->getBaseOmega()).dot(chair_pose().rotation().col(2));
}

double PhysicsWorld::wheel_angle_rad(Side side) const {
  const int s = static_cast<int>(side);
  return impl_->wheel_sign[s] * impl_->chair->getJointPos(impl_->wheel_link[s]);
}

double PhysicsWorld::wheel_speed_radps(Side side) const {
  const int s = static_cast<int>(side);
  return impl_->wheel_sign[s] * impl_->chair->getJointVel(impl_->wheel_link[s]);
}

}  // namespace copilot::sim
