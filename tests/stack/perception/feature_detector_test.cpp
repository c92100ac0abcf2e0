// The feature-based boundary detector (eq. (4) edge sums, Harris corners of
// H(x, y)) on simulated frames from both chair sensors, validated by the
// unchanged VALIDATE-DOORS (the simulator is the test's fixture).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/calibration_rig.h"
#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "stack/core/yaml_params.h"
#include "stack/perception/door_validation.h"
#include "stack/perception/feature_detector.h"
#include "stack/perception/warp_fuse.h"
#include "worlds/generator.h"
#include "worlds/world_geometry.h"
#include "tests/support/sim_fixtures.h"

namespace copilot {
namespace {

const ChairModel& chair() { return copilot::testing::test_chair(); }

struct Seen {
  FusedDepth fused;
  FeatureBoundaries features;
  std::vector<DoorCandidate> candidates;
  std::optional<DoorDetection> door;
  Transform2<frame::World, frame::Vehicle> T_world_vehicle;
};

// approach: the start pose scaled towards the door by this (eval-detection's poses 1.0, 0.7, 0.45), seen in frame `frame`.
// calibrated: depth through the chair's intrinsic LUTs, as eval-detection and the closed loop see it.
Seen look(const worlds::Scenario& s, const char* preset = "carmine-1.09", const FeatureParams& params = {},
          double approach = 1.0, std::uint64_t frame = 0, bool calibrated = false) {
  const Transform3<frame::World, frame::Vehicle> T(rotation_from_rpy(0, 0, approach * s.chair.yaw_deg * std::numbers::pi / 180.0),
                                                   Eigen::Vector3d(approach * s.chair.x_m, approach * s.chair.y_m, 0.0));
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
  FeatureDetector detector(params);
  seen.features = detector.detect(seen.fused, floor_z);
  seen.candidates = validate_doors(seen.features.gaps, seen.fused, DoorValidationParams{}, floor_z);
  seen.door = nearest_door(seen.candidates);
  seen.T_world_vehicle = T.planar();
  return seen;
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

TEST(FeatureDetector, FindsTheJambsOfADoorwayWithItsWidthAndCentre) {
  for (const auto& [width, x, y, yaw] : {std::tuple{0.90, -2.0, 0.0, 0.0}, std::tuple{0.85, -1.6, 0.3, 10.0},
                                         std::tuple{1.20, -2.8, -0.5, 10.0}, std::tuple{1.0, -2.5, 0.6, -8.0}}) {
    const Seen seen = look(doorway(width, x, y, yaw));
    ASSERT_TRUE(seen.door.has_value()) << "no door at width " << width << " from (" << x << ", " << y << ", " << yaw
                                       << "), " << seen.features.gaps.size() << " gaps";
    const DoorDetection& d = *seen.door;
    const Eigen::Vector2d centre_world = seen.T_world_vehicle * d.centre_m;
    const double yaw_world = wrap_angle(d.yaw_rad + seen.T_world_vehicle.yaw_rad);
    std::printf("width %.2f from (%.1f, %.1f, %.0f deg): measured %.3f m, centre (%.3f, %.3f), yaw %.1f deg\n", width,
                x, y, yaw, d.width_m, centre_world.x(), centre_world.y(), yaw_world * 180 / std::numbers::pi);
    EXPECT_NEAR(d.width_m, width, 0.03);
    EXPECT_NEAR(centre_world.x(), 0.0, 0.05);
    EXPECT_NEAR(centre_world.y(), 0.0, 0.03);
    EXPECT_NEAR(yaw_world, 0.0, 6.0 * std::numbers::pi / 180.0);
    // The jambs are eq. (4) edge columns: the left jamb's column carries a left-edge sum.
    const DoorwayGap* gap = nullptr;
    for (std::size_t i = 0; i < seen.features.gaps.size(); ++i) {
      if (seen.candidates[i].rejection == DoorRejection::kNone) gap = &seen.features.gaps[i];
    }
    ASSERT_NE(gap, nullptr);
    EXPECT_GT(seen.features.left_edge_m[static_cast<std::size_t>(gap->left_column)], 0.0);
    EXPECT_GT(seen.features.right_edge_m[static_cast<std::size_t>(gap->right_column)], 0.0);
  }
}

TEST(FeatureDetector, FlyingPixelsAtAJambAreNoOtherJamb) {
  // paper_00083 of seed 11, a doorway without a leaf, from its start pose (2.7 m out, 8 deg off),
  // missed by eval-detection. Beside the left jamb the sensors return a scatter of depths mixed
  // between the jamb and the room past the 4 m range; nothing is seen on either side of them, so
  // their eq. (4) sums made a right jamb 0.22 m from the left one, and it closed the opening. A
  // jamb's column now holds a surface.
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 11, 83);
  const AxisBox2 clear = worlds::build_world(s).clear_opening.bounds();
  const Seen seen = look(s);
  ASSERT_TRUE(seen.door.has_value()) << seen.features.gaps.size() << " gaps";
  EXPECT_NEAR(seen.door->width_m, clear.size_m().y(), 0.05);
  const Eigen::Vector2d centre = seen.T_world_vehicle * seen.door->centre_m;
  EXPECT_NEAR(centre.y(), 0.5 * (clear.min_m.y() + clear.max_m.y()), 0.05);
}

TEST(FeatureDetector, ALeafSwungInAlongAJambLeavesTheOpeningToEndAtItsSurface) {
  // paper_00858 of seed 21 (1.9 m out, 8 deg off) and paper_00010 of seed 13 (2.5 m out, 13 deg
  // off), from their start poses: a leaf swung into the room at 91 deg along the left jamb. From
  // in front, the wall beside the jamb runs on into the leaf's face, receding from it with no depth
  // step, so eq. (4) sees no left edge: "no opening". The right jamb's opening now ends at the
  // first surface within reach of its depth, the leaf, and the door line places the jamb.
  // Mirrored (the leaf along the right jamb), the left jamb's opening ends there.
  for (const auto& [seed, index, mirror] : {std::tuple{21, 858, false}, std::tuple{13, 10, false}, std::tuple{21, 858, true}}) {
    const worlds::Scenario generated =
        worlds::generate_scenario(worlds::Profile::kPaper, static_cast<std::uint64_t>(seed), static_cast<std::uint64_t>(index));
    const worlds::Scenario s = mirror ? testing::mirrored(generated) : generated;
    const std::string label = "paper_" + std::to_string(index) + " of seed " + std::to_string(seed) + (mirror ? ", mirrored" : "");
    FeatureParams edges_only;
    edges_only.surface_closes = false;
    EXPECT_FALSE(look(s, "carmine-1.09", edges_only).door.has_value()) << label << ": the case no longer arises";
    const AxisBox2 clear = worlds::build_world(s).clear_opening.bounds();
    const Seen seen = look(s);
    ASSERT_TRUE(seen.door.has_value()) << label << ": " << seen.features.gaps.size() << " gaps";
    EXPECT_NEAR(seen.door->width_m, clear.size_m().y(), 0.03) << label;
    const Eigen::Vector2d centre = seen.T_world_vehicle * seen.door->centre_m;
    EXPECT_NEAR(centre.y(), 0.5 * (clear.min_m.y() + clear.max_m.y()), 0.03) << label;
    EXPECT_NEAR(centre.x(), 0.0, 0.05) << label;
  }
}

TEST(FeatureDetector, NearTheChairASparseLeafIsASurfaceByTheShareOfTheViewItFills) {
  // paper_00319 of seed 21 from 1.1 m out (eval-detection's third pose, 18 deg off): a leaf swung
  // towards the chair, seen at a grazing angle 0.4-0.6 m away, returns a pixel in a few over the
  // 0.7 m of the floor-to-ceiling band I_D's rows cover there: 0.2-0.28 m of height per column, short
  // of min_surface_height_m, so the opening found no other side ("no opening"). As the histogram's
  // columns do, a column now also counts with min_visible_fraction of the band it can see, and the
  // opening ends at the leaf.
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 21, 319);
  const AxisBox2 clear = worlds::build_world(s).clear_opening.bounds();
  // (A run of such columns is also a sparse surface; that rule is left out here, and tested below.)
  FeatureParams share;
  share.sparse_surface.min_returns = 0;
  FeatureParams whole_height = share;
  whole_height.min_visible_fraction = 1.0;
  EXPECT_FALSE(look(s, "carmine-1.09", whole_height, 0.45, 2).door.has_value()) << "the case no longer arises";
  const Seen seen = look(s, "carmine-1.09", share, 0.45, 2);
  ASSERT_TRUE(seen.door.has_value()) << seen.features.gaps.size() << " gaps";
  EXPECT_NEAR(seen.door->width_m, clear.size_m().y(), 0.03);
  const Eigen::Vector2d centre = seen.T_world_vehicle * seen.door->centre_m;
  EXPECT_NEAR(centre.y(), 0.5 * (clear.min_m.y() + clear.max_m.y()), 0.03);
}

// paper_<index> of `seed` from eval-detection's pose (approach, frame): a door found at the clear
// opening's width and lateral centre (3 cm), and its centre on the door line (5 cm).
void expect_found_at_pose(int seed, int index, double approach, int frame) {
  const worlds::Scenario s =
      worlds::generate_scenario(worlds::Profile::kPaper, static_cast<std::uint64_t>(seed), static_cast<std::uint64_t>(index));
  const std::string label = "paper_" + std::to_string(index) + " of seed " + std::to_string(seed);
  const AxisBox2 clear = worlds::build_world(s).clear_opening.bounds();
  const Seen seen = look(s, "carmine-1.09", {}, approach, static_cast<std::uint64_t>(frame));
  ASSERT_TRUE(seen.door.has_value()) << label << ": " << seen.features.gaps.size() << " gaps";
  EXPECT_NEAR(seen.door->width_m, clear.size_m().y(), 0.03) << label;
  const Eigen::Vector2d centre = seen.T_world_vehicle * seen.door->centre_m;
  EXPECT_NEAR(centre.y(), 0.5 * (clear.min_m.y() + clear.max_m.y()), 0.03) << label;
  EXPECT_NEAR(centre.x(), 0.0, 0.05) << label;
}

TEST(FeatureDetector, AnOpeningEndsAtTheFirstSurfacePastItsOpenColumnsNotAtItsOwnJamb) {
  // The jamb's own surface can run a column or two past the column its edge sum peaks on (the edge's
  // pixels straddle two columns). Walking across the opening for its other side, that column was
  // taken for the far side, one column away, and the opening dropped. The walk now starts past the
  // jamb's own surface. paper_00039 of seed 12 from 1.3 m out, paper_00359 of seed 21 from 1.5 m and
  // paper_00086 of seed 11 from 1.6 m, each missed by eval-detection.
  expect_found_at_pose(12, 39, 0.45, 2);
  expect_found_at_pose(21, 359, 0.45, 2);
  expect_found_at_pose(11, 86, 1.0, 0);
}

TEST(FeatureDetector, SeenAtAnAngleTheOpeningEndsAtTheFirstSurfaceNearTheDoorLine) {
  // A leaf swung in along one jamb, the door seen at an angle: from the stepped jamb the other lies
  // farther along the slanted door line than jump_m behind it, so the first surface within jump_m
  // of the stepped jamb's depth was none (the leaf recedes from its hinge, the wall past the hinge
  // farther still), and eval-detection missed each pose below ("no opening"). The opening now ends at
  // the first surface within jump_m behind the line the wall beside the stepped jamb runs on.
  // paper_00082 of seed 12 (1.6 m wide, hinged right, 16 deg off), paper_00077 of seed 12 (hinged
  // left, 24 deg off), paper_00818 of seed 21 (hinged right, 37 deg off).
  expect_found_at_pose(12, 82, 0.7, 1);
  expect_found_at_pose(12, 77, 0.7, 1);
  expect_found_at_pose(21, 818, 1.0, 0);
}

TEST(FeatureDetector, AJambFarBehindTheOtherMayBeSeenThroughTheOpening) {
  // paper_00086 of seed 11 from 1.1 m out (15 deg off): a leaf swung in along the right jamb, its
  // free end seen through the opening 1.2 m behind the left jamb; the first right edge across the
  // opening is that end, and the pair ran slantwise to it (refused: yaw). Where the closing jamb
  // lies more than jump_m behind the other, the opening may also end at the first surface near the
  // door line: the leaf at its hinge.
  expect_found_at_pose(11, 86, 0.7, 1);
}

TEST(FeatureDetector, ALeafSeenAlongItsLengthIsASurfaceThoughItsReturnsAreFew) {
  // paper_00004 of seed 11 from 1.3 m out (6 deg off), through the chair's LUTs: a leaf swung
  // towards the chair along the right of the view, at a grazing angle, returns 10-25 % of each
  // column's pixels, too little height for a surface in any column, so the opening had no right side
  // ("no opening"). Each column's returns lie at one depth (flying pixels scatter), and a run of such
  // columns is now a surface: the opening ends at the leaf.
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 11, 4);
  const AxisBox2 clear = worlds::build_world(s).clear_opening.bounds();
  FeatureParams dense_only;
  dense_only.sparse_surface.min_returns = 0;
  EXPECT_FALSE(look(s, "carmine-1.09", dense_only, 0.7, 1, true).door.has_value()) << "the case no longer arises";
  const Seen seen = look(s, "carmine-1.09", {}, 0.7, 1, true);
  ASSERT_TRUE(seen.door.has_value()) << seen.features.gaps.size() << " gaps";
  EXPECT_NEAR(seen.door->width_m, clear.size_m().y(), 0.03);
  const Eigen::Vector2d centre = seen.T_world_vehicle * seen.door->centre_m;
  EXPECT_NEAR(centre.y(), 0.5 * (clear.min_m.y() + clear.max_m.y()), 0.03);
}

TEST(FeatureDetector, HarrisCornersOfTheGroundHistogramLieAtTheJambs) {
  const Seen seen = look(doorway(0.90, -2.0, 0.0, 0.0), "ideal");
  // The wall's two ends at the opening, in F: x = 2 m less F's offset ahead of the chair, y = +-0.45 m.
  const double x = 2.0 - seen.fused.origin_vehicle_m.x();
  for (const double y : {0.45, -0.45}) {
    double best = 1e9;
    for (const GroundCorner& c : seen.features.corners) best = std::min(best, (c.xy_m - Eigen::Vector2d(x, y)).norm());
    EXPECT_LT(best, 0.12) << "no Harris corner near the jamb at y = " << y;
  }
  ASSERT_EQ(seen.features.confirmed_jambs.size(), seen.features.gaps.size());
  ASSERT_FALSE(seen.features.gaps.empty());
  int most = 0;
  for (const int n : seen.features.confirmed_jambs) most = std::max(most, n);
  EXPECT_EQ(most, 2);
}

TEST(FeatureDetector, APlainWallHasNoPassableOpening) {
  // A doorway closed by a sliding leaf in front of it: one wall surface with a 6.5 cm step.
  worlds::Scenario s = doorway(0.9, -2.0, 0.0, 0.0);
  s.door.type = worlds::DoorType::kSliding;
  s.door.open_fraction = 0.0;
  for (const auto& [x, y, yaw] : {std::tuple{-2.0, 0.0, 0.0}, std::tuple{-1.5, 0.4, 15.0}}) {
    s.chair = {x, y, yaw};
    const Seen seen = look(s);
    EXPECT_FALSE(seen.door.has_value()) << "a door offered in a closed wall from (" << x << ", " << y << ")";
    for (const auto& c : seen.candidates) EXPECT_NE(c.rejection, DoorRejection::kNone);
    // No jamb-sized edges: the wall is one surface.
    double strongest = 0.0;
    for (std::size_t u = 0; u < seen.features.left_edge_m.size(); ++u) {
      strongest = std::max({strongest, seen.features.left_edge_m[u], seen.features.right_edge_m[u]});
    }
    EXPECT_LT(strongest, FeatureParams{}.min_edge_height_m);
  }
}

TEST(FeatureDetector, ParamsLoadStrictly) {
  FeatureParams p;
  ParamReader ok = ParamReader::from_string("min_edge_height_m: 0.6\ncell_m: 0.04\nsurface_closes: false\n", "features.yaml");
  load(ok, p);
  ok.finish();
  EXPECT_DOUBLE_EQ(p.min_edge_height_m, 0.6);
  EXPECT_DOUBLE_EQ(p.cell_m, 0.04);
  EXPECT_FALSE(p.surface_closes);
  ParamReader bad = ParamReader::from_string("harris_aperture: 4\n", "features.yaml");
  EXPECT_THROW(load(bad, p), ParamError);
  // The sparse-surface section, shared with the histogram's: read, and checked.
  ParamReader sparse = ParamReader::from_string(
      "min_visible_fraction: 0.5\nsparse_surface:\n  min_returns: 0\n  run_columns: 12\n", "features.yaml");
  FeatureParams q;
  load(sparse, q);
  sparse.finish();
  EXPECT_DOUBLE_EQ(q.min_visible_fraction, 0.5);
  EXPECT_EQ(q.sparse_surface.min_returns, 0);
  EXPECT_EQ(q.sparse_surface.run_columns, 12);
  ParamReader half = ParamReader::from_string("sparse_surface:\n  fraction: 0.4\n", "features.yaml");
  EXPECT_THROW(load(half, q), ParamError);
  HistogramParams h;
  ParamReader hist = ParamReader::from_string("sparse_surface:\n  run_gap: 3\n", "copilot.yaml");
  load(hist, h);
  hist.finish();
  EXPECT_EQ(h.sparse_surface.run_gap, 3);
  ParamReader typo = ParamReader::from_string("sparse_surface:\n  run_colums: 3\n", "copilot.yaml");
  EXPECT_THROW(
      {
        load(typo, h);
        typo.finish();
      },
      ParamError);  // named: "copilot.yaml:2: sparse_surface.run_colums: unknown key"
  // The door line's hinge depth (never negative) and the gap between two inliers that ends a run
  // (positive): read, and checked.
  const auto door_line = [](const char* yaml) {
    HistogramParams read;
    ParamReader r = ParamReader::from_string(yaml, "copilot.yaml");
    load(r, read);
    r.finish();
    return read.door_line;
  };
  EXPECT_DOUBLE_EQ(door_line("door_line:\n  hinge_depth_m: 0.15\n").hinge_depth_m, 0.15);
  EXPECT_THROW(door_line("door_line:\n  hinge_depth_m: -0.1\n"), ParamError);
  EXPECT_DOUBLE_EQ(door_line("door_line:\n  max_run_gap_m: 0.7\n").max_run_gap_m, 0.7);
  EXPECT_THROW(door_line("door_line:\n  max_run_gap_m: 0\n"), ParamError);
}

}  // namespace
}  // namespace copilot
