#pragma once
// The chair as the stack and the simulator both see it, loaded from one URDF
// (urdf/copilot_chair.urdf) and the small YAML next to it. Immutable once loaded.

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "stack/core/depth_intrinsics.h"
#include "stack/core/polygon.h"
#include "stack/core/pose.h"

namespace copilot {

// Names the loader requires in the URDF.
namespace chair_names {
inline constexpr std::string_view kRootLink = "base_footprint";  // the vehicle frame
inline constexpr std::string_view kLeftWheelJoint = "left_drive_wheel_joint";
inline constexpr std::string_view kRightWheelJoint = "right_drive_wheel_joint";
inline constexpr std::string_view kOccupantLink = "seated_user";
// Each caster is "<prefix>_swivel_joint" (continuous, vertical axis) whose child
// link carries "<prefix>_wheel_joint" (continuous) to a cylinder wheel.
inline constexpr std::string_view kCasterPrefixes[] = {"front_left_caster", "front_right_caster",
                                                       "rear_left_caster", "rear_right_caster"};
}  // namespace chair_names

// A malformed or incomplete chair description; the message names the file and
// the link, joint or key at fault.
class ChairModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DriveWheel {
  std::string joint;
  std::string link;
  Eigen::Vector3d center_m{Eigen::Vector3d::Zero()};  // axle centre, vehicle frame
  double radius_m{0.0};
  double width_m{0.0};
};

struct Caster {
  std::string swivel_joint;
  std::string wheel_joint;
  std::string wheel_link;
  Eigen::Vector3d swivel_m{Eigen::Vector3d::Zero()};        // swivel axis point, vehicle frame
  Eigen::Vector3d wheel_center_m{Eigen::Vector3d::Zero()};  // at zero swivel angle
  double wheel_radius_m{0.0};
  double trail_m{0.0};  // horizontal distance from swivel axis to wheel axle
};

// One collision shape of a link, in the link frame.
struct CollisionShape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind{Kind::kBox};
  // box: full extents (x, y, z); cylinder: (radius, radius, length along its z); sphere: radius in all three
  Eigen::Vector3d size_m{Eigen::Vector3d::Zero()};
  Eigen::Isometry3d T_link_shape{Eigen::Isometry3d::Identity()};
};

// A URDF link at the chair's rest pose (every joint at zero).
struct ChairLink {
  std::string name;
  // The rigid body it moves with: kChassisBody for links fixed to the root,
  // otherwise the name of the nearest moving joint above it.
  std::string body;
  Eigen::Isometry3d T_vehicle_link{Eigen::Isometry3d::Identity()};
  double mass_kg{0.0};
  Eigen::Vector3d com_link_m{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d inertia_link_kgm2{Eigen::Matrix3d::Zero()};  // about the COM, in link axes
  std::vector<CollisionShape> shapes;
};
inline constexpr std::string_view kChassisBody = "chassis";

// A moving (continuous or revolute) joint at rest; its child body carries its name.
struct ChairJoint {
  std::string name;
  std::string parent_body;
  Eigen::Vector3d pivot_m{Eigen::Vector3d::Zero()};  // vehicle frame
  Eigen::Vector3d axis{Eigen::Vector3d::UnitY()};    // vehicle frame, unit length
};

struct SensorMount {
  std::string link;                    // optical-frame link name, also the sensor's name
  SensorMountTransform T_vehicle_sensor;  // maps optical-frame points to the vehicle frame
  DepthIntrinsics intrinsics;
};

struct ChairModel {
  std::string name;         // the URDF robot name
  std::string urdf_path;
  Polygon2 footprint;       // vehicle frame: convex hull of every collision shape projected on the ground
  DriveWheel left_wheel;
  DriveWheel right_wheel;
  double wheel_radius_m{0.0};
  double wheel_separation_m{0.0};  // between the drive-wheel contact points
  int encoder_ticks_per_rev{0};    // per drive-wheel revolution
  std::vector<Caster> casters;
  std::vector<SensorMount> sensors;  // in the order of the YAML
  std::vector<ChairLink> links;      // every link, for the simulator's bodies
  std::vector<ChairJoint> joints;    // every moving joint (wheels, caster swivels and wheels)
  double chair_mass_kg{0.0};         // every link but the occupant
  double occupant_mass_kg{0.0};

  double metres_per_tick() const;
  double total_mass_kg() const { return chair_mass_kg + occupant_mass_kg; }
  // The sensor whose link is `link`; throws ChairModelError naming it if absent.
  const SensorMount& sensor(std::string_view link) const;
};

// Loads the URDF and its YAML (drive resolution, sensor intrinsics keyed by link).
// Throws ChairModelError (bad URDF, missing link or joint) or ParamError (bad YAML).
ChairModel load_chair_model(const std::string& urdf_path, const std::string& config_path);
// As above with the YAML next to the URDF: the same path with extension .yaml.
ChairModel load_chair_model(const std::string& urdf_path);
// The same from in-memory text; the names stand for the files in messages.
ChairModel parse_chair_model(const std::string& urdf_xml, const std::string& urdf_name,
                             const std::string& config_yaml, const std::string& config_name);

// A human-readable summary (footprint, wheels, casters, masses, sensor poses).
std::string describe(const ChairModel& model);

}  // namespace copilot
