// VALIDATE-DOORS' wall rule (CoPilot §4.3.3) on hand-made gaps: an opening needs
// a wall along the door line beside a jamb, or, where the other jamb is cut off
// by the image edge, a leaf swung towards the chair.

#include "stack/perception/door_validation.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace copilot
