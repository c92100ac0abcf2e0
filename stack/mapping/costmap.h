#pragma once
// The rolling 2D costmap (CoPilot §5.1): a square grid in the odometry frame,
// kept centred on the chair, whose cells are unknown, free or occupied. Cells
// are marked where obstacle-band returns end a ray and cleared along the ray
// before them (log-odds, so one noisy ray neither makes nor erases an
// obstacle). Costs come from the distance to the nearest occupied cell: lethal
// where the chair's footprint - the URDF polygon, never a circle - would touch
// an obstacle, decaying exponentially with distance elsewhere.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "stack/core/polygon.h"
#include "stack/core/pose.h"

namespace copilot {

class ParamReader;

struct CostmapParams {
  double size_m{8.0};             // side of the square grid
  double resolution_m{0.05};      // cell side
  double max_range_m{4.0};        // rays are clipped to this (marking and clearing)
  double recenter_m{0.5};         // the grid rolls once the chair is this far from its centre
  double margin_m{0.03};          // the footprint is lethal this close to an occupied cell
  double decay_m{0.25};           // cost = exp(-(d - margin) / decay) beyond the margin
  int hit_weight{2};              // log-odds added by a ray ending in a cell
  int miss_weight{1};             // ... removed by a ray passing through it
  int max_log_odds{6};            // clamp (so a moved obstacle clears in a few frames)
  int min_log_odds{-4};
  int occupied_log_odds{3};       // a cell is occupied from this log-odds on: two hits (one stray return is not)
  // Cells under the chair (one cell inside the footprint's outline) are set free
  // at every scan: the chair stands there, so nothing else can. This forgets a
  // pedestrian who walked through the sensors' near blind zone, which no ray can clear.
  bool clear_under_footprint{true};
  // A cell hit in graze_min_hits scans (a surface seen steadily, not a few stray returns) is
  // cleared only by a ray that passes within graze_m of where it was last hit: a ray grazing a
  // thin obstacle's edge (a door leaf seen end-on, 4.5 cm) crosses its 5 cm cell without
  // touching it. graze_m = 0: any ray through a cell clears it.
  double graze_m{0.02};
  int graze_min_hits{10};
  // ... and never by a ray nearer its sensor than blind_m. A depth sensor returns nothing
  // nearer than its minimum range (0.35 m for a Carmine 1.09), so it cannot see whether such a
  // surface is still there, and its rays passing a few millimetres beside it (a door leaf's end
  // or face, seen edge-on as the chair swings past) are within the error of their own geometry.
  // 0: no blind zone.
  double blind_m{0.35};
};
void load(ParamReader& r, CostmapParams& p);

enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

// One ray of an obstacle scan, in the vehicle frame: from the sensor that saw it
// (origin_m) to end_m; hit = an obstacle ends it (else the space up to end_m was
// seen free). Tracing from the real sensor, not a virtual centre between two,
// keeps a ray from clearing what only the other sensor's line of sight passed.
struct ScanRay {
  Eigen::Vector2d origin_m{Eigen::Vector2d::Zero()};
  Eigen::Vector2d end_m{Eigen::Vector2d::Zero()};
  bool hit{false};
};
struct ObstacleScan {
  std::vector<ScanRay> rays;
};

class RollingCostmap {
 public:
  RollingCostmap(const CostmapParams& params, const Polygon2& footprint_vehicle);

  // Rolls the grid (whole cells) so that it stays centred near p_odom; cells
  // that enter are unknown.
  void recenter(const Eigen::Vector2d& p_odom);
  // Marks and clears one scan taken at pose T_odom_vehicle (and, with
  // clear_under_footprint, the cells under the chair there), then refresh()es the
  // distance field. Recenters first. Hits are marked before any ray clears, and a
  // ray never clears a cell another ray of the same scan ends in: a thin obstacle
  // seen at a grazing angle (a door leaf edge-on) is not wiped by the rays passing it.
  void update(const ObstacleScan& scan, const Transform2<frame::Odom, frame::Vehicle>& T_odom_vehicle);
  // Sets one cell directly (tests, synthetic maps); call refresh() afterwards.
  void set_occupied(const Eigen::Vector2d& p_odom, bool occupied);
  // What the stack infers but has not seen (the committed door's jambs, a leaf's unseen end): the
  // cells under these points (odometry frame) count as occupied, in the distance field and
  // cell_state(), until the next call replaces them. Scans neither mark nor clear them, and the
  // cells' own states are kept. Refreshes the distance field if the set changed.
  void set_presumed(const std::vector<Eigen::Vector2d>& points_odom);
  void clear();
  // The distance field follows the cell states: recomputed when next read (the planner reads
  // it at 10 Hz, scans arrive at 30 Hz), and only if an occupied cell changed.
  void refresh();

  CellState state_at(const Eigen::Vector2d& p_odom) const;
  // Distance from p to the nearest occupied cell's centre (size_m if none; 0 off the grid's edge).
  double distance_m(const Eigen::Vector2d& p_odom) const;
  // Point cost in [0, 1]: 1 within the margin of an obstacle, exp decay beyond.
  double cost_at(const Eigen::Vector2d& p_odom) const;

  // The footprint placed at pose: true if its outline comes within margin_m of
  // an occupied cell (lethal). The outline is sampled every half cell; an
  // obstacle wholly inside the footprint is not seen (a trajectory started
  // clear cannot get one there without crossing the outline).
  bool footprint_collides(const Transform2<frame::Odom, frame::Vehicle>& pose) const;
  // The highest point cost on the footprint's outline at pose (1 = lethal).
  double footprint_cost(const Transform2<frame::Odom, frame::Vehicle>& pose) const;
  // Smallest distance from the outline to an occupied cell (clearance), m.
  double footprint_clearance_m(const Transform2<frame::Odom, frame::Vehicle>& pose) const;
  // Where the surfaces near the footprint placed at pose were seen: for each occupied cell whose
  // last hit (a cell set directly: where it was set) lies within within_m of the footprint polygon,
  // that point (odometry frame); and the presumed points (set_presumed) within within_m. The
  // distance field runs from cell centre to cell centre, so at contact its clearance is several
  // centimetres off either way, and it does not change while the outline slides along a cell.
  std::vector<Eigen::Vector2d> surface_points_near(const Transform2<frame::Odom, frame::Vehicle>& pose, double within_m) const;
  // The exact distance from the footprint polygon at pose to the nearest of points (odometry
  // frame), 0 if one is inside it; infinity if there are none.
  double footprint_distance_m(const Transform2<frame::Odom, frame::Vehicle>& pose, const std::vector<Eigen::Vector2d>& points) const;
  // Whether one of points is nearer the footprint polygon at pose than d (or inside it): the same
  // test, stopping at the first, and skipping the points the footprint's bounding box is that far from.
  bool footprint_within_m(const Transform2<frame::Odom, frame::Vehicle>& pose, const std::vector<Eigen::Vector2d>& points, double d) const;

  const CostmapParams& params() const { return params_; }
  int cells() const { return n_; }
  Eigen::Vector2d origin_m() const { return origin_m_; }  // odom coordinates of cell (0, 0)'s corner
  Eigen::Vector2d centre_m() const { return origin_m_ + Eigen::Vector2d::Constant(0.5 * n_ * params_.resolution_m); }
  CellState cell_state(int ix, int iy) const;
  const std::vector<Eigen::Vector2d>& outline_samples() const { return outline_; }  // vehicle frame

 private:
  struct RayEnd {
    int x0, y0, x, y;
    bool hit;
    Eigen::Vector2f from, to;  // the ray in continuous cell coordinates
  };
  int index(int ix, int iy) const { return iy * n_ + ix; }
  // From the footprint polygon to q (vehicle frame): 0 inside it.
  double footprint_distance_vehicle_m(const Eigen::Vector2d& q) const;
  bool seen_occupied(std::size_t i) const { return seen_[i] && log_odds_[i] >= params_.occupied_log_odds; }
  bool occupied(std::size_t i) const { return presumed_[i] || seen_occupied(i); }
  void mark_presumed();  // presumed_ from presumed_m_ on the grid as it lies now
  bool cell_of(const Eigen::Vector2d& p, int& ix, int& iy) const;
  void trace(const RayEnd& ray);
  void mark(int x, int y);

  CostmapParams params_;
  int n_{0};
  Eigen::Vector2d origin_m_{Eigen::Vector2d::Zero()};
  std::vector<std::int8_t> log_odds_;
  std::vector<std::uint8_t> seen_;
  std::vector<Eigen::Vector2d> presumed_m_;  // set_presumed()'s points, odometry frame
  std::vector<std::uint8_t> presumed_;       // ... their cells
  std::vector<std::uint32_t> hit_stamp_;  // the scan that last hit each cell (misses skip this scan's hits)
  std::vector<Eigen::Vector2f> hit_at_;   // where in its cell (0..1, 0..1) each cell was last hit
  std::vector<std::uint8_t> hits_;        // scans that hit each cell since it was last free (saturating)
  std::uint32_t scan_{0};
  std::vector<RayEnd> ends_;  // reused per scan
  // The distance field, computed on demand (const readers): stale after refresh(); its input
  // mask now, and at the last distance transform.
  const float* field() const;
  mutable bool field_stale_{true};
  mutable std::vector<float> distance_m_;
  mutable std::vector<std::uint8_t> free_mask_, transformed_mask_;
  Polygon2 footprint_;                  // vehicle frame
  AxisBox2 footprint_box_;              // its bounds
  std::vector<Eigen::Vector2d> outline_;
  std::vector<float> outline_x_, outline_y_;  // outline_ as floats, padded to a multiple of 8 (footprint_clearance_m)
  std::vector<Eigen::Vector2d> under_;  // vehicle frame: points a cell or more inside the footprint, every half cell
};

}  // namespace copilot
