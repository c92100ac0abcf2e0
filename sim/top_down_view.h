#pragma once
// Top-down pictures of a world: parts coloured by material, the doorway's clear
// opening, the chair's footprint, driven paths, contacts and pedestrians.
// Page up is world +x (through the door), page left is +y, as if seen from above
// behind the approaching chair.

#include <memory>
#include <string>
#include <vector>

#include "stack/core/polygon.h"
#include "stack/perception/warp_fuse.h"
#include "worlds/scenario.h"
#include "worlds/world_geometry.h"

namespace copilot::sim {

struct Rgb {
  unsigned char r, g, b;
};

class TopDownView {
 public:
  // A canvas covering `region` (world metres) at px_per_m, plus a margin.
  TopDownView(const AxisBox2& region, double px_per_m);
  ~TopDownView();
  TopDownView(const TopDownView&) = delete;
  TopDownView& operator=(const TopDownView&) = delete;

  // The region a scenario's picture should cover: its parts, the chair start,
  // pedestrian paths, clamped to a sensible size.
  static AxisBox2 region_for(const worlds::Scenario& s, const worlds::WorldGeometry& g);

  void draw_world(const worlds::Scenario& s, const worlds::WorldGeometry& g);
  void draw_polygon(const Polygon2& p_world, Rgb fill, Rgb edge, double alpha);
  void draw_path(const std::vector<Eigen::Vector2d>& path_world, Rgb colour, int thickness_px = 2);
  void draw_marker(const Eigen::Vector2d& p_world, Rgb colour, const std::string& label);
  void draw_arrow(const Eigen::Vector2d& from_world, const Eigen::Vector2d& to_world, Rgb colour);
  void caption(const std::string& text);

  // Writes a PNG; throws std::runtime_error naming the path if it cannot.
  void write_png(const std::string& path) const;

 private:
  struct Canvas;
  std::unique_ptr<Canvas> canvas_;
};

// I_D in false colour (near red, far blue, black where nothing was seen), doubled in size, with a white
// column through each jamb (vehicle frame) that falls inside it. Nothing is written for an empty image;
// throws std::runtime_error naming the path if it cannot be written.
void write_fused_image(const FusedDepth& fused, const std::vector<Eigen::Vector2d>& jambs_vehicle,
                       const std::string& path);

// The chair footprint at (x, y, yaw) in the world.
Polygon2 footprint_at(const Polygon2& footprint_vehicle, double x_m, double y_m, double yaw_rad);

}  // namespace copilot::sim
