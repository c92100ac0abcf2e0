#pragma once
// The costmap's view of one fused frame: per column of I_D, the nearest
// obstacle-band return (enough pixels agreeing, so one flying pixel does not
// mark a cell) ends a ray; a column without one is seen free as far as its
// farthest returns agree (so one stray far pixel does not clear what stands in
// front of it). Rays start at the sensor that saw the pixel.

#include "stack/mapping/costmap.h"
#include "stack/perception/warp_fuse.h"

namespace copilot {

class ParamReader;

struct ObstacleScanParams {
  double min_height_m{0.05};   // above the floor: lower returns are floor
  double max_height_m{1.90};   // the chair's height with its user, plus headroom
  int min_pixels{3};           // in-band pixels within depth_window_m of the nearest that make a hit
  double depth_window_m{0.05};
  double max_range_m{4.0};     // farther returns are neither marked nor cleared to
  int column_step{1};          // every column_step-th column of I_D becomes a ray
};
void load(ParamReader& r, ObstacleScanParams& p);

// floor_z_F: the floor's height in F (minus F's origin height above the floor).
void obstacle_scan(const FusedDepth& depth, double floor_z_F, const ObstacleScanParams& params, ObstacleScan& out);

}  // namespace copilot
