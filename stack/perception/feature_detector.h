#pragma once
// Doorway boundaries from image features (CoPilot §4.3.1, eq. (4)): the
// horizontal depth gradient of I_D, thresholded into depth discontinuities;
// per column, only the discontinuities whose near side lies at the column's
// median depth (the median-depth mask), summed with each pixel's metric height
// (eq. (4)): a column whose sum passes a minimum is a vertical boundary, a jamb.
// The near side tells the opening's side (a left jamb has the opening to its
// right). Harris corners of the ground-plane occupancy histogram H(x, y)
// (in-band points binned on the floor plane) confirm the jambs: a weaker edge
// column counts when a corner maps back onto it, and each gap records which
// jambs a corner confirms. The output is the histogram detector's:
// per-column ColumnBoundary and DoorwayGap, for validate_doors() unchanged.

#include <vector>

#include <Eigen/Core>

#include "stack/perception/occupancy_histogram.h"
#include "stack/perception/warp_fuse.h"

namespace copilot {

class ParamReader;

struct FeatureParams {
  double floor_height_m{0.10};        // pixels lower than this above the floor are floor
  double ceiling_height_m{1.90};      // and higher than this ceiling, header or lintel
  double max_range_m{4.5};            // farther returns (and none) are "far" for the gradient
  double discontinuity_m{0.20};       // a depth step larger than this ...
  double discontinuity_k{0.05};       // ... plus this fraction of the near depth is a discontinuity
  int bridge_px{3};                   // the gradient skips up to this many no-return pixels
  double depth_tolerance_m{0.04};     // median-depth mask: within this ...
  double depth_tolerance_k{0.02};     // ... plus this fraction of the column's median
  double min_surface_height_m{0.3};   // a column's median surface needs this much height to count ...
  double min_visible_fraction{0.3};   // ... or this share of the floor-to-ceiling band I_D sees at its depth, if less
  double min_edge_height_m{0.45};     // eq. (4) sum that makes a boundary column on its own
  double weak_edge_fraction{0.4};     // of min_edge_height_m: enough where a Harris corner confirms
  double jump_m{0.35};                // what is seen through an opening lies this much behind both jambs
  bool surface_closes{true};          // a jamb with no edge across the opening (or whose closing edge lies
                                      // jump_m deeper) pairs with the first surface near the door line there
  int jamb_columns{12};               // columns beside a jamb whose near (20th-percentile) depth places it
  double wall_run_m{0.25};            // how far beside a jamb the wall's direction is measured
  double passage_from_m{0.02};        // a surface between the jambs from this far past the door line (a stop, a leaf) ...
  double passage_depth_m{0.99};       // ... to this far past it (a door leaf) narrows the opening
  double front_from_m{0.05};          // and from this far in front of it (a leaf swung out; casings stand out less)
  DoorLineParams door_line;           // the jambs placed on the wall's fitted line (section door_line)
  SparseSurfaceParams sparse_surface;  // columns made surfaces by coherent returns (section sparse_surface)
  // H(x, y): the ground-plane occupancy histogram for the Harris corners.
  double cell_m{0.05};                // cell size
  double grid_depth_m{4.5};           // x from 0 to this (F frame)
  double grid_half_width_m{3.0};      // y within +- this
  double cell_full_height_m{0.5};     // a cell holding this much height reads as fully occupied
  int harris_block_size{3};           // cv::cornerHarris neighbourhood (cells)
  int harris_aperture{3};             // its Sobel aperture
  double harris_k{0.04};              // its k
  double min_corner_response{0.02};   // a corner's response, relative to an ideal L corner of full cells
  double corner_match_m{0.15};        // a corner this close (ground plane) to a jamb, weak or strong, confirms it
};
void load(ParamReader& r, FeatureParams& p);

// A Harris corner of H(x, y), in F's ground plane, and the I_D column through it.
struct GroundCorner {
  Eigen::Vector2d xy_m{Eigen::Vector2d::Zero()};
  double column{0.0};    // may lie off the image
  double response{0.0};  // relative to an ideal corner (see min_corner_response)
};

// The feature detector's per-frame output.
struct FeatureBoundaries {
  // Per column: the median surface (as the histogram's boundary), for the wall beside a jamb.
  std::vector<ColumnBoundary> columns;
  std::vector<double> left_edge_m;   // eq. (4) sums, per column: jamb with the opening to its right ...
  std::vector<double> right_edge_m;  // ... and to its left
  std::vector<GroundCorner> corners;
  std::vector<DoorwayGap> gaps;
  std::vector<int> confirmed_jambs;  // per gap: how many of its jambs (0-2) a corner confirms
};

// Runs the detector on one fused image. Keeps its buffers between calls (no
// per-frame allocation once warm). floor_z_F: the floor's height in F.
class FeatureDetector {
 public:
  explicit FeatureDetector(const FeatureParams& params = {});
  const FeatureBoundaries& detect(const FusedDepth& depth, double floor_z_F);
  const FeatureBoundaries& result() const { return out_; }
  const FeatureParams& params() const { return params_; }

 private:
  void column_surfaces(const FusedDepth& d, double floor_z_F);
  void edge_sums(const FusedDepth& d, double floor_z_F);
  void harris_corners(const FusedDepth& d, double floor_z_F);
  void pair_gaps(const FusedDepth& d);

  FeatureParams params_;
  double reference_;  // Harris response of an ideal corner (see min_corner_response)
  FeatureBoundaries out_;
  std::vector<float> median_;  // per column, 0 where none
  std::vector<float> tol_;
  std::vector<bool> sparse_;  // per column: too little height, but coherent returns (SparseSurfaceParams)
  std::vector<float> scratch_;
  std::vector<float> grid_;      // H(x, y), row-major: rows along x, columns along y
  std::vector<float> response_;  // cornerHarris of it
  std::vector<bool> right_used_;  // per right jamb of a frame: a gap closed on it
};

}  // namespace copilot
