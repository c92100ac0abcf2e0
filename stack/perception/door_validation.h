#pragma once
// VALIDATE-DOORS (CoPilot §4.3.3, Algorithm 1): boundary pairs whose width is
// an ADA clear width (0.82-1.62 m), whose normal is within +-45 deg of the
// chair's heading, and beyond whose sill the whole footprint has free space
// (by ray tracing I_D through the opening); the nearest one is the door.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "stack/perception/occupancy_histogram.h"

namespace copilot {

class ParamReader;

struct DoorValidationParams {
  double min_width_m{0.82};          // ADA minimum clear width
  double max_width_m{1.62};          // ADA maximum
  double max_yaw_rad{0.785398};      // door normal vs chair heading (45 deg)
  double free_depth_m{0.99};         // free space needed past the sill: one chair length
  double min_free_fraction{0.9};     // of the opening's columns (noise leaves holes)
  double floor_height_m{0.10};       // the obstacle band for the ray trace ...
  double ceiling_height_m{1.90};     // ... from floor to header
  double min_obstacle_height_m{0.15};  // what blocks: this much height within ...
  double obstacle_depth_m{0.10};       // ... this depth (flying pixels are scattered and do not)
  // A thin structure across the opening (a table top): in-band returns inside the free
  // space in this share of the opening's middle columns (the edges have flying pixels).
  double thin_obstacle_fraction{0.3};
  double corridor_margin_m{0.03};      // a ray stopped this close beside a jamb's line (a reveal) neither frees nor blocks
  double edge_margin_fraction{0.15};   // of the opening's columns on each side left out of that test
  double thin_obstacle_lead_m{0.15};   // ... counted from this far in front of the sill line (a table's top
                                       // overhangs its legs; a door's opening has nothing there below the header)
  double max_wall_angle_rad{0.61};     // the wall beside a jamb vs the door line (35 deg): else no wall
  // A jamb within this of a sensor's minimum range (along its axis), with no return farther than
  // it by unseen_edge_step_m in the unseen_edge_columns just inside it, marks where a surface
  // came under that range, not an edge.
  double unseen_edge_margin_m{0.08};
  int unseen_edge_columns{3};
  double unseen_edge_step_m{0.05};
  // The two sensors' views meet some way ahead of the chair. A jamb is where a sensor's view
  // begins, not an edge, where the point view_edge_inside_m inside the opening from it (along the
  // door line) is in no sensor's view at any height (0.3 ... 1.5 m) and the point as far outside
  // it, on the wall, is: the wall may run on unseen. 0: no test.
  double view_edge_inside_m{0.05};
  // A jamb is a wall's edge, taller than the view; furniture in front of a wall (a chair, a file
  // cabinet) ends at its top, and the wall behind shows above it. A jamb is low where, in most of
  // the low_jamb_columns beside the opening, the highest pixel within low_jamb_depth_m of the jamb's
  // depth is under low_jamb_max_height_m and at least low_jamb_rows above it show something
  // low_jamb_behind_m or more behind. (Nothing seen above, as out of range, is no evidence.) The
  // low_jamb_skip_columns next to the opening are left out: there one sensor sees past a leaf's
  // hinge through the opening, where the other sees the leaf.
  int low_jamb_skip_columns{3};
  int low_jamb_columns{5};
  double low_jamb_depth_m{0.15};
  double low_jamb_behind_m{0.30};
  int low_jamb_rows{4};
  double low_jamb_max_height_m{1.6};
  // A wall beside a jamb that ends within the wall run, with what lies past the door line seen
  // through the wall_end_columns just past its end (wall_end_rows pixels at least
  // wall_end_past_m beyond where each column's ray crosses the line, in most of the columns that
  // show anything), is the near end of a corridor's side wall, not a door wall.
  int wall_end_columns{6};
  int wall_end_rows{4};
  double wall_end_past_m{0.30};
  // A wall receding from the chair fades out past the sensors' range, its top and bottom first: a
  // jamb fade_min_depth_m or more off, on a wall that comes nearer outward, whose column shows under
  // fade_height_fraction of the most height of the fade_columns outward, with nothing seen
  // fade_past_m or more past it in the unseen_edge_columns inside it, is where the wall went out of
  // range. 0 columns: no test.
  double fade_min_depth_m{3.0};
  int fade_columns{6};
  double fade_height_fraction{0.6};
  double fade_past_m{0.3};
  int edge_columns{24};                // a jamb this close to I_D's edge with no wall seen beside it is cut off by
                                       // the view: then a leaf swung out (towards the chair) at the other jamb shows a door
};
void load(ParamReader& r, DoorValidationParams& p);

// A validated door, in the vehicle frame.
struct DoorDetection {
  Eigen::Vector2d centre_m{Eigen::Vector2d::Zero()};  // middle of the opening at the jambs
  Eigen::Vector2d normal{Eigen::Vector2d::UnitX()};   // through the door, away from the chair
  double width_m{0.0};
  double yaw_rad{0.0};                                // of the normal, vehicle frame
  Eigen::Vector2d left_m{Eigen::Vector2d::Zero()};
  Eigen::Vector2d right_m{Eigen::Vector2d::Zero()};
};

// Why a gap was not a door, for diagnostics and tests.
// kUnseenEdge: a jamb where a surface came under a sensor's minimum range, not an edge.
// kLowJamb: a jamb that ends below the view with a wall seen behind above it (furniture).
// kViewEdge: a jamb where a sensor's view begins, with nothing seen inside it.
// kFadedWall: a jamb where a wall receding from the chair went out of the sensors' range.
enum class DoorRejection { kNone, kTooNarrow, kTooWide, kYaw, kBlocked, kNoWall, kUnseenEdge, kLowJamb, kViewEdge, kFadedWall };

struct DoorCandidate {
  DoorDetection door;
  DoorRejection rejection{DoorRejection::kNone};
};

// Validates every gap; candidates come back in the order of `gaps`. Whatever stops
// a ray inside the passage, within free_depth_m past the sill, narrows the opening
// from its nearer jamb, and the narrowed opening is validated again: a leaf open
// short of square leans over the opening past the sill, and a leaf swung towards
// the chair at a grazing angle stops the rays, though too few of its returns made
// a boundary. A gap blocked only there is valid if the narrowed one is; a valid
// gap takes the narrowed one's width, centre and verdict.
std::vector<DoorCandidate> validate_doors(const std::vector<DoorwayGap>& gaps, const FusedDepth& depth,
                                          const DoorValidationParams& params, double floor_z_F);

// The nearest valid door, if any.
std::optional<DoorDetection> nearest_door(const std::vector<DoorCandidate>& candidates);

}  // namespace copilot
