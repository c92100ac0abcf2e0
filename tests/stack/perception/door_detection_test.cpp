// Warp & fuse, the occupancy histogram and VALIDATE-DOORS on simulated frames
// from both chair sensors (the simulator is the test's fixture; the stack code
// under test does not know it).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "sim/calibration_rig.h"
#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "stack/perception/depth_lut.h"
#include "stack/perception/door_validation.h"
#include "stack/perception/occupancy_histogram.h"
#include "stack/perception/warp_fuse.h"
#include "worlds/generator.h"
#include "worlds/world_geometry.h"
#include "tests/support/sim_fixtures.h"

namespace copilot {
namespace {

const ChairModel& chair() { return copilot::testing::test_chair(); }

struct Seen {
  FusedDepth fused;
  std::vector<ColumnBoundary> columns;
  std::vector<DoorCandidate> candidates;
  std::optional<DoorDetection> door;
  Transform2<frame::World, frame::Vehicle> T_world_vehicle;
};

// The candidates' rejections and widths, for failure messages.
std::string why(const Seen& seen) {
  std::string out;
  for (const auto& c : seen.candidates) {
    out += " [" + std::to_string(static_cast<int>(c.rejection)) + ": " + std::to_string(c.door.width_m) + " m at (" +
           std::to_string(c.door.centre_m.x()) + ", " + std::to_string(c.door.centre_m.y()) + ")]";
  }
  return out;
}

// calibrated: depth through the chair's intrinsic LUTs, as eval-detection and the closed loop see it.
Seen look(const worlds::Scenario& s, const char* preset = "carmine-1.09", std::uint64_t frame = 0,
          const DoorValidationParams& vp = {}, const HistogramParams& hp = {}, bool calibrated = false) {
  const Transform3<frame::World, frame::Vehicle> T = testing::start_pose(s);
  const std::vector<DepthImage> frames = testing::render_sensors(s, T, preset, frame);
  std::vector<const DepthImage*> ptrs;
  for (const auto& f : frames) ptrs.push_back(&f);
  Seen seen;
  WarpFuse fuse(chair().sensors);
  static const std::vector<std::optional<DepthLut>> luts =
      sim::calibrate_simulated_chair(chair(), sim::structured_light_preset("carmine-1.09"));
  for (std::size_t k = 0; calibrated && k < luts.size(); ++k) {
    if (luts[k]) fuse.set_lut(k, &*luts[k]);
  }
  fuse.fuse(ptrs, seen.fused);
  const double floor_z = -seen.fused.origin_vehicle_m.z();
  occupancy_histogram(seen.fused, hp, floor_z, seen.columns);
  seen.candidates = validate_doors(find_gaps(seen.columns, hp), seen.fused, vp, floor_z);
  seen.door = nearest_door(seen.candidates);
  seen.T_world_vehicle = T.planar();
  return seen;
}

// A door was found in `seen` of scenario s, at the clear opening's width and lateral centre (within
// tol_m); its centre is returned (world frame).
Eigen::Vector2d expect_found_at_clear_opening(const Seen& seen, const worlds::Scenario& s, double tol_m,
                                              const std::string& label) {
  const AxisBox2 clear = worlds::build_world(s).clear_opening.bounds();
  EXPECT_TRUE(seen.door.has_value()) << label << ":" << why(seen);
  if (!seen.door) return Eigen::Vector2d::Constant(1e9);
  EXPECT_NEAR(seen.door->width_m, clear.size_m().y(), tol_m) << label;
  const Eigen::Vector2d centre = seen.T_world_vehicle * seen.door->centre_m;
  EXPECT_NEAR(centre.y(), 0.5 * (clear.min_m.y() + clear.max_m.y()), tol_m) << label;
  return centre;
}

// The door found from the scenario's start pose, at the clear opening's width and centre (5 cm).
void expect_clear_opening(const worlds::Scenario& s, const std::string& label) {
  EXPECT_NEAR(expect_found_at_clear_opening(look(s), s, 0.05, label).x(), 0.0, 0.05) << label;
}

worlds::Scenario doorway(double width_m, double x, double y, double yaw_deg) {
  worlds::Scenario s;
  s.seed = 3;
  s.layout = worlds::Layout::kDoorway;
  s.doorway.width_m = width_m;
  s.beyond.type = worlds::Beyond::kRoom;
  s.chair = {x, y, yaw_deg};
  return s;
}

TEST(WarpFuse, AVerticalEdgeIsAVerticalColumn) {
  worlds::Scenario s;
  s.layout = worlds::Layout::kCorridor;
  s.gap_m = 20.0;
  s.chair = {0.0, 0.0, 0.0};
  s.clutter.push_back({worlds::ClutterKind::kBox, {2.0, 0.3, 0.0}, {0.2, 0.2, 2.0}, worlds::Material::kMatte});
  const Seen seen = look(s, "ideal");
  // The pole's left edge: in every row where it is seen, the first column at ~1.9 m from the
  // vehicle origin, 1.6 m from F's (0.3 m ahead of it, between the sensors).
  std::vector<int> edge;
  for (int v = 0; v < seen.fused.height; ++v) {
    const double h = seen.fused.z_at(v, 1.6) + seen.fused.origin_vehicle_m.z();
    if (h < 0.3 || h > 1.9) continue;  // the pole, not the floor 1.6 m ahead
    for (int u = 0; u < seen.fused.width; ++u) {
      const float x = seen.fused.at(u, v);
      if (x > 1.55f && x < 1.65f) {
        edge.push_back(u);
        break;
      }
    }
  }
  ASSERT_GT(edge.size(), 80u);
  const auto [lo, hi] = std::minmax_element(edge.begin(), edge.end());
  EXPECT_LE(*hi - *lo, 1) << "the edge wanders over columns " << *lo << ".." << *hi;
  // And it is where the geometry says: y = 0.4 m (the box's left face) at x = 1.9 m.
  const double expected = seen.fused.column_of(1.9 - seen.fused.origin_vehicle_m.x(), 0.4);
  EXPECT_NEAR(*lo, expected, 1.5);
}

TEST(WarpFuse, AppliesEachSensorsLutAsItFuses) {
  // Fusing raw frames with the LUTs set must give what fusing frames corrected
  // whole by DepthLut::correct gives (that rounds to whole millimetres: 1 mm).
  const worlds::Scenario s = doorway(0.9, -2.0, 0.2, 5.0);
  const std::vector<DepthImage> raw = testing::render_sensors(s, testing::start_pose(s), "carmine-1.09", 0);
  std::vector<DepthLut> luts;
  std::vector<DepthImage> corrected = raw;
  for (std::size_t k = 0; k < raw.size(); ++k) {
    DepthLut lut;
    lut.serial = "test" + std::to_string(k);
    lut.width = raw[k].width;
    lut.height = raw[k].height;
    const auto n = raw[k].mm.size();
    for (std::size_t i = 0; i < n; ++i) {  // a different quadratic per pixel and sensor, K = 0.95 ... 1.07
      const float t = static_cast<float>((i * 7 + k * 131) % 1013) / 1013.0f - 0.5f;
      lut.a.push_back(0.01f * t);
      lut.b.push_back(-0.02f * t);
      lut.c.push_back(1.0f + 0.1f * t + 0.01f * static_cast<float>(k));
    }
    lut.correct(corrected[k]);
    luts.push_back(std::move(lut));
  }
  const auto fused = [](const std::vector<DepthImage>& frames, const std::vector<DepthLut>* with) {
    WarpFuse fuse(chair().sensors);
    if (with) {
      for (std::size_t k = 0; k < with->size(); ++k) fuse.set_lut(k, &(*with)[k]);
    }
    std::vector<const DepthImage*> ptrs;
    for (const auto& f : frames) ptrs.push_back(&f);
    FusedDepth out;
    fuse.fuse(ptrs, out);
    return out;
  };
  const FusedDepth a = fused(raw, &luts);
  const FusedDepth b = fused(corrected, nullptr);
  const FusedDepth plain = fused(raw, nullptr);
  ASSERT_EQ(a.x_m.size(), b.x_m.size());
  std::size_t seen = 0, same = 0, moved = 0;
  for (std::size_t i = 0; i < a.x_m.size(); ++i) {
    if (b.x_m[i] == 0.0f) continue;
    ++seen;
    // A point corrected by up to 0.5 mm more or less may land in the next cell: compare where both have one.
    if (a.x_m[i] != 0.0f && std::abs(a.x_m[i] - b.x_m[i]) < 0.002f) ++same;
    if (plain.x_m[i] != 0.0f && std::abs(plain.x_m[i] - b.x_m[i]) > 0.01f) ++moved;
  }
  ASSERT_GT(seen, 20000u);
  EXPECT_GT(static_cast<double>(same), 0.97 * static_cast<double>(seen));
  EXPECT_GT(static_cast<double>(moved), 0.3 * static_cast<double>(seen)) << "the LUT should have changed the image";

  // A LUT of another size, or for a sensor that is not there, is refused by name.
  WarpFuse fuse(chair().sensors);
  DepthLut small = luts[0];
  small.width = 320;
  EXPECT_THROW(fuse.set_lut(0, &small), std::invalid_argument);
  EXPECT_THROW(fuse.set_lut(chair().sensors.size(), &luts[0]), std::invalid_argument);
  EXPECT_NO_THROW(fuse.set_lut(0, nullptr));
}

TEST(DoorDetection, AnOpeningWithADepthStepOnOneSideOnly) {
  // Generated doors (paper seeds 11 and 12, from their start poses) whose opening shows a depth
  // step at one jamb only: at the other the boundaries recede smoothly, along a leaf or a reveal
  // seen at an angle. find_gaps missed them until it also walked across from the stepped jamb.
  for (const auto& [seed, index] : {std::pair<std::uint64_t, int>{11, 86}, std::pair<std::uint64_t, int>{12, 82}}) {
    const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, seed, index);
    expect_clear_opening(s, s.name + " of seed " + std::to_string(seed));
  }
}

TEST(DoorDetection, ALeafBesideTheOpeningSeenFromTheSideIsNoDoorLine) {
  // paper_00251 of the 1,000-door run (seed 1), where its user waited, 1.5 m out and 26 deg off
  // the door normal: the leaf swung towards the chair at the right jamb shows a long face beside
  // the opening, 58 deg from facing the chair. The door-line fit took it for the wall (it has more
  // boundaries than the wall beside the left jamb) and put both jambs on it: "narrow 0.02 m", so
  // the door was never offered. A door line now faces the chair within 50 deg.
  worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 1, 251);
  s.chair.x_m = -1.5275;
  s.chair.y_m = 0.60744;
  s.chair.yaw_deg = -26.4;
  expect_clear_opening(s, s.name);
}

// A generated door of the 1,000-door run (paper, seed 1) seen from where its user waited.
worlds::Scenario waiting_at(int index, double x, double y, double yaw_deg) {
  worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 1, index);
  s.chair = {x, y, yaw_deg};
  return s;
}

TEST(DoorDetection, AnOpeningMayEndPastWhatIsSeenThroughItBesideALeafSwungIn) {
  // Two doors never offered in the 1,000-door run, each with its leaf swung into a short room (the
  // far wall 1.8-2.2 m past the door line). Walking across the opening from the leaf's end, the first
  // boundary a step nearer than the last return is the far wall (after a stretch of no return past
  // the leaf), and it lies within a door's depth of the leaf's end, so the opening ended there:
  // "narrow 0.23 m". It may now also end at the next column that steps near again: the jamb.
  expect_clear_opening(waiting_at(974, -1.51469, -0.29619, 2.18), "paper_00974");
  expect_clear_opening(waiting_at(241, -1.52727, -0.51137, 24.63), "paper_00241");
}

TEST(DoorDetection, WithoutTheWallBesideOneJambTheDoorLineRunsThroughItsHinge) {
  // Two more never offered, 1.5 m out and 24-30 deg off: a leaf swung towards the chair at one jamb
  // hides the wall beside it, and its face (48 deg from facing the chair) has more boundaries than
  // the wall beside the other jamb. The fit took the leaf's line and moved the other jamb 0.8 m
  // onto it. Lacking a line through the wall on both sides, the door line is now the one-sided
  // line that the other side's edge lies nearer: the wall, which meets the leaf at its hinge.
  expect_clear_opening(waiting_at(254, -1.52710, 0.58190, -24.12), "paper_00254");
  expect_clear_opening(waiting_at(900, -1.51944, -0.77887, 29.77), "paper_00900");
}

TEST(DoorDetection, ACorridorMouthSeenAtAnAngleIsNoDoor) {
  // Two corridors offered as doors in eval-detection (the negatives of seeds 13 and 11, at the
  // 0.45 and 0.7 approach poses), 1.2-1.3 m out. In the first, one "jamb" is the near end of the
  // right side wall, and the end face, seen from in front, runs along the slanted line to a point
  // on the left wall: past it the columns look far beyond the line. In the second, the left "jamb"
  // sits about 0.28 m off the left wall, which is seen edge-on: three scattered boundaries within the
  // wall run, whose chord from the jamb happened to point along the line.
  worlds::Scenario mouth = worlds::generate_scenario(worlds::Profile::kNegatives, 13, 29);
  ASSERT_EQ(mouth.layout, worlds::Layout::kCorridor);
  mouth.chair = {0.45 * -2.646, 0.45 * -0.063, 0.45 * -11.3};
  const Seen end_face = look(mouth, "carmine-1.09", 2);
  EXPECT_FALSE(end_face.door.has_value()) << why(end_face);
  worlds::Scenario edge_on = worlds::generate_scenario(worlds::Profile::kNegatives, 11, 34);
  ASSERT_EQ(edge_on.layout, worlds::Layout::kCorridor);
  edge_on.chair = {0.7 * -1.77, 0.7 * 0.468, 0.7 * 18.3};
  const Seen grazing = look(edge_on, "carmine-1.09", 1);
  EXPECT_FALSE(grazing.door.has_value()) << why(grazing);
}

TEST(DoorDetection, ACabinetGapWhoseFaceEndsBesideAJambIsNoDoor) {
  // A 0.77 m gap between two file cabinets (seed 13's negatives_00058 at its 0.45 pose, 1 m out),
  // one jamb placed 12 cm out on a cabinet's face: measured 0.89 m and offered before. Beside
  // that jamb the boundaries end within the wall run, and the columns past them see beyond the
  // door line: the wall-end rule refuses it (it is offered with that rule off).
  worlds::Scenario cabinets = worlds::generate_scenario(worlds::Profile::kNegatives, 13, 58);
  ASSERT_EQ(cabinets.layout, worlds::Layout::kCabinetGap);
  cabinets.chair = {0.45 * -2.048, 0.45 * 0.997, 0.45 * -12.1};
  const Seen gap = look(cabinets, "carmine-1.09", 2);
  EXPECT_FALSE(gap.door.has_value()) << why(gap);
}

TEST(DoorDetection, AWallThatStartsAtTheEdgeOfASensorsViewIsNoJamb) {
  // negatives_00231 of seed 21 at its 0.45 approach pose, 0.85 m out: a 0.81 m doorway (0.77 m
  // clear) whose right jamb lies in the band between the two sensors' views. The wall beside it
  // starts in I_D where the right sensor's view begins, 0.24 m to the right of the jamb, and the
  // gap measured 1.01 m: offered. The opening just inside that "jamb" is in neither sensor's view.
  // Mirrored, the left jamb is the one in the band.
  worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kNegatives, 21, 231);
  ASSERT_EQ(s.layout, worlds::Layout::kDoorway);
  ASSERT_LT(s.clear_width_m(), 0.8);
  s.chair = {0.45 * s.chair.x_m, 0.45 * s.chair.y_m, 0.45 * s.chair.yaw_deg};
  DoorValidationParams off;
  off.view_edge_inside_m = 0.0;
  for (const auto& [scene, label] : {std::pair{s, "as generated"}, std::pair{testing::mirrored(s), "mirrored"}}) {
    const Seen without = look(scene, "carmine-1.09", 2, off);
    ASSERT_TRUE(without.door.has_value()) << label << ": the case no longer arises:" << why(without);
    EXPECT_GT(without.door->width_m, 0.95) << label;
    const Seen seen = look(scene, "carmine-1.09", 2);
    EXPECT_FALSE(seen.door.has_value()) << label << ":" << why(seen);
    // The gap refused for the view's edge is the one offered without the rule.
    EXPECT_TRUE(std::any_of(seen.candidates.begin(), seen.candidates.end(), [&](const DoorCandidate& c) {
      return c.rejection == DoorRejection::kViewEdge && std::abs(c.door.width_m - without.door->width_m) < 0.02;
    })) << label << ":" << why(seen);
  }
}

// The scenario with its chair moved a share of the way from the door (eval-detection's poses 1.0, 0.7, 0.45).
worlds::Scenario approached(worlds::Scenario s, double share) {
  s.chair = {share * s.chair.x_m, share * s.chair.y_m, share * s.chair.yaw_deg};
  return s;
}

TEST(DoorDetection, ALeafSeenAlongItsLengthIsASurfaceThoughItsReturnsAreFew) {
  // paper_00004 of seed 11 from 1.3 m out (6 deg off), through the chair's LUTs, the pose
  // eval-detection missed: a leaf swung towards the chair along the right of the view, at a grazing
  // angle, returns 10-25 % of each column's pixels, too little height for a boundary in any column,
  // so the opening ran on to a sliver beside the jamb ("narrow"). Every one of a column's returns lies
  // at the leaf's depth (flying pixels scatter), and a run of such columns is now a boundary.
  const worlds::Scenario s = approached(worlds::generate_scenario(worlds::Profile::kPaper, 11, 4), 0.7);
  const AxisBox2 clear = worlds::build_world(s).clear_opening.bounds();
  HistogramParams dense_only;
  dense_only.sparse_surface.min_returns = 0;
  EXPECT_FALSE(look(s, "carmine-1.09", 1, {}, dense_only, true).door.has_value()) << "the case no longer arises";
  const Seen seen = look(s, "carmine-1.09", 1, {}, {}, true);
  ASSERT_TRUE(seen.door.has_value()) << why(seen);
  EXPECT_NEAR(seen.door->width_m, clear.size_m().y(), 0.03);
  const Eigen::Vector2d centre = seen.T_world_vehicle * seen.door->centre_m;
  EXPECT_NEAR(centre.y(), 0.5 * (clear.min_m.y() + clear.max_m.y()), 0.03);
  EXPECT_TRUE(std::any_of(seen.columns.begin(), seen.columns.end(), [](const ColumnBoundary& c) { return c.sparse; }));
}

TEST(DoorDetection, ASideWallSeenAtAGrazingAngleIsNoDoorWall) {
  // Two corridor mouths of the negatives, no door in either, through the chair's LUTs at the
  // 0.45 approach pose. negatives_00081 of seed 21 (0.9 m out): without sparse boundaries the
  // side walls' grazing returns stop short, and a slanted "door" between a point on each was
  // offered; with them the side wall runs on, a wall ending where the columns past it see beyond
  // the line, no door's. negatives_00114 of seed 13 (0.8 m out): a side wall seen along its length
  // is a run of sparse boundaries, and a slanted "door" from its far end took it for the door's
  // wall; a sparse boundary is a leaf at a grazing angle, never a door's wall (it counts for
  // neither the wall beside a jamb nor the door line).
  const worlds::Scenario mouth81 = approached(worlds::generate_scenario(worlds::Profile::kNegatives, 21, 81), 0.45);
  const worlds::Scenario mouth114 = approached(worlds::generate_scenario(worlds::Profile::kNegatives, 13, 114), 0.45);
  ASSERT_EQ(mouth81.layout, worlds::Layout::kCorridor);
  ASSERT_EQ(mouth114.layout, worlds::Layout::kCorridor);
  HistogramParams dense_only;
  dense_only.sparse_surface.min_returns = 0;
  EXPECT_TRUE(look(mouth81, "carmine-1.09", 2, {}, dense_only, true).door.has_value()) << "the case no longer arises";
  for (const auto& [scene, label] : {std::pair{mouth81, "negatives_00081"}, std::pair{mouth114, "negatives_00114"}}) {
    const Seen seen = look(scene, "carmine-1.09", 2, {}, {}, true);
    EXPECT_FALSE(seen.door.has_value()) << label << ":" << why(seen);
    EXPECT_TRUE(std::any_of(seen.columns.begin(), seen.columns.end(), [](const ColumnBoundary& c) { return c.sparse; }))
        << label << ": no sparse boundary";
  }
}

TEST(DoorDetection, ALineThroughBothRevealsAcrossTheOpeningIsNoDoorLine) {
  // negatives_00174 of seed 71: a 0.79 m doorway, no door, seen from 0.85 m out through the chair's
  // LUTs. The wall beside the left jamb is out of view; its reveal fills the image's edge, and the
  // right reveal shows through the opening. A line from the left reveal's far end to the right
  // jamb's front corner had inliers on both reveals, with nothing seen between them but the room
  // past the sensor's range, and counted as one run along it: the door line of a "door" between
  // the back of one jamb and the front of the other, 0.83 m across. A run now ends where two of
  // its inliers lie farther apart than max_run_gap_m.
  const worlds::Scenario s = approached(worlds::generate_scenario(worlds::Profile::kNegatives, 71, 174), 0.45);
  ASSERT_LT(s.clear_width_m(), worlds::kAdaMinWidth_m);
  HistogramParams bridging;
  bridging.door_line.max_run_gap_m = 1e9;
  const Seen bridged = look(s, "carmine-1.09", 2, {}, bridging, true);
  ASSERT_TRUE(bridged.door.has_value()) << "the case no longer arises";
  EXPECT_GT(bridged.door->width_m, worlds::kAdaMinWidth_m);
  const Seen seen = look(s, "carmine-1.09", 2, {}, {}, true);
  EXPECT_FALSE(seen.door.has_value()) << why(seen);
  // The opening is still found, between the jambs' front corners, and is too narrow.
  EXPECT_TRUE(std::any_of(seen.candidates.begin(), seen.candidates.end(), [&](const DoorCandidate& c) {
    return c.rejection == DoorRejection::kTooNarrow && std::abs(c.door.width_m - s.clear_width_m()) < 0.02;
  })) << why(seen);
}

TEST(DoorDetection, ALeafSwungInSeenFromTheSideDoesNotRunTheOpeningOnAlongTheWall) {
  // paper_00188 of seed 81 from its start, 2.93 m out and 22 deg off, through the chair's LUTs: the
  // leaf, hinged right and swung in to 92 deg, is seen from the left along its face, receding from
  // 3.8 to 2.9 m in steps of 5 cm, none a jamb's. The first pass's walk across the opening ran on
  // past it along the wall to a cabinet: 1.82 m, "wide". That jamb was then never tried from again,
  // as if it had found its door; a first-pass opening wider than a door's (1.8 m) no longer counts,
  // and the second pass ends the opening on the leaf.
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 81, 188);
  const Seen seen = look(s, "carmine-1.09", 0, {}, {}, true);
  EXPECT_NEAR(expect_found_at_clear_opening(seen, s, 0.03, s.name).x(), 0.0, 0.05);
  EXPECT_TRUE(std::any_of(seen.candidates.begin(), seen.candidates.end(),
                          [](const DoorCandidate& c) { return c.rejection == DoorRejection::kTooWide; }))
      << "the wide opening along the wall is still found (and rejected): " << why(seen);
}

TEST(DoorDetection, ALookPastTheJambsEdgeDoesNotHideTheWallBesideIt) {
  // paper_00543 of seed 81 from 2.1 m out, 2 deg off, through the chair's LUTs: its leaf, hinged
  // right and swung out past square, hides the wall beside the right jamb; beside the left one, the
  // jamb's reveal is one column and the next shows the room past its edge, then the wall. Measuring
  // the wall's run beside the jamb, the walk ended at that look ("no wall" on either side); it
  // starts past the jamb's own column, and a first look there is skipped. (The right jamb is placed
  // on the leaf at its hinge, 17 cm in front of the wall: the door's centre lies 8 cm short of it.)
  const worlds::Scenario s = approached(worlds::generate_scenario(worlds::Profile::kPaper, 81, 543), 0.7);
  expect_found_at_clear_opening(look(s, "carmine-1.09", 1, {}, {}, true), s, 0.03, s.name);
}

TEST(DoorDetection, AWallFadingOutOfRangeIsNoJamb) {
  // paper_00705 of seed 13 from its start, 3.1 m out and 43 deg off, through the chair's LUTs: the
  // door wall, seen obliquely, recedes to 4.3 m on the right of the view, its columns returning
  // less and less of its height (1.8 m, then 0.7 m) as it passes the sensors' range, then nothing;
  // a file cabinet stands further right, 0.6 m in front of it. Between the wall's last column and
  // the cabinet's face lay a 0.82 m "door" 4 m ahead, which the simulated user took (the closed
  // loop's wrong_opening). Where a wall fades out like that is no jamb.
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 13, 705);
  const auto far_door = [](const Seen& seen) { return seen.door.has_value() && seen.door->centre_m.norm() > 3.5; };
  DoorValidationParams no_fade;
  no_fade.fade_columns = 0;
  ASSERT_TRUE(far_door(look(s, "carmine-1.09", 0, no_fade, {}, true))) << "the case no longer arises";
  const Seen seen = look(s, "carmine-1.09", 0, {}, {}, true);
  EXPECT_FALSE(far_door(seen)) << why(seen);
  EXPECT_TRUE(std::any_of(seen.candidates.begin(), seen.candidates.end(),
                          [](const DoorCandidate& c) { return c.rejection == DoorRejection::kFadedWall; }))
      << why(seen);
}

TEST(DoorDetection, ALeafSwungInPastSquareDoesNotWidenTheOpening) {
  // Never offered either: a 1.54 m door whose leaf, swung into the room at 104 deg, is seen from
  // 1.5 m out and 20 deg off; the wall beside it is out of view. The jamb was the leaf's end moved
  // onto the wall line, and past square the end overhangs the hinge (by 0.36 m): 1.82 m, "wide".
  // The jamb is now the boundary on that side nearest the other jamb along the line, the hinge's.
  const worlds::Scenario s = waiting_at(778, -1.53019, -0.76823, 20.39);
  const Seen seen = look(s);
  ASSERT_TRUE(seen.door.has_value()) << why(seen);
  // The wall line is fitted beside one jamb only, 0.35 m of it: extrapolated across the opening, a
  // degree of error moves the hinge's projection a few centimetres.
  EXPECT_NEAR(seen.door->width_m, s.clear_width_m(), 0.10);
}

TEST(DoorDetection, ALeafSwungInPastSquareNarrowsTheOpeningAtItsHiddenHinge) {
  // A leaf hinged at the jamb and swung into the room past square hangs its thickness into the
  // opening at the hinge, which is hidden behind the jamb; seen from the other side, its face
  // leans away from the opening, so every boundary on it projects onto the door line wide of the
  // hinge. negatives_00409 of seed 51 (0.81 m frame, leaf at 97 deg: 0.765 m clear) at 1.4 m and
  // negatives_00361 of seed 41 (0.806 m, 98.5 deg: 0.761 m) at 2.0 m were offered 4-5 cm wide,
  // over the ADA minimum. The side's boundaries, fitted by a line that runs across the door line,
  // meet it where the leaf hangs.
  for (const auto& [seed, index] : {std::pair{51u, 409}, std::pair{41u, 361}}) {
    const worlds::Scenario s = approached(worlds::generate_scenario(worlds::Profile::kNegatives, seed, index), 0.7);
    const Seen seen = look(s, "carmine-1.09", 1, {}, {}, true);
    EXPECT_FALSE(seen.door.has_value()) << s.name << ": offered " << (seen.door ? seen.door->width_m : 0.0) << " m";
    EXPECT_TRUE(std::any_of(seen.candidates.begin(), seen.candidates.end(), [&](const DoorCandidate& c) {
      return c.rejection == DoorRejection::kTooNarrow && std::abs(c.door.width_m - s.clear_width_m()) < 0.03;
    })) << s.name << " (" << s.clear_width_m() << " m clear): " << why(seen);
  }
  // The face runs on to the wall's far face, not to the door line (its near face): paper_00394 of
  // seed 51 (0.886 m frame in a 0.141 m wall, leaf at 109 deg: 0.841 m clear), at 1.8 m, was
  // measured 25 cm wide (its leaf's end projected), and run on to the near face 4 cm narrow
  // (0.80 m: under the ADA minimum).
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 51, 394);
  const Seen seen = look(s, "carmine-1.09", 0, {}, {}, true);
  ASSERT_TRUE(seen.door.has_value()) << s.name << ": " << why(seen);
  EXPECT_NEAR(seen.door->width_m, s.clear_width_m(), 0.02) << s.name;
}

TEST(DoorDetection, AStepOnlyAtTheFarEndOfWhatIsSeenThroughTheOpeningDoesNotUseUpTheJamb) {
  // paper_00529 of seed 61 (a 1.65 m frame, 1.605 m clear): the leaf, hinged left and swung in at
  // 92 deg, reaches nearly across a 1.9 m corridor, so wall, leaf and far wall are one surface
  // with no step at the hinge or at the leaf's end. The only steps are beside the right jamb, at
  // the end of the far wall seen through the opening: the first pass paired those two (a
  // "narrow 0.006 m" gap), and the second pass, walking from the right jamb across to the leaf,
  // skipped that jamb as used. A jamb used only for an opening narrower than any door's is now
  // tried again. Both poses eval-detection missed, through the chair's LUTs.
  const worlds::Scenario base = worlds::generate_scenario(worlds::Profile::kPaper, 61, 529);
  for (const auto& [share, frame] : {std::pair{1.0, 0u}, std::pair{0.7, 1u}}) {
    const worlds::Scenario s = approached(base, share);
    const std::string label = s.name + " at " + std::to_string(share);
    const Seen seen = look(s, "carmine-1.09", frame, {}, {}, true);
    ASSERT_TRUE(seen.door.has_value()) << label << ":" << why(seen);
    EXPECT_NEAR(seen.door->width_m, s.clear_width_m(), 0.03) << label;
    const Eigen::Vector2d centre = seen.T_world_vehicle * seen.door->centre_m;
    EXPECT_NEAR(centre.x(), 0.0, 0.05) << label;
    EXPECT_NEAR(centre.y(), 0.0, 0.05) << label;
  }
}

TEST(DoorDetection, ADoorLineRunsAlongTheWallsItIsFittedTo) {
  // hard_00029 (seed 1) from its start pose, 1.9 m out and 26 deg off: double glass leaves and a
  // glass sidelight return nothing, so beside the right jamb the sensors see the corridor's far wall,
  // 1.75 m behind the door line. A line crossing the wall beside the left jamb at 40 deg and the far
  // wall at 12 deg had a run of inliers longer than min_run_m on each (the inlier band is 5-7 cm
  // wide), and an "opening" 0.7 m past the door plane and a metre off its centre was offered: the
  // closed loop drove for it. A side's run must now run along the line.
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kHard, 1, 29);
  const Seen seen = look(s);
  if (seen.door) {
    const Eigen::Vector2d centre = seen.T_world_vehicle * seen.door->centre_m;
    EXPECT_LT(centre.norm(), 0.1) << "a door offered at (" << centre.x() << ", " << centre.y() << ")";
  }
}

TEST(DoorDetection, ALeafSwungTowardsTheChairAtAGrazingAngleNarrowsTheOpening) {
  // paper_00051 of seed 12 from its start pose (2.6 m out, 12 deg off): the leaf, swung towards
  // the chair at the right jamb, is seen at so grazing an angle that no column sees enough of it
  // to make a boundary, so the gap runs past it; the ray trace is blocked beside the right jamb
  // only, and the door is validated again between the blocked edges, at its clear width.
  expect_clear_opening(worlds::generate_scenario(worlds::Profile::kPaper, 12, 51), "paper_00051 of seed 12");
}

TEST(DoorDetection, WhatStopsTheRayTraceInsideTheOpeningNarrowsIt) {
  // negatives_00024 of seed 11 from its start pose (2.6 m out, 15 deg off): a 0.87 m doorway whose
  // leaf, open 85 deg, leans over the opening, 0.75 m clear at its end 0.87 m past the sill. The
  // jambs measure 0.83 m at the door line, and the leaf's face returns nothing at its grazing angle;
  // one column of its end stops the ray trace 8 cm in from the hinge. It was offered.
  const Seen leaning = look(worlds::generate_scenario(worlds::Profile::kNegatives, 11, 24));
  EXPECT_FALSE(leaning.door.has_value()) << why(leaning);
  // paper_00081 of seed 12 from its start pose (2.3 m out, 11 deg off): a leaf swung towards the
  // chair at the right jamb stops a few rays though it makes no boundary; the door measured 5.5 cm
  // too wide, and now at its clear width.
  expect_clear_opening(worlds::generate_scenario(worlds::Profile::kPaper, 12, 81), "paper_00081 of seed 12");
}

TEST(DoorDetection, FindsAnAdaDoorAheadWithItsWidthCentreAndYaw) {
  // Head-on and moderately oblique views with both jambs in the sensors' fields of view.
  for (const auto& [width, x, y, yaw] : {std::tuple{0.90, -2.0, 0.0, 0.0}, std::tuple{0.85, -1.6, 0.3, 10.0},
                                         std::tuple{1.20, -2.8, -0.5, 10.0}, std::tuple{0.83, -1.5, 0.0, 0.0},
                                         std::tuple{1.0, -2.5, 0.6, -8.0}}) {
    const worlds::Scenario s = doorway(width, x, y, yaw);
    const Seen seen = look(s);
    ASSERT_TRUE(seen.door.has_value()) << "no door at width " << width << " from (" << x << ", " << y << ", " << yaw << "):" << why(seen);
    const DoorDetection& d = *seen.door;
    const Eigen::Vector2d centre_world = seen.T_world_vehicle * d.centre_m;
    const double yaw_world = wrap_angle(d.yaw_rad + seen.T_world_vehicle.yaw_rad);
    std::printf("width %.2f from (%.1f, %.1f, %.0f deg): measured %.3f m, centre (%.3f, %.3f), yaw %.1f deg\n", width,
                x, y, yaw, d.width_m, centre_world.x(), centre_world.y(), yaw_world * 180 / std::numbers::pi);
    EXPECT_NEAR(d.width_m, width, 0.04);
    EXPECT_NEAR(centre_world.x(), 0.0, 0.05);
    EXPECT_NEAR(centre_world.y(), 0.0, 0.04);
    // Issue 5's bar for the paper set's medians is 3 deg: the door line is fitted to the wall.
    EXPECT_NEAR(yaw_world, 0.0, 3.0 * std::numbers::pi / 180.0);
  }
}

TEST(DoorDetection, ALeafAtItsHingeLeavesTheJambOnTheWallLine) {
  // A leaf swung towards the chair (out) hides the wall beside its jamb; one swung into the room at
  // 90 deg continues the wall's boundary into the room. Either way the jamb is the wall's corner, and
  // the clear width is measured between the stop and the leaf's face.
  struct Case {
    worlds::Swing swing;
    double angle_deg, x, y, yaw_deg;
  };
  for (const Case& c : {Case{worlds::Swing::kOut, 100.0, -1.6, 0.1, -8.0}, Case{worlds::Swing::kIn, 90.0, -2.0, -1.0, 26.0},
                        Case{worlds::Swing::kOut, 95.0, -2.2, 0.0, 0.0}}) {
    worlds::Scenario s = doorway(0.95, c.x, c.y, c.yaw_deg);
    s.door.type = worlds::DoorType::kHinged;
    s.door.hinge = worlds::HingeSide::kRight;
    s.door.swing = c.swing;
    s.door.open_angle_deg = c.angle_deg;
    // Five frames (fresh noise each), as the tracker sees them: every one finds the door; the
    // jamb's depth, and so the centre, is on the wall line in the median frame, and within 5 cm
    // in each (one frame in ten draws its jamb a few centimetres nearer).
    std::vector<double> centre_x;
    for (std::uint64_t frame = 0; frame < 5; ++frame) {
      const Seen seen = look(s, "carmine-1.09", frame);
      ASSERT_TRUE(seen.door.has_value()) << "swing " << static_cast<int>(c.swing) << " at " << c.angle_deg << " deg, frame " << frame;
      const DoorDetection& d = *seen.door;
      const Eigen::Vector2d centre_world = seen.T_world_vehicle * d.centre_m;
      const double yaw_world = wrap_angle(d.yaw_rad + seen.T_world_vehicle.yaw_rad);
      // The leaf's face towards the opening is seen at a grazing angle near the hinge (where the sensor
      // returns nothing), or faces away from the chair: its thickness (4.5 cm) and the stop's depth
      // (1.2 cm each side) may then not be taken off the width: never more, with 1 cm for noise.
      const double slack = s.door.leaf_thickness_m + 2.0 * s.doorway.stop_depth_m + 0.01;
      EXPECT_GT(d.width_m, s.clear_width_m() - 0.03);
      EXPECT_LT(d.width_m, s.clear_width_m() + slack) << "swing " << static_cast<int>(c.swing) << " at " << c.angle_deg << " deg";
      EXPECT_NEAR(centre_world.x(), 0.0, 0.05);
      EXPECT_NEAR(std::abs(yaw_world), 0.0, 3.0 * std::numbers::pi / 180.0);
      centre_x.push_back(centre_world.x());
    }
    std::nth_element(centre_x.begin(), centre_x.begin() + 2, centre_x.end());
    EXPECT_NEAR(centre_x[2], 0.0, 0.03) << "swing " << static_cast<int>(c.swing) << " at " << c.angle_deg << " deg";
  }
}

TEST(DoorDetection, ImpassableGapsAndBlockedDoorsAreNotOffered) {
  // A 0.70 m doorway: a gap, but too narrow.
  const Seen narrow = look(doorway(0.70, -2.0, 0.0, 0.0));
  EXPECT_FALSE(narrow.door.has_value());
  bool saw_narrow = false;
  for (const auto& c : narrow.candidates) saw_narrow |= c.rejection == DoorRejection::kTooNarrow;
  EXPECT_TRUE(saw_narrow);
  // A wide doorway with a box standing right behind it.
  worlds::Scenario blocked = doorway(1.0, -2.0, 0.0, 0.0);
  blocked.beyond.type = worlds::Beyond::kObstruction;
  blocked.beyond.obstruction_xy_m = {0.6, 0.0};
  blocked.beyond.obstruction_size_m = {0.4, 1.6, 1.2};
  const Seen b = look(blocked);
  EXPECT_FALSE(b.door.has_value());
  // Two file cabinets 0.6 m apart.
  worlds::Scenario cab;
  cab.seed = 2;
  cab.layout = worlds::Layout::kCabinetGap;
  cab.gap_m = 0.6;
  cab.chair = {-2.0, 0.0, 0.0};
  EXPECT_FALSE(look(cab).door.has_value());
  // A table whose legs stand 1.2 m apart (its top would meet the armrests), and an open corridor.
  worlds::Scenario table;
  table.seed = 4;
  table.layout = worlds::Layout::kTable;
  table.gap_m = 1.2;
  table.chair = {-2.2, 0.1, 5.0};
  EXPECT_FALSE(look(table).door.has_value());
  worlds::Scenario corridor;
  corridor.seed = 5;
  corridor.layout = worlds::Layout::kCorridor;
  corridor.gap_m = 1.2;
  corridor.chair = {-2.0, 0.0, 0.0};
  EXPECT_FALSE(look(corridor).door.has_value());
}

// A gap between a jamb at (x, +half) in column 0 and one at (x, -half) in column `right`, narrowed
// by `c` as both detectors narrow theirs.
DoorwayGap narrowed(const std::vector<ColumnBoundary>& c, int right, double x, double half) {
  DoorwayGap g;
  g.left_column = 0;
  g.right_column = right;
  g.left_m = {x, half};
  g.right_m = {x, -half};
  narrow_to_clear_opening(g, c, 0.02, 0.99, 0.05);
  return g;
}

TEST(DoorDetection, ALeafInThePassageNarrowsTheOpeningToItsClearWidth) {
  // A door line at x = 2 m from y = +0.45 (left, column 0) to -0.45 (right, column 10).
  std::vector<ColumnBoundary> c(11);
  const auto at = [&](int u, double x, double y) {
    c[static_cast<std::size_t>(u)] = {true, x, y, 1.0, y / x};
  };
  at(2, 2.6, 0.39);   // a leaf 0.6 m past the line, 6 cm into the opening from the left ...
  at(3, 2.62, 0.39);  // ... seen by two columns
  at(5, 2.1, 0.0);    // a lone column 10 cm past the line (a flying pixel): ignored
  c[5].height_m = 0.3;  // (little at its depth: no reveal either)
  at(6, 1.6, -0.40);  // a leaf swung towards the chair, 0.4 m in front of the line, 5 cm in from the right
  at(7, 1.62, -0.40);
  at(8, 4.0, -0.3);   // the room behind: beyond the passage
  at(9, 4.02, -0.31);
  const DoorwayGap g = narrowed(c, 10, 2.0, 0.45);
  EXPECT_NEAR(g.left_m.y(), 0.39, 1e-9);
  EXPECT_NEAR(g.left_m.x(), 2.0, 1e-9);
  EXPECT_EQ(g.left_column, 2);
  EXPECT_NEAR(g.right_m.y(), -0.40, 1e-9);
  EXPECT_NEAR(g.right_m.x(), 2.0, 1e-9);
  EXPECT_EQ(g.right_column, 6);
}

TEST(DoorDetection, AJambsRevealSeenFromAfarNarrowsTheOpeningThoughNoNeighbourSeesItNear) {
  // negatives_00470 of seed 21: a 0.793 m doorway seen from 3.5 m measured 0.825 m, passable. The
  // jamb's edge column had lost its returns; the reveal behind it, seen at a slant, stood full height
  // in one column, 9 cm behind the wall face, with no neighbour within 5 cm (columns 1.8 cm apart).
  // A door line at x = 3.2 m from y = +0.45 (left, column 0) to -0.45 (right, column 40).
  std::vector<ColumnBoundary> c(41);
  const auto at = [&](int u, double x, double y, double height) {
    c[static_cast<std::size_t>(u)] = {true, x, y, height, y / x};
  };
  at(2, 3.29, 0.433, 1.7);    // the left reveal, two columns in: narrows
  at(5, 3.28, 0.42, 1.7);     // solid, shallow and 3 cm along, but five columns in: no reveal
  at(1, 3.10, 0.41, 1.7);     // solid, 4 cm along, but in front of the line (a leaf swung out, seen once): no reveal
  at(39, 3.25, -0.44, 0.6);   // one column in, but little at its depth: a flying pixel's column
  at(38, 3.40, -0.15, 1.7);   // solid, two columns in, but 0.3 m along the line from the jamb: no reveal
  at(37, 3.90, -0.43, 1.7);   // solid, beside the jamb, but 0.7 m past the line: deeper than any wall
  DoorwayGap g = narrowed(c, 40, 3.2, 0.45);
  EXPECT_NEAR(g.left_m.y(), 0.433, 1e-9);
  EXPECT_NEAR(g.left_m.x(), 3.2, 1e-9);
  EXPECT_EQ(g.left_column, 2);
  EXPECT_NEAR(g.right_m.y(), -0.45, 1e-9);
  EXPECT_EQ(g.right_column, 40);
  // The right jamb's reveal, solid, one column in: narrows that side the same way.
  at(39, 3.25, -0.44, 1.7);
  g = narrowed(c, 40, 3.2, 0.45);
  EXPECT_NEAR(g.right_m.y(), -0.44, 1e-9);
  EXPECT_EQ(g.right_column, 39);
  at(39, 3.25, -0.44, 0.6);
  // Seen by its neighbour too, the column 0.3 m along is a surface in the passage (a leaf) and narrows.
  at(37, 3.41, -0.16, 1.7);
  g = narrowed(c, 40, 3.2, 0.45);
  EXPECT_NEAR(g.right_m.y(), -0.15, 1e-9);
  EXPECT_EQ(g.right_column, 38);
}

TEST(DoorDetection, ADoorwayTooNarrowSeenFromAfarIsNotOffered) {
  // negatives_00470 of seed 21 from its start pose, 3.5 m out, through the chair's LUTs: a 0.793 m
  // doorway (no leaf) was offered at 0.825 m. Its reveal is now seen to narrow it (the unit test above).
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kNegatives, 21, 470);
  ASSERT_EQ(s.layout, worlds::Layout::kDoorway);
  ASSERT_NEAR(s.clear_width_m(), 0.793, 0.001);
  const Seen seen = look(s, "carmine-1.09", 0, {}, {}, true);
  EXPECT_FALSE(seen.door.has_value()) << why(seen);
  ASSERT_FALSE(seen.candidates.empty());
  EXPECT_TRUE(std::any_of(seen.candidates.begin(), seen.candidates.end(), [&](const DoorCandidate& c) {
    return c.rejection == DoorRejection::kTooNarrow && std::abs(c.door.width_m - s.clear_width_m()) < 0.025;
  })) << why(seen);
}

TEST(DoorDetection, HistogramBuffersKeptBetweenFramesCarryNothingOver) {
  // The stack keeps occupancy_histogram()'s buffers between frames: a frame gives the same
  // boundaries after another frame as with fresh buffers. A leaf seen along its length (sparse
  // boundaries, from the per-column medians) after a corridor mouth.
  const Seen first = look(approached(worlds::generate_scenario(worlds::Profile::kNegatives, 13, 114), 0.45), "carmine-1.09", 2);
  const Seen second = look(approached(worlds::generate_scenario(worlds::Profile::kPaper, 11, 4), 0.7), "carmine-1.09", 1);
  const double floor_first = -first.fused.origin_vehicle_m.z(), floor_second = -second.fused.origin_vehicle_m.z();
  HistogramScratch scratch;
  std::vector<ColumnBoundary> kept, fresh;
  occupancy_histogram(first.fused, HistogramParams{}, floor_first, kept, scratch);
  occupancy_histogram(second.fused, HistogramParams{}, floor_second, kept, scratch);
  occupancy_histogram(second.fused, HistogramParams{}, floor_second, fresh);
  ASSERT_EQ(kept.size(), fresh.size());
  int valid = 0, sparse = 0;
  for (std::size_t u = 0; u < fresh.size(); ++u) {
    EXPECT_EQ(kept[u].valid, fresh[u].valid) << "column " << u;
    EXPECT_EQ(kept[u].sparse, fresh[u].sparse) << "column " << u;
    EXPECT_EQ(kept[u].x_m, fresh[u].x_m) << "column " << u;
    valid += fresh[u].valid ? 1 : 0;
    sparse += fresh[u].sparse ? 1 : 0;
  }
  EXPECT_GT(valid, 20);
  EXPECT_GT(sparse, 0) << "no sparse boundary: the medians kept between frames go untested";
}

TEST(DoorDetection, AWallRunIsManyBoundariesAlongIt) {
  // Left of a jamb at (2, 0.5) in column 20: a wall along y, one boundary per 2 cm, then a jump.
  std::vector<ColumnBoundary> c(21);
  const auto at = [&](int u, double x, double y) { c[static_cast<std::size_t>(u)] = {true, x, y, 1.0, y / x}; };
  for (int k = 1; k <= 14; ++k) at(20 - k, 2.0, 0.5 + 0.02 * k);  // to 0.78 m: the last within 0.25 m is column 8
  at(5, 3.5, 1.0);                                                  // the room past the wall's end
  int end = -2;
  const Eigen::Vector2d dir = wall_direction(c, 20, -1, {2.0, 0.5}, 0.25, &end);
  EXPECT_NEAR(dir.y(), 1.0, 1e-9);
  EXPECT_EQ(end, 8);
  // Four boundaries scattered over the run (a wall seen edge-on): no direction.
  c.assign(c.size(), ColumnBoundary{});
  at(19, 1.95, 0.53);
  at(17, 1.9, 0.56);
  at(14, 1.85, 0.6);
  at(11, 1.82, 0.64);
  EXPECT_TRUE(wall_direction(c, 20, -1, {2.0, 0.5}, 0.25, &end).isZero());
  EXPECT_EQ(end, 11);
  at(9, 1.81, 0.65);  // a fifth
  EXPECT_FALSE(wall_direction(c, 20, -1, {2.0, 0.5}, 0.25).isZero());
}

TEST(DoorDetection, AChairsBackWithTheWallAboveItIsNoJambWhereOneSensorSeesIt) {
  // paper_00203 of seed 3, as the closed loop saw it 0.4 s in: an office chair and a file cabinet
  // 1.2 m apart in front of the wall, right of the door. Only the right sensor sees the chair, and
  // its looks at the wall above the chair's back pass beside the back, not over it; counting only
  // looks that passed the jamb's outer side took all the evidence away, and the gap was offered.
  worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 3, 203);
  s.chair = {-2.6545, -0.9713, -25.5};
  const Seen seen = look(s, "carmine-1.09", 2, {}, {}, true);
  ASSERT_FALSE(seen.door.has_value()) << why(seen);
  EXPECT_TRUE(std::any_of(seen.candidates.begin(), seen.candidates.end(), [](const DoorCandidate& c) {
    return c.rejection == DoorRejection::kLowJamb && std::abs(c.door.width_m - 1.18) < 0.03;
  })) << why(seen);
}

TEST(DoorDetection, ALoneLookPastAJambDoesNotEndTheWallBesideIt) {
  // The wall of the test above, with one column in it showing the room 1.5 m behind: where the
  // wall's own pixels are missing in F, a sensor beside F sees past the jamb into the room.
  std::vector<ColumnBoundary> c(21);
  const auto at = [&](int u, double x, double y) { c[static_cast<std::size_t>(u)] = {true, x, y, 1.0, y / x}; };
  const auto wall = [&] {
    for (int k = 1; k <= 14; ++k) at(20 - k, 2.0, 0.5 + 0.02 * k);
  };
  wall();
  at(17, 3.5, 1.8);  // the third boundary out
  int end = -2;
  const Eigen::Vector2d dir = wall_direction(c, 20, -1, {2.0, 0.5}, 0.25, &end);
  EXPECT_NEAR(dir.y(), 1.0, 1e-9);
  EXPECT_EQ(end, 8);
  // Two in a row end it: two boundaries along the wall, no direction.
  at(16, 3.5, 1.75);
  EXPECT_TRUE(wall_direction(c, 20, -1, {2.0, 0.5}, 0.25).isZero());
  // So does one next to the jamb, before two boundaries along the wall.
  wall();
  at(18, 3.5, 1.85);
  EXPECT_TRUE(wall_direction(c, 20, -1, {2.0, 0.5}, 0.25, &end).isZero());
  EXPECT_EQ(end, 19);
}

TEST(DoorDetection, ALoneLookPastAJambsRevealDoesNotHideTheWallBesideIt) {
  // paper_00180 of seed 31, 1.3 m out and 30 deg off the door's normal, through the chair's LUTs:
  // the left jamb's reveal (a 0.16 m wall) seen at a slant, and one column at its far corner showing
  // the room behind. The walk from the jamb along the boundaries ended there, the door line was
  // never fitted, and the opening was refused for want of a wall beside it.
  const worlds::Scenario s = approached(worlds::generate_scenario(worlds::Profile::kPaper, 31, 180), 0.7);
  const Seen seen = look(s, "carmine-1.09", 1, {}, {}, true);
  ASSERT_TRUE(seen.door.has_value()) << why(seen);
  EXPECT_NEAR(seen.door->width_m, s.clear_width_m(), 0.03);
  // paper_00108 of seed 21, 1.8 m out: next to the left jamb, a stop seen between two such looks.
  // The opening starts at the stop, not at the wall face past the second look (1.1 cm wider).
  const worlds::Scenario stop = approached(worlds::generate_scenario(worlds::Profile::kPaper, 21, 108), 0.7);
  const Seen at_stop = look(stop, "carmine-1.09", 1, {}, {}, true);
  ASSERT_TRUE(at_stop.door.has_value()) << why(at_stop);
  EXPECT_NEAR(at_stop.door->width_m, stop.clear_width_m(), 0.005);
}

TEST(DoorDetection, AJambWhereTheTwoSensorsViewsMeetIsNoFurniture) {
  // paper_00434 of seed 41 from its start pose, 1.8 m out, through the chair's LUTs: the left jamb
  // stood near the middle of I_D, where the wall's own pixels above 0.7-1.1 m were missing and the
  // right sensor's look through the opening filled them, so the jamb was judged a low one.
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 41, 434);
  ASSERT_EQ(s.layout, worlds::Layout::kDoorway);
  const Seen seen = look(s, "carmine-1.09", 0, {}, {}, true);
  ASSERT_TRUE(seen.door.has_value()) << why(seen);
  EXPECT_NEAR(seen.door->width_m, s.clear_width_m(), 0.03);
  const Eigen::Vector2d centre = seen.T_world_vehicle * seen.door->centre_m;
  EXPECT_GT(centre.x(), -0.05);  // on the door line, within the wall's thickness
  EXPECT_LT(centre.x(), s.wall.thickness_m);
  EXPECT_NEAR(centre.y(), 0.0, 0.05);
}

}  // namespace
}  // namespace copilot
