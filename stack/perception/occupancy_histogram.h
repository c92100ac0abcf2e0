#pragma once
// Doorway boundaries from the occupancy histogram (CoPilot §4.3.2, eq. (5)):
// per column of I_D, the median depth of what stands between the floor and the
// ceiling, the pixels near that median, and the height they add up to; a column
// whose height passes a minimum is an obstacle boundary at the median depth.
// Doorway boundaries are where the boundary steps far (into the opening) and
// back near again: the jambs.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "stack/perception/warp_fuse.h"

namespace copilot {

class ParamReader;

// The door line: the wall face fitted through the boundaries beside both jambs
// (refine_to_door_line). Both detectors hold one, under the key `door_line`.
struct DoorLineParams {
  double run_m{1.2};           // boundaries this far from each jamb take part in the fit
  double tolerance_m{0.03};    // an inlier lies this close to the line ...
  double tolerance_k{0.01};    // ... plus this fraction of its depth
  int min_inliers{12};         // fewer: the gap keeps its jambs from the columns beside it
  double min_run_m{0.15};      // a side supports the line with a run of inliers at least this long
  // A door line faces the chair within this angle (VALIDATE-DOORS takes doors within 45 deg): a
  // leaf swung towards the chair beside the opening, seen from the side at 58 deg, is no door line.
  double max_angle_rad{0.873};  // 50 deg
  // A side's run of inliers runs along the line within this angle (its first to last inlier): a
  // line crossing the wall beside one jamb and the far wall of a corridor behind the other at 40 deg
  // and 12 deg picks up a band-width's run of each, but across it.
  double max_run_angle_rad{0.26};  // 15 deg
  // A run of inliers ends where two in a row lie farther apart than this: a line through the
  // reveals of both jambs, seen across the opening close to the chair, has inliers on both with
  // nothing seen between them but the room past the sensors' range. More than the band between
  // the two sensors' views that a wall close to the chair crosses (about 0.3 m wide at their
  // 0.5 m minimum range, closing 1.2 m out), less than the first pass's narrowest opening.
  double max_run_gap_m{0.5};
  // A leaf swung in (away from the chair) hangs from the wall's far face, at least this far behind
  // the door line (the wall's near face): the thinnest wall expected. A leaf's face fitted behind
  // the line is run on to this depth, not to the line, where the hinge would be.
  double hinge_depth_m{0.10};
};
void load(ParamReader& r, DoorLineParams& p);

// Sparse surfaces: a leaf seen along its length at a grazing angle returns a pixel in a few, all
// at its depth, too little height for any one column; flying pixels scatter in depth. A run of
// columns whose few returns lie at one depth is a surface. Both detectors hold one, under the
// key `sparse_surface`.
struct SparseSurfaceParams {
  int min_returns{10};     // a column's in-band returns, at least (0: the rule is off) ...
  double fraction{0.9};    // ... of which this share lie at its median
  int run_columns{8};      // such columns in a run, each within jump_m of the last ...
  int run_gap{2};          // ... with at most this many others between two of them
};
void load(ParamReader& r, SparseSurfaceParams& p);

// Whether a column with `in_band` returns, `at_median` of them at its median, is coherent.
inline bool coherent_returns(std::size_t at_median, std::size_t in_band, const SparseSurfaceParams& p) {
  return p.min_returns > 0 && at_median >= static_cast<std::size_t>(p.min_returns) &&
         static_cast<double>(at_median) >= p.fraction * static_cast<double>(in_band);
}

struct HistogramParams {
  double floor_height_m{0.10};     // pixels lower than this above the floor are floor
  double ceiling_height_m{1.90};   // and higher than this ceiling, header or lintel
  double depth_tolerance_m{0.04};  // a pixel is "at the median" within this ...
  double depth_tolerance_k{0.02};  // ... plus this fraction of the median
  double min_height_m{0.5};        // accumulated height that makes a column an obstacle boundary ...
  double min_visible_fraction{0.3};  // ... or this share of the floor-to-ceiling band I_D sees at that depth,
                                    // if less (near the chair the view shows less than min_height_m of a wall)
  double max_range_m{4.5};         // farther returns are ignored
  double jump_m{0.35};             // depth step from a jamb into the opening
  int jamb_skip_columns{0};        // columns next to an opening left out when placing the jamb
  int jamb_columns{12};            // the columns beyond those whose near (20th-percentile) depth places the jamb
  double wall_run_m{0.25};         // how far beside a jamb the wall's direction is measured
  double passage_from_m{0.02};     // a boundary between the jambs from this far past the door line (a stop, a leaf) ...
  double passage_depth_m{0.99};    // ... to this far past it (a door leaf) narrows the opening
  double front_from_m{0.05};       // and from this far in front of it (a leaf swung out; casings stand out less)
  DoorLineParams door_line;        // the jambs placed on the wall's fitted line (section door_line)
  SparseSurfaceParams sparse_surface;  // columns made boundaries by coherent returns (section sparse_surface)
};
void load(ParamReader& r, HistogramParams& p);

// One column of I_D: an obstacle boundary at (x, y) in F's ground plane, or none.
struct ColumnBoundary {
  bool valid{false};
  double x_m{0.0};       // forward, F frame
  double y_m{0.0};       // left, F frame
  double height_m{0.0};  // accumulated height at the median depth
  double slope{0.0};     // the column's ray: y = slope * x
  bool sparse{false};    // a sparse surface (add_sparse_runs): a leaf at a grazing angle, never a door's wall
};

// Makes boundaries of the runs of coherent columns (`coherent`, per column, for those short of a
// boundary's height; `median`, per column) that are run_columns long; one or two beside a jamb are
// its edge, pixels mixed with what lies past it, and stay none. Shared by both detectors.
void add_sparse_runs(const FusedDepth& depth, const std::vector<float>& median, const std::vector<bool>& coherent,
                     double jump_m, const SparseSurfaceParams& params, std::vector<ColumnBoundary>& columns);

// The per-frame buffers of occupancy_histogram(), kept by a caller that runs it every frame: no
// allocation once warm.
struct HistogramScratch {
  std::vector<float> column;    // one column's in-band depths
  std::vector<float> rise;      // FusedDepth::rise_per_row()
  std::vector<float> median;    // per column short of a boundary's height: its median depth
  std::vector<bool> coherent;   // ... and whether its returns are coherent (SparseSurfaceParams)
};

// Per column (u = 0 .. width-1). floor_z_F: the floor's height in F (F's origin height, negated).
void occupancy_histogram(const FusedDepth& depth, const HistogramParams& params, double floor_z_F,
                         std::vector<ColumnBoundary>& out, HistogramScratch& scratch);
// The same with buffers of its own (allocated per call).
void occupancy_histogram(const FusedDepth& depth, const HistogramParams& params, double floor_z_F,
                         std::vector<ColumnBoundary>& out);

// A pair of boundaries with an opening between them, before validation.
struct DoorwayGap {
  int left_column{0};   // the near boundary left of the opening (smaller u)
  int right_column{0};  // the near boundary right of it
  Eigen::Vector2d left_m{Eigen::Vector2d::Zero()};   // F ground plane (x forward, y left)
  Eigen::Vector2d right_m{Eigen::Vector2d::Zero()};
  // Where the boundaries run beside each jamb (unit vectors pointing away from the
  // opening; zero if too little was seen): along the wall for a doorway.
  Eigen::Vector2d left_wall_dir{Eigen::Vector2d::Zero()};
  Eigen::Vector2d right_wall_dir{Eigen::Vector2d::Zero()};
  // The column of the last boundary of that run (within wall_run_m of the jamb), or -1: past it,
  // validation asks whether the wall ends there (the near end of a corridor's side wall).
  int left_wall_end{-1};
  int right_wall_end{-1};
};

// The openings in a row of column boundaries: runs of columns without a
// boundary, or with one farther than both sides by more than jump_m; then,
// walking across from a jamb with a depth step on one side only, up to the
// first boundary jump_m nearer than the deepest seen through the opening (a
// leaf swung in along the other jamb recedes from it without a step). Each
// jamb's lateral position is where the last column before the opening meets
// it; its depth is the near (20th-percentile) depth of the jamb_columns
// columns beside it: seen at an angle, the doorway's reveal shows there, behind
// the wall face that is the door plane.
std::vector<DoorwayGap> find_gaps(const std::vector<ColumnBoundary>& columns, const HistogramParams& params);

// Narrows a gap to its clear opening: a boundary seen between the jambs that
// stands in the passage (from from_m to depth_m past the door line, e.g. a leaf
// swung in), or in front of the door line (from front_m to depth_m towards the
// chair, a leaf swung out), moves the jamb on its side of the middle to the
// boundary's projection on the door line, and that jamb's column to its column.
// A surface is two neighbouring columns, or one where it is a jamb's reveal seen at
// a slant from afar: solid, within a wall's thickness past the line, and within
// a few columns and 10 cm along the line of the jamb. Shared by both detectors.
void narrow_to_clear_opening(DoorwayGap& gap, const std::vector<ColumnBoundary>& columns, double from_m,
                             double depth_m, double front_m);

// Moves a gap's jambs onto the door line: the line (RANSAC, then least squares)
// that most boundaries beside the opening lie on, within run_m of either jamb:
// the wall face. Each jamb becomes the first boundary on the line
// walking away from the opening (past a reveal seen at an angle, or a leaf
// swung either way at its hinge), projected onto it; a side with none keeps its
// edge column, its boundary projected onto the line. A gap with too
// few boundaries on one line, or a line more than max_angle_rad (50 deg) from facing the chair,
// is left as it is. True if both jambs end on the line (each side had a boundary
// on it). Sparse boundaries take no part (a leaf at a grazing angle is no wall). Shared by both detectors.
bool refine_to_door_line(DoorwayGap& gap, const std::vector<ColumnBoundary>& columns, const DoorLineParams& params);

// The direction the boundaries run beside a jamb: from `from` to the farthest
// valid boundary within run_m of it, walking from column `edge` by `step` (+-1);
// zero if none lies farther than half of run_m, or fewer than five lie within
// it. `end_column` (optional): the column of the last valid boundary within
// run_m on that walk, -1 if none. Sparse boundaries (a leaf at a grazing angle) are no wall:
// skipped. The walk skips a lone boundary past the run once it has found two within it, and,
// first, a look past the jamb's own column (its stop or reveal) to the room behind.
// Shared by both detectors.
Eigen::Vector2d wall_direction(const std::vector<ColumnBoundary>& columns, int edge, int step,
                               const Eigen::Vector2d& from, double run_m, int* end_column = nullptr);

}  // namespace copilot
