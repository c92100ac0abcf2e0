#pragma once
// Frame tags for the named transforms of DESIGN.md ("Frames and units").
//
// A transform type carries the frame it maps to and the frame it maps from:
// Transform3<frame::Vehicle, frame::Sensor> is T_vehicle_sensor and maps
// sensor-optical coordinates to vehicle coordinates. Composition only compiles
// when the inner frames agree: T_a_b * T_b_c -> T_a_c.

namespace copilot::frame {

struct World {    // fixed simulation/world frame (ground truth); z up
  static constexpr const char* kName = "world";
};
struct Odom {     // odometry frame: where the chair started, drifts with encoders
  static constexpr const char* kName = "odom";
};
struct Vehicle {  // x forward, y left, z up; origin on the ground midway between drive wheels
  static constexpr const char* kName = "vehicle";
};
struct Sensor {   // one depth sensor's optical frame: z forward, x right, y down
  static constexpr const char* kName = "sensor";
};
struct Fused {    // F of CoPilot §4.2: vehicle orientation, origin between the two sensors
  static constexpr const char* kName = "fused";
};
struct Door {     // door frame: origin at the centre of the sill, x along the door normal (through), z up
  static constexpr const char* kName = "door";
};

}  // namespace copilot::frame
