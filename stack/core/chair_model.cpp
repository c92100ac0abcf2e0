#include "stack/core/chair_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <numbers>
#include <sstream>

#include "stack/core/yaml_params.h"

namespace copilot {
namespace {

using Iso = Eigen::Isometry3d;

constexpr double kFootprintTolerance_m = 1e-6;  // drops only (numerically) collinear hull vertices: never shrinks the footprint

// Collects urdfdom's console_bridge messages while it parses, so the reason a
// file is rejected ends up in our exception rather than on stderr.
class CaptureConsole : public console_bridge::OutputHandler {
 public:
  CaptureConsole() { console_bridge::useOutputHandler(this); }
  ~CaptureConsole() override { console_bridge::restorePreviousOutputHandler(); }
  CaptureConsole(const CaptureConsole&) = delete;
  CaptureConsole& operator=(const CaptureConsole&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages_ += (messages_.empty() ? "" : "; ") + text;
  }
  const std::string& messages() const { return messages_; }

 private:
  std::string messages_;
};

Iso to_iso(const urdf::Pose& p) {
  Iso t = Iso::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  return t;
}

struct Loader {
  const urdf::ModelInterface& model;
  const std::string& file;

  [[noreturn]] void fail(const std::string& what) const { throw ChairModelError(file + ": " + what); }

  urdf::LinkConstSharedPtr link(std::string_view name) const {
    auto l = model.getLink(std::string(name));
    if (!l) fail("missing link '" + std::string(name) + "'");
    return l;
  }
  urdf::JointConstSharedPtr joint(std::string_view name) const {
    auto j = model.getJoint(std::string(name));
    if (!j) fail("missing joint '" + std::string(name) + "'");
    return j;
  }
  // T_vehicle_link at zero joint positions: the chain of joint origins up to the root.
  Iso pose_of(const urdf::Link& l) const {
    Iso t = Iso::Identity();
    for (const urdf::Link* cur = &l; cur->parent_joint;) {
      t = to_iso(cur->parent_joint->parent_to_joint_origin_transform) * t;
      auto parent = model.getLink(cur->parent_joint->parent_link_name);
      if (!parent) fail("joint '" + cur->parent_joint->name + "' names a missing parent link");
      cur = parent.get();
    }
    return t;
  }
  void expect_continuous(const urdf::Joint& j, const Eigen::Vector3d& axis_vehicle, const Iso& T_vehicle_joint,
                         const char* axis_name) const {
    if (j.type != urdf::Joint::CONTINUOUS && j.type != urdf::Joint::REVOLUTE) {
      fail("joint '" + j.name + "' must be continuous (it is a wheel or swivel)");
    }
    const Eigen::Vector3d a = T_vehicle_joint.linear() * Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
    if (std::abs(std::abs(a.normalized().dot(axis_vehicle)) - 1.0) > 1e-3) {
      fail("joint '" + j.name + "' must turn about the vehicle's " + axis_name + " axis");
    }
  }
  // The radius and length of the link's (first) cylinder collision shape.
  std::pair<double, double> cylinder(const urdf::Link& l) const {
    for (const auto& c : l.collision_array) {
      if (c && c->geometry && c->geometry->type == urdf::Geometry::CYLINDER) {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*c->geometry);
        return {cyl.radius, cyl.length};
      }
    }
    fail("link '" + l.name + "' needs a cylinder collision shape (it is a wheel)");
  }
};

// Converts a urdfdom collision element; only primitives are supported.
CollisionShape to_shape(const Loader& L, const urdf::Link& link, const urdf::Collision& c) {
  CollisionShape s;
  s.T_link_shape = to_iso(c.origin);
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*c.geometry);
      s.kind = CollisionShape::Kind::kBox;
      s.size_m = {b.dim.x, b.dim.y, b.dim.z};
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cy = static_cast<const urdf::Cylinder&>(*c.geometry);
      s.kind = CollisionShape::Kind::kCylinder;
      s.size_m = {cy.radius, cy.radius, cy.length};
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sp = static_cast<const urdf::Sphere&>(*c.geometry);
      s.kind = CollisionShape::Kind::kSphere;
      s.size_m = Eigen::Vector3d::Constant(sp.radius);
      break;
    }
    default:
      L.fail("link '" + link.name + "': only box, cylinder and sphere collision shapes are supported (the footprint "
             "is computed from them)");
  }
  return s;
}

// Ground projection of one collision shape, as points for the hull.
void project_shape(const CollisionShape& c, const Iso& T_vehicle_link, std::vector<Eigen::Vector2d>& out) {
  const Iso T = T_vehicle_link * c.T_link_shape;
  const auto add = [&](const Eigen::Vector3d& p) { out.push_back((T * p).head<2>()); };
  constexpr int kRing = 72;
  switch (c.kind) {
    case CollisionShape::Kind::kBox:
      for (int i = 0; i < 8; ++i) {
        add({(i & 1 ? 0.5 : -0.5) * c.size_m.x(), (i & 2 ? 0.5 : -0.5) * c.size_m.y(),
             (i & 4 ? 0.5 : -0.5) * c.size_m.z()});
      }
      break;
    case CollisionShape::Kind::kCylinder:
      for (int i = 0; i < kRing; ++i) {
        const double a = 2.0 * std::numbers::pi * i / kRing;
        for (double z : {-0.5 * c.size_m.z(), 0.5 * c.size_m.z()}) {
          add({c.size_m.x() * std::cos(a), c.size_m.x() * std::sin(a), z});
        }
      }
      break;
    case CollisionShape::Kind::kSphere:
      for (int i = 0; i < kRing; ++i) {
        const double a = 2.0 * std::numbers::pi * i / kRing;
        out.push_back(T.translation().head<2>() + c.size_m.x() * Eigen::Vector2d(std::cos(a), std::sin(a)));
      }
      break;
  }
}

struct DriveConfig {
  int encoder_ticks_per_rev{4096};
};

void load(ParamReader& r, DriveConfig& d) {
  r.field("encoder_ticks_per_rev", d.encoder_ticks_per_rev, Presence::kRequired);
  r.ensure(d.encoder_ticks_per_rev > 0, "encoder_ticks_per_rev", "must be positive");
}

struct SensorsConfig {
  std::vector<std::pair<std::string, DepthIntrinsics>> sensors;
};

void load(ParamReader& r, SensorsConfig& s) {
  for (const std::string& name : r.keys()) {
    DepthIntrinsics intr;
    r.section(name, intr, Presence::kRequired);
    s.sensors.emplace_back(name, intr);
  }
  r.ensure(!s.sensors.empty(), "sensors", "must list at least one sensor");
}

struct ChairConfig {
  DriveConfig drive;
  SensorsConfig sensors;
};

void load(ParamReader& r, ChairConfig& c) {
  r.section("drive", c.drive, Presence::kRequired);
  r.section("sensors", c.sensors, Presence::kRequired);
}

std::string read_file(const std::string& path, const char* what) {
  std::ifstream in(path);
  if (!in) throw ChairModelError(path + ": cannot open the " + what);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

double ChairModel::metres_per_tick() const {
  return 2.0 * std::numbers::pi * wheel_radius_m / static_cast<double>(encoder_ticks_per_rev);
}

const SensorMount& ChairModel::sensor(std::string_view link) const {
  for (const auto& s : sensors) {
    if (s.link == link) return s;
  }
  std::string known;
  for (const auto& s : sensors) known += (known.empty() ? "" : ", ") + s.link;
  throw ChairModelError(urdf_path + ": no sensor '" + std::string(link) + "' (sensors: " + known + ")");
}

ChairModel parse_chair_model(const std::string& urdf_xml, const std::string& urdf_name,
                             const std::string& config_yaml, const std::string& config_name) {
  urdf::ModelInterfaceSharedPtr urdf_model;
  {
    CaptureConsole capture;
    urdf_model = urdf::parseURDF(urdf_xml);
    if (!urdf_model) {
      throw ChairModelError(urdf_name + ": not a valid URDF" +
                            (capture.messages().empty() ? std::string() : ": " + capture.messages()));
    }
  }
  const Loader L{*urdf_model, urdf_name};
  const ChairConfig config = load_params_string<ChairConfig>(config_yaml, config_name);

  ChairModel m;
  m.name = urdf_model->getName();
  m.urdf_path = urdf_name;
  m.encoder_ticks_per_rev = config.drive.encoder_ticks_per_rev;

  const auto root = urdf_model->getRoot();
  if (!root || root->name != chair_names::kRootLink) {
    L.fail("the root link must be '" + std::string(chair_names::kRootLink) + "' (the vehicle frame), found '" +
           (root ? root->name : std::string("none")) + "'");
  }

  // Drive wheels.
  const auto wheel = [&](std::string_view joint_name, DriveWheel& w) {
    const auto j = L.joint(joint_name);
    const auto l = L.link(j->child_link_name);
    const Iso T = L.pose_of(*l);
    L.expect_continuous(*j, Eigen::Vector3d::UnitY(), T, "y (left)");
    w.joint = j->name;
    w.link = l->name;
    w.center_m = T.translation();
    std::tie(w.radius_m, w.width_m) = L.cylinder(*l);
  };
  wheel(chair_names::kLeftWheelJoint, m.left_wheel);
  wheel(chair_names::kRightWheelJoint, m.right_wheel);
  if (m.left_wheel.center_m.y() <= m.right_wheel.center_m.y()) {
    L.fail("joint '" + m.left_wheel.joint + "' must be to the left (+y) of '" + m.right_wheel.joint + "'");
  }
  if (std::abs(m.left_wheel.radius_m - m.right_wheel.radius_m) > 1e-3) {
    L.fail("the drive wheels '" + m.left_wheel.link + "' and '" + m.right_wheel.link + "' differ in radius");
  }
  const Eigen::Vector3d mid = 0.5 * (m.left_wheel.center_m + m.right_wheel.center_m);
  if (mid.head<2>().norm() > 1e-3 || std::abs(mid.z() - m.left_wheel.radius_m) > 1e-3) {
    L.fail("link '" + std::string(chair_names::kRootLink) +
           "' must lie on the ground midway between the drive wheels (DESIGN.md vehicle frame)");
  }
  m.wheel_radius_m = m.left_wheel.radius_m;
  m.wheel_separation_m = (m.left_wheel.center_m - m.right_wheel.center_m).norm();

  // Casters.
  for (const std::string_view prefix : chair_names::kCasterPrefixes) {
    Caster c;
    const auto swivel = L.joint(std::string(prefix) + "_swivel_joint");
    const auto fork = L.link(swivel->child_link_name);
    const Iso T_fork = L.pose_of(*fork);
    L.expect_continuous(*swivel, Eigen::Vector3d::UnitZ(), T_fork, "z (vertical)");
    const auto wj = L.joint(std::string(prefix) + "_wheel_joint");
    if (wj->parent_link_name != fork->name) {
      L.fail("joint '" + wj->name + "' must hang from the swivel link '" + fork->name + "'");
    }
    const auto wl = L.link(wj->child_link_name);
    const Iso T_wheel = L.pose_of(*wl);
    L.expect_continuous(*wj, Eigen::Vector3d::UnitY(), T_wheel, "y (left)");
    c.swivel_joint = swivel->name;
    c.wheel_joint = wj->name;
    c.wheel_link = wl->name;
    c.swivel_m = T_fork.translation();
    c.wheel_center_m = T_wheel.translation();
    c.wheel_radius_m = L.cylinder(*wl).first;
    c.trail_m = (c.wheel_center_m - c.swivel_m).head<2>().norm();
    m.casters.push_back(c);
  }

  // Links (bodies, masses, shapes) and the footprint over all of them.
  L.link(chair_names::kOccupantLink);
  std::vector<Eigen::Vector2d> ground;
  std::vector<urdf::LinkSharedPtr> links;
  urdf_model->getLinks(links);
  std::sort(links.begin(), links.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
  for (const auto& l : links) {
    ChairLink cl;
    cl.name = l->name;
    cl.T_vehicle_link = L.pose_of(*l);
    cl.body = std::string(kChassisBody);
    for (auto joint = l->parent_joint; joint; joint = L.link(joint->parent_link_name)->parent_joint) {
      if (joint->type != urdf::Joint::FIXED) {
        cl.body = joint->name;
        break;
      }
    }
    if (l->inertial) {
      cl.mass_kg = l->inertial->mass;
      const Iso T_link_inertial = to_iso(l->inertial->origin);
      cl.com_link_m = T_link_inertial.translation();
      const auto& in = *l->inertial;
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      cl.inertia_link_kgm2 = T_link_inertial.linear() * I * T_link_inertial.linear().transpose();
    }
    (l->name == chair_names::kOccupantLink ? m.occupant_mass_kg : m.chair_mass_kg) += cl.mass_kg;
    for (const auto& c : l->collision_array) {
      if (!c || !c->geometry) continue;
      cl.shapes.push_back(to_shape(L, *l, *c));
      project_shape(cl.shapes.back(), cl.T_vehicle_link, ground);
    }
    m.links.push_back(std::move(cl));
  }
  for (const auto& [name, j] : urdf_model->joints_) {
    if (j->type == urdf::Joint::FIXED) continue;
    if (j->type != urdf::Joint::CONTINUOUS && j->type != urdf::Joint::REVOLUTE) {
      L.fail("joint '" + name + "': only fixed, continuous and revolute joints are supported");
    }
    const auto child = L.link(j->child_link_name);
    const Iso T_child = L.pose_of(*child);
    ChairJoint cj;
    cj.name = name;
    const auto parent = L.link(j->parent_link_name);
    for (const auto& cl : m.links) {
      if (cl.name == parent->name) cj.parent_body = cl.body;
    }
    cj.pivot_m = T_child.translation();
    cj.axis = (T_child.linear() * Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z)).normalized();
    m.joints.push_back(cj);
  }
  m.footprint = Polygon2::convex_hull(ground).simplified(kFootprintTolerance_m);
  if (m.footprint.empty()) L.fail("the collision shapes give no footprint on the ground");
  if (m.occupant_mass_kg <= 0.0) L.fail("link '" + std::string(chair_names::kOccupantLink) + "' needs a mass");

  // Sensors: every link named in the YAML must exist in the URDF.
  for (const auto& [link_name, intrinsics] : config.sensors.sensors) {
    auto l = urdf_model->getLink(link_name);
    if (!l) {
      throw ChairModelError(config_name + ": sensor '" + link_name + "' names a link that " + urdf_name +
                            " does not have");
    }
    m.sensors.push_back({link_name, SensorMountTransform(L.pose_of(*l)), intrinsics});
  }
  return m;
}

ChairModel load_chair_model(const std::string& urdf_path, const std::string& config_path) {
  const std::string urdf = read_file(urdf_path, "URDF");  // first, so a missing URDF is what gets named
  const std::string config = read_file(config_path, "chair YAML");
  return parse_chair_model(urdf, urdf_path, config, config_path);
}

ChairModel load_chair_model(const std::string& urdf_path) {
  const auto dot = urdf_path.find_last_of('.');
  const auto slash = urdf_path.find_last_of('/');
  const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return load_chair_model(urdf_path, (has_ext ? urdf_path.substr(0, dot) : urdf_path) + ".yaml");
}

std::string describe(const ChairModel& m) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(3);
  const AxisBox2 b = m.footprint.bounds();
  o << "chair '" << m.name << "' from " << m.urdf_path << "\n";
  o << "  footprint: " << m.footprint.size() << "-gon, " << b.size_m().x() << " m long x " << b.size_m().y()
    << " m wide (x " << b.min_m.x() << " .. " << b.max_m.x() << ", y " << b.min_m.y() << " .. " << b.max_m.y()
    << "), area " << m.footprint.area_m2() << " m^2\n";
  o << "    vertices (vehicle frame, m):";
  for (const auto& v : m.footprint.vertices()) o << " (" << v.x() << ", " << v.y() << ")";
  o << "\n";
  o << "  drive wheels: radius " << m.wheel_radius_m << " m (diameter " << 2 * m.wheel_radius_m
    << " m), separation " << m.wheel_separation_m << " m, tyre width " << m.left_wheel.width_m << " m\n";
  o << "  encoders: " << m.encoder_ticks_per_rev << " ticks/rev = " << 1000.0 * m.metres_per_tick()
    << " mm/tick\n";
  o << "  casters:";
  for (const auto& c : m.casters) {
    o << "\n    " << c.swivel_joint << ": swivel at (" << c.swivel_m.x() << ", " << c.swivel_m.y() << "), wheel r "
      << c.wheel_radius_m << " m, trail " << c.trail_m << " m";
  }
  o << "\n  mass: chair " << std::setprecision(1) << m.chair_mass_kg << " kg + occupant " << m.occupant_mass_kg
    << " kg = " << m.total_mass_kg() << " kg\n" << std::setprecision(3);
  for (const auto& s : m.sensors) {
    const Eigen::Vector3d t = s.T_vehicle_sensor.translation();
    const Eigen::Vector3d z = s.T_vehicle_sensor.rotate(Eigen::Vector3d::UnitZ());   // optical axis
    const Eigen::Vector3d u = s.T_vehicle_sensor.rotate(Eigen::Vector3d::UnitX());   // image u (columns increase)
    const double rad = 180.0 / std::numbers::pi;
    o << "  sensor " << s.link << " (" << s.intrinsics.model << " #" << s.intrinsics.serial << ", "
      << s.intrinsics.width_px << "x" << s.intrinsics.height_px << ", fx " << s.intrinsics.fx_px << " fy "
      << s.intrinsics.fy_px << " px):\n";
    o << "    at (" << t.x() << ", " << t.y() << ", " << t.z() << ") m; optical axis yaw "
      << std::atan2(z.y(), z.x()) * rad << " deg, pitch " << -std::asin(z.z()) * rad
      << " deg (down +); image u axis along (" << u.x() << ", " << u.y() << ", " << u.z() << ")"
      << (std::abs(u.z()) > 0.7 ? " -> portrait (rolled 90 deg)" : " -> landscape") << "\n";
  }
  return o.str();
}

}  // namespace copilot
