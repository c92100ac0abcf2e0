#pragma once
// One episode, completely described: the world (a wall with its doorway and
// door, what lies beyond, clutter, pedestrians), the chair's start, the
// simulated user and the faults. Loaded strictly from YAML (worlds/README.md).
//
// World frame: the door frame of DESIGN.md. Origin on the floor at the centre
// of the doorway, on the wall face the chair approaches; x through the door,
// y to the left, z up. The wall occupies 0 <= x <= wall.thickness_m.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace copilot {
class ParamReader;
}

namespace copilot::worlds {

enum class Material { kMatte, kDark, kSpecular, kGlass };
enum class Layout {
  kDoorway,     // a wall with a doorway (a positive, or an impassable gap when narrow)
  kCabinetGap,  // two file cabinets with a gap between them, no wall
  kTable,       // a table whose top spans open floor, no wall
  kCorridor,    // an open corridor ahead, no door
};
enum class DoorType { kNone, kHinged, kDouble, kSliding };
enum class HingeSide { kLeft, kRight };  // as seen by the approaching chair
enum class Swing { kIn, kOut };          // in: away from the approaching chair; out: towards it
enum class Beyond { kOpen, kRoom, kCorridor, kObstruction };
enum class ClutterKind { kBox, kFileCabinet, kTable, kChair, kBin };
enum class UserProfile { kJoystick, kHeadArray, kOverride };
enum class GlassReturns { kBehind, kNone };  // structured light through glass: what lies behind, or nothing

const char* name(Material m);
const char* name(Layout l);
const char* name(DoorType d);
const char* name(Beyond b);
const char* name(ClutterKind c);
const char* name(UserProfile u);

struct Wall {
  double thickness_m{0.15};  // approach face to far face
  double length_m{8.0};      // total, centred on the doorway
  double height_m{2.4};
  Material material{Material::kMatte};
};

struct Doorway {
  double width_m{0.91};           // between the door stops: the frame's opening
  double header_height_m{2.03};   // underside of the head jamb
  double frame_width_m{0.06};     // casing face width on each side of the opening
  double frame_protrusion_m{0.015};  // casing proud of each wall face
  double stop_depth_m{0.012};     // door stop: how far it stands into the opening on each side
  double stop_thickness_m{0.04};  // door stop extent along x
  Material material{Material::kMatte};
};

struct Door {
  DoorType type{DoorType::kNone};
  HingeSide hinge{HingeSide::kLeft};
  Swing swing{Swing::kIn};
  double open_angle_deg{90.0};      // hinged/double: 0 closed .. 180 flat against the wall
  double open_fraction{1.0};        // sliding: 0 closed .. 1 fully open
  double leaf_thickness_m{0.045};
  bool glass_leaf{false};
  double sidelight_width_m{0.0};    // a fixed glazed panel beside the opening (hinge side), 0 for none
  bool glass_sidelight{true};
  Material material{Material::kMatte};
};

struct BeyondSpace {
  Beyond type{Beyond::kRoom};
  double depth_m{4.0};            // room: back wall distance past the far face; corridor: its width
  double width_m{5.0};            // room: side-wall separation
  Eigen::Vector2d obstruction_xy_m{0.6, 0.0};  // obstruction box centre (world), past the wall
  Eigen::Vector3d obstruction_size_m{0.6, 1.2, 1.0};
  Material material{Material::kMatte};
};

struct Clutter {
  ClutterKind kind{ClutterKind::kBox};
  Eigen::Vector3d pose{0, 0, 0};        // x_m, y_m, yaw_deg (world)
  Eigen::Vector3d size_m{0, 0, 0};      // footprint x, y and height; zeros take the preset's size
  Material material{Material::kMatte};
};

struct Pedestrian {
  double radius_m{0.25};
  double height_m{1.75};
  double speed_mps{1.2};
  double start_time_s{0.0};
  std::vector<Eigen::Vector2d> path_m;  // waypoints (world), walked once, then the pedestrian stands
};

struct ChairStart {
  double x_m{-2.5};     // world frame: negative is in front of the wall
  double y_m{0.0};
  double yaw_deg{0.0};  // 0 faces through the door (+x)
};

struct UserParams {
  UserProfile profile{UserProfile::kJoystick};
  double reaction_time_s{0.6};        // from the door icon to the button press
  double heading_noise_deg{5.0};      // standard deviation of the heading the user steers for
  double hesitation_probability{0.1}; // chance per second of letting go of the joystick briefly
  double override_after_s{-1.0};      // override profile: seconds into traversal to grab the joystick; < 0 never
};

struct CanFaultParams {
  double latency_s{0.0};
  double jitter_s{0.0};
  double drop_probability{0.0};
  double corrupt_probability{0.0};
};

struct FaultParams {
  double depth_drop_probability{0.0};  // chance a depth frame is lost
  double depth_latency_s{0.0};         // age of a depth frame when delivered
  CanFaultParams can;
  double encoder_noise_ticks{0.0};     // standard deviation added to each ENCODERS reading
  double wheel_slip{0.0};              // fraction of wheel rotation lost to slip, 0..1
};

struct Scenario {
  std::string name;
  std::uint64_t seed{0};
  Layout layout{Layout::kDoorway};
  double time_limit_s{60.0};
  Wall wall;
  Doorway doorway;
  Door door;
  BeyondSpace beyond;
  GlassReturns glass_returns{GlassReturns::kBehind};
  double gap_m{0.7};         // cabinet_gap: between the cabinets; corridor: corridor width; table: span between legs
  std::vector<Clutter> clutter;
  std::vector<Pedestrian> pedestrians;
  ChairStart chair;
  UserParams user;
  FaultParams faults;

  // The narrowest free width a chair can pass through, with the door leaf
  // where the scenario puts it (ADA "clear width"); for layouts without a
  // doorway, the gap between the obstacles (0 for a table: not passable).
  double clear_width_m() const;
  // True if the layout has a wall with a doorway (so "past the far face" means something).
  bool has_wall() const { return layout == Layout::kDoorway; }
};

void load(ParamReader& r, Scenario& s);

// Loads a scenario file; throws ParamError naming file, line and key.
Scenario load_scenario(const std::string& path);
// Parses scenario text; `name` stands for the file in errors.
Scenario parse_scenario(const std::string& text, const std::string& name);
// Writes a scenario as YAML that parse_scenario reads back to the same values
// (numbers with fixed precision, so the bytes depend only on the values).
std::string to_yaml(const Scenario& s);

}  // namespace copilot::worlds
