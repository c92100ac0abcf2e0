// VALIDATE-DOORS (CoPilot §4.3.3) on hand-made gaps: an opening needs a wall along
// the door line beside a jamb, or, where the other jamb is cut off by the image
// edge, a leaf swung towards the chair; what stands in the passage narrows it; a
// jamb at a sensor's minimum range with nothing seen past it is no edge; furniture
// with a wall seen above it is no jamb, nor is where a wall fades out of range.

#include "stack/perception/door_validation.h"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "stack/core/yaml_params.h"

namespace copilot {
namespace {

// An empty 320x240 I_D (no returns: nothing blocks) and a 0.9 m gap 2 m ahead.
struct Scene {
  FusedDepth fused;
  DoorwayGap gap;
  Scene() {
    fused.width = 320;
    fused.height = 240;
    fused.fx_px = fused.fy_px = 160.0;
    fused.cx_px = 159.5;
    fused.cy_px = 119.5;
    fused.x_m.assign(320 * 240, 0.0f);
    gap.left_m = {2.0, 0.45};
    gap.right_m = {2.0, -0.45};
    gap.left_column = 100;
    gap.right_column = 200;
  }
  DoorRejection validate() const { return validate_doors({gap}, fused, DoorValidationParams{}, -1.2).front().rejection; }
};

TEST(DoorValidation, AWallAlongTheDoorLineShowsADoor) {
  Scene s;
  s.gap.left_wall_dir = {0.0, 1.0};  // the wall runs on left of the left jamb
  EXPECT_EQ(s.validate(), DoorRejection::kNone);
  s.gap.left_wall_dir = {0.0, 0.0};
  EXPECT_EQ(s.validate(), DoorRejection::kNoWall);  // posts: nothing beside either jamb
}

TEST(DoorValidation, ALeafTowardsTheChairCountsOnlyWhereTheOtherJambIsAtTheImageEdge) {
  Scene s;
  s.gap.left_wall_dir = {-1.0, 0.0};  // from the left jamb back towards the chair: a leaf swung out
  EXPECT_EQ(s.validate(), DoorRejection::kNoWall);  // the right side is in view and shows no wall
  s.gap.right_column = 310;                          // now cut off by the edge of I_D
  EXPECT_EQ(s.validate(), DoorRejection::kNone);
  s.gap.left_wall_dir = {1.0, 0.0};                 // running away from the chair: a corridor's side wall
  EXPECT_EQ(s.validate(), DoorRejection::kNoWall);
  s.gap.left_wall_dir = {-1.0, 0.0};
  s.gap.right_wall_dir = {0.0, 1.0};                // something seen beside the right jamb: not cut off
  EXPECT_EQ(s.validate(), DoorRejection::kNoWall);
}

// Fills column u of I_D from floor to header with returns at forward distance x (seen by sensor k).
void stand(FusedDepth& f, int u, float x, std::uint8_t k = 0) {
  if (f.sensor.size() != f.x_m.size()) f.sensor.assign(f.x_m.size(), 0);
  for (int v = 0; v < f.height; ++v) {
    const std::size_t i = static_cast<std::size_t>(v * f.width + u);
    f.x_m[i] = x;
    f.sensor[i] = k;
  }
}

TEST(DoorValidation, AWallThatEndsBesideTheJambIsNoDoorWall) {
  // The wall beside the left jamb runs along the door line, its run ending at column 95. Past its
  // end the columns show what lies at `x`: the wall running on (2 m, on the line), nothing (out of
  // view, or a wall that returns nothing), or the floor and a room 1.5 m beyond the line, as past
  // a corridor side wall's near end.
  const auto past_the_end = [](float x) {
    Scene s;
    s.gap.left_wall_dir = {0.0, 1.0};
    s.gap.left_wall_end = 95;
    if (x > 0.0f)
      for (int u = 89; u <= 94; ++u) stand(s.fused, u, x);
    return s.validate();
  };
  EXPECT_EQ(past_the_end(2.0f), DoorRejection::kNone);
  EXPECT_EQ(past_the_end(0.0f), DoorRejection::kNone);
  EXPECT_EQ(past_the_end(3.5f), DoorRejection::kNoWall);
  // The other jamb's wall, running on, still shows the door.
  Scene s;
  s.gap.left_wall_dir = {0.0, 1.0};
  s.gap.left_wall_end = 95;
  for (int u = 89; u <= 94; ++u) stand(s.fused, u, 3.5f);
  s.gap.right_wall_dir = {0.0, -1.0};
  EXPECT_EQ(s.validate(), DoorRejection::kNone);
}

TEST(DoorValidation, WhatStandsInThePassagePastTheSillNarrowsTheOpening) {
  // A leaf hinged at the left jamb, open short of square: past the sill it leans over the
  // opening, its end 0.5 m in. Ray-traced columns that end on it narrow the opening from the left.
  const auto seen = [](double leaf_end_y, int every = 1) {
    Scene s;
    s.gap.left_wall_dir = {0.0, 1.0};
    for (int u = s.gap.left_column + 1; u < s.gap.right_column; u += every)
      if (s.fused.y_at(u, 2.5) > leaf_end_y) stand(s.fused, u, 2.5f);
    return validate_doors({s.gap}, s.fused, DoorValidationParams{}, -1.2).front();
  };
  const DoorCandidate open = seen(0.44);  // the leaf stands out 1 cm: what the jambs measured
  EXPECT_EQ(open.rejection, DoorRejection::kNone);
  EXPECT_NEAR(open.door.width_m, 0.9, 0.02);
  const DoorCandidate leaning = seen(0.40);  // 5 cm in: still an ADA door, narrower, its centre moved right
  EXPECT_EQ(leaning.rejection, DoorRejection::kNone);
  EXPECT_NEAR(leaning.door.width_m, 0.85, 0.02);
  EXPECT_LT(leaning.door.centre_m.y(), -0.01);
  EXPECT_EQ(seen(0.30).rejection, DoorRejection::kBlocked);  // 15 cm in: a sixth of the rays stop
  // Seen at a grazing angle the leaf returns in one column of six: the opening's rays are nearly
  // all free, but the few that stop leave 0.75 m clear.
  EXPECT_EQ(seen(0.30, 6).rejection, DoorRejection::kTooNarrow);
}

TEST(DoorValidation, AJambWhereASurfaceCameUnderTheSensorsMinimumRangeIsNoEdge) {
  // The chair's sensor at F's origin looking ahead; a cabinet face 0.40 m in front of it returns
  // only where it lies farther than the 0.35 m minimum range; where it stops, nothing beyond it.
  Scene s;
  s.fused.sensor_origins_vehicle_m = {Eigen::Vector3d::Zero()};
  s.fused.sensor_axes_vehicle = {Eigen::Vector3d::UnitX()};
  s.fused.sensor_min_range_m = {0.35};
  s.gap.left_m = {0.40, 0.45};
  s.gap.right_m = {0.40, -0.45};
  s.gap.left_wall_dir = {0.0, 1.0};
  stand(s.fused, s.gap.left_column, 0.40f);
  stand(s.fused, s.gap.right_column, 0.40f);
  EXPECT_EQ(s.validate(), DoorRejection::kUnseenEdge);
  // Through a doorway the columns inside a jamb see the room beyond.
  for (int u = s.gap.left_column + 1; u <= s.gap.left_column + 3; ++u) stand(s.fused, u, 3.5f);
  for (int u = s.gap.right_column - 3; u < s.gap.right_column; ++u) stand(s.fused, u, 3.5f);
  EXPECT_EQ(s.validate(), DoorRejection::kNone);
  // Or the same jambs 0.6 m out, well past the minimum range: seen edges, room or not.
  Scene far;
  far.fused.sensor_origins_vehicle_m = s.fused.sensor_origins_vehicle_m;
  far.fused.sensor_axes_vehicle = s.fused.sensor_axes_vehicle;
  far.fused.sensor_min_range_m = s.fused.sensor_min_range_m;
  far.gap.left_m = {0.60, 0.45};
  far.gap.right_m = {0.60, -0.45};
  far.gap.left_wall_dir = {0.0, 1.0};
  stand(far.fused, far.gap.left_column, 0.60f);
  EXPECT_EQ(far.validate(), DoorRejection::kNone);
}

TEST(DoorValidation, FurnitureWithTheWallSeenAboveItIsNoJamb) {
  // Two jambs 2 m out; each jamb's column and 20 beyond it: up to `top_m` above the floor (1.2 m
  // below F) they stand at the jamb's depth; above that the columns show `above_x` (0: nothing).
  // Only the left jamb's column and the `low_columns` - 1 next to it are so; the others are a wall's.
  const auto scene = [](double left_top_m, float above_x, int low_columns = 20) {
    Scene s;
    s.gap.left_wall_dir = {0.0, 1.0};
    const auto fill = [&](int u, double top_m) {
      for (int v = 0; v < s.fused.height; ++v) {
        const double height = s.fused.z_at(v, 2.0) + 1.2;
        s.fused.x_m[static_cast<std::size_t>(v * s.fused.width + u)] = height <= top_m ? 2.0f : above_x;
      }
    };
    for (int k = 0; k <= 20; ++k) {
      fill(s.gap.left_column - k, k < low_columns ? left_top_m : 3.0);
      fill(s.gap.right_column + k, 3.0);  // a wall, past the top of the view (2.7 m here)
    }
    return s.validate();
  };
  // A chair's back 0.9 m high, 0.9 m in front of the wall, which shows above it.
  EXPECT_EQ(scene(0.9, 2.9f), DoorRejection::kLowJamb);
  EXPECT_EQ(scene(1.3, 2.9f), DoorRejection::kLowJamb);  // a file cabinet
  // A wall's edge: it rises past the top of the view, so nothing is seen above it.
  EXPECT_EQ(scene(3.0, 2.9f), DoorRejection::kNone);
  // Nothing seen above the low jamb (out of range, or dropped): no evidence either way.
  EXPECT_EQ(scene(0.9, 0.0f), DoorRejection::kNone);
  // Taller than any furniture (a leaf's top, seen from far off, with the room's wall above it).
  EXPECT_EQ(scene(1.9, 3.5f), DoorRejection::kNone);
  // Only in the three columns at the opening (one sensor seeing past a leaf's hinge, where
  // the other sees the leaf): not judged. Farther out, most of the judged columns decide.
  EXPECT_EQ(scene(0.9, 2.9f, 3), DoorRejection::kNone);
  EXPECT_EQ(scene(0.9, 2.9f, 5), DoorRejection::kNone);   // 2 of the 5 judged columns
  EXPECT_EQ(scene(0.9, 2.9f, 6), DoorRejection::kLowJamb);  // 3 of 5
}

TEST(DoorValidation, TheRoomSeenAboveAJambCountsOnlyWhereASensorWouldHaveReturnedTheJamb) {
  // paper_00434 of seed 41: a wall's edge near the middle of I_D, where the two sensors' views meet.
  // The wall's own pixels above 0.7-1.1 m lay in the border of both sensors' images, where a unit
  // returns nothing, and the other sensor's look past the jamb at the room filled F's pixels there,
  // as if the wall ended like a cabinet's top. The left jamb's columns and 20 beyond it: the wall up
  // to 1 m, the room 3 m out above. One sensor at F, looking along x, its image shifted up or down.
  const auto scene = [](bool with_sensor, double sensor_cy_px, int border_px) {
    Scene s;
    s.gap.left_wall_dir = {0.0, 1.0};
    for (int v = 0; v < s.fused.height; ++v) {
      const bool low = s.fused.z_at(v, 2.0) + 1.2 <= 1.0;
      for (int u = s.gap.left_column - 20; u <= s.gap.left_column; ++u) {
        s.fused.x_m[static_cast<std::size_t>(v * s.fused.width + u)] = low ? 2.0f : 3.0f;
      }
      for (int u = s.gap.right_column; u <= s.gap.right_column + 20; ++u) {
        s.fused.x_m[static_cast<std::size_t>(v * s.fused.width + u)] = 2.0f;  // a wall past the top of the view
      }
    }
    if (with_sensor) {
      // F and the sensor 1.2 m above the vehicle frame's floor (the scene's floor_z_F is -1.2).
      s.fused.origin_vehicle_m = {0.0, 0.0, 1.2};
      Eigen::Matrix3d R;  // vehicle to optical frame: x right, y down, z forward
      R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
      SensorView view{Transform3<frame::Sensor, frame::Vehicle>(R, -R * s.fused.origin_vehicle_m), {}};
      view.pinhole.width_px = s.fused.width;
      view.pinhole.height_px = s.fused.height;
      view.pinhole.fx_px = s.fused.fx_px;
      view.pinhole.fy_px = s.fused.fy_px;
      view.pinhole.cx_px = s.fused.cx_px;
      view.pinhole.cy_px = sensor_cy_px;
      view.pinhole.border_px = border_px;
      s.fused.sensor_views.push_back(view);
    }
    return s.validate();
  };
  // No sensor known (F's own rays), or one whose image holds the jamb's depth above 1 m: had a
  // jamb stood there it would have been returned, so the room is seen above something low.
  EXPECT_EQ(scene(false, 0.0, 12), DoorRejection::kLowJamb);
  EXPECT_EQ(scene(true, 119.5, 12), DoorRejection::kLowJamb);
  // Those points in the top 20 rows of the sensor's image (its 12 px border and 8 more), or above
  // it: nothing would have been returned there, so the room seen is no evidence.
  EXPECT_EQ(scene(true, 3.5, 12), DoorRejection::kNone);
  EXPECT_EQ(scene(true, -30.0, 12), DoorRejection::kNone);
  // With no border, the 12 rows past the margin count again.
  EXPECT_EQ(scene(true, 3.5, 0), DoorRejection::kLowJamb);
}

TEST(DoorValidation, ParamsLoadStrictly) {
  DoorValidationParams p;
  ParamReader ok = ParamReader::from_string("fade_columns: 0\nfade_min_depth_m: 3.5\nfade_past_m: 0.4\n", "copilot.yaml");
  load(ok, p);
  ok.finish();
  EXPECT_EQ(p.fade_columns, 0);
  EXPECT_DOUBLE_EQ(p.fade_min_depth_m, 3.5);
  EXPECT_DOUBLE_EQ(p.fade_past_m, 0.4);
  for (const char* bad : {"fade_columns: -1\n", "fade_height_fraction: 0\n", "fade_height_fraction: 1.5\n",
                          "fade_past_m: -0.1\n", "fade_min_depth_m: -1\n", "unseen_edge_columns: 0\n", "min_free_fraction: 2\n"}) {
    DoorValidationParams q;
    ParamReader r = ParamReader::from_string(bad, "copilot.yaml");
    EXPECT_THROW(load(r, q), ParamError) << bad;
  }
}

TEST(DoorValidation, AWallFadingOutOfRangeIsNoJamb) {
  // A jamb 4.3 m out, the wall beside it coming nearer outward (2 cm a column). Where a wall
  // recedes past the sensors' range its column returns less of its height, then nothing: the jamb's
  // column shows a third of the wall's, and nothing lies past it inside the opening (unless
  // `room_x`: the three columns inside see that far). `right`: the same at the right jamb.
  const auto scene = [](int jamb_rows, float step_outward, float jamb_x, bool right = false, float room_x = 0.0f) {
    Scene s;
    const double y = 0.45;
    s.gap.left_m = {jamb_x, y};
    s.gap.right_m = {jamb_x, -y};
    s.gap.left_column = static_cast<int>(std::lround(s.fused.column_of(jamb_x, y)));
    s.gap.right_column = static_cast<int>(std::lround(s.fused.column_of(jamb_x, -y)));
    const int jamb = right ? s.gap.right_column : s.gap.left_column;
    const int outward = right ? 1 : -1;  // image columns away from the opening
    (right ? s.gap.right_wall_dir : s.gap.left_wall_dir) = {0.0, right ? -1.0 : 1.0};
    for (int k = 1; k <= 6; ++k) stand(s.fused, jamb + outward * k, jamb_x + step_outward * static_cast<float>(k));
    for (int v = 120 - jamb_rows / 2; v < 120 + jamb_rows / 2; ++v)
      s.fused.x_m[static_cast<std::size_t>(v * s.fused.width + jamb)] = jamb_x;
    if (room_x > 0.0f)
      for (int k = 1; k <= 3; ++k) stand(s.fused, jamb - outward * k, room_x);
    return s.validate();
  };
  EXPECT_EQ(scene(22, -0.02f, 4.3f), DoorRejection::kFadedWall);
  EXPECT_EQ(scene(22, -0.02f, 4.3f, true), DoorRejection::kFadedWall);
  EXPECT_EQ(scene(240, -0.02f, 4.3f), DoorRejection::kNone);  // the wall's whole height: an edge
  EXPECT_EQ(scene(240, -0.02f, 4.3f, true), DoorRejection::kNone);
  EXPECT_EQ(scene(22, 0.02f, 4.3f), DoorRejection::kNone);    // the wall recedes outward: no fade towards the jamb
  EXPECT_EQ(scene(22, -0.02f, 2.5f), DoorRejection::kNone);   // well inside the range: a short jamb, not a fade
  // The room seen through the opening, well past the jamb: an edge.
  EXPECT_EQ(scene(22, -0.02f, 4.3f, false, 5.5f), DoorRejection::kNone);
  EXPECT_EQ(scene(22, -0.02f, 4.3f, true, 5.5f), DoorRejection::kNone);
}

}  // namespace
}  // namespace copilot
