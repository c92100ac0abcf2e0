#pragma once
// The driving aid as one object (DESIGN.md "Data flow"): the same code steps
// lockstep in the simulator, in the `copilot` process over the bridge, and on
// a chair. step() takes the time, the depth frames that arrived since the last
// call and the bus frames received; it returns the frames to send. It never
// throws and never blocks: a bad frame is counted and dropped, and any failure
// inside stops the chair (STOPPED, reason fault) and is reported on DISPLAY.

#include <linux/can.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "stack/app/obstacle_scan.h"
#include "stack/control/shared_control.h"
#include "stack/control/velocity_pid.h"
#include "stack/core/chair_model.h"
#include "stack/io/bridge.h"
#include "stack/io/can_bus.h"
#include "stack/io/chair_protocol.h"
#include "stack/mapping/costmap.h"
#include "stack/mapping/odometry.h"
#include "stack/perception/depth_lut.h"
#include "stack/perception/door_tracker.h"
#include "stack/perception/door_validation.h"
#include "stack/perception/occupancy_histogram.h"
#include "stack/perception/warp_fuse.h"
#include "stack/planning/door_path.h"
#include "stack/planning/local_planner.h"

namespace copilot {

class ParamReader;

struct CopilotConfig {
  FusedImageParams fused;
  HistogramParams histogram;
  DoorValidationParams validation;
  DoorTrackerParams tracker;
  ObstacleScanParams obstacles;
  CostmapParams costmap;
  DoorPathParams path;
  LocalPlannerParams planner;
  RouteGuideParams route;
  VelocityControlParams velocity;
  SharedControlParams shared;
  double control_period_s{0.01};    // MOTOR_DEMAND rate (100 Hz)
  double planning_period_s{0.1};    // local planner rate (10 Hz)
  double display_period_s{0.1};     // DISPLAY is sent on change and at this period
  double heartbeat_period_s{0.1};
  double frame_max_age_s{0.1};      // a sensor's frame older than the newest by this is not fused
  double commit_distance_m{3.0};    // within this of the door the committed door is kept when the tracker loses it
                                    // (up close the jambs leave the view, and a detour may turn them out of it;
                                    // the costmap still guards the path)
  // A leaf seen swung towards the chair at a jamb of the committed door runs on, where nothing has
  // been seen, as far from its hinge as the opening is wide: up close the chair's sensors see
  // neither its end (under their minimum range, or beside them) nor whether it is there.
  bool presume_leaf{true};
  double goal_tolerance_m{0.05};    // G reached when this close along the normal
  int blocked_cycles{2};            // consecutive planning cycles without a trajectory that mean "blocked"
};
void load(ParamReader& r, CopilotConfig& c);
// Reads a whole configuration file (every key checked; see config/copilot.yaml).
CopilotConfig load_copilot_config(const std::string& path);

// What the stack is doing, for logs, records and tests.
struct CopilotStatus {
  SharedControlOutput control;
  std::optional<TrackedDoor> door;           // the tracker's door (odometry frame)
  std::optional<DoorPath> path;              // the committed door's path while traversing
  std::optional<DoorDetection> last_detection;
  PlanResult plan;
  Transform2<frame::Odom, frame::Vehicle> pose;
  WheelDemand demand;
  std::uint64_t frames_fused{0};
  std::uint64_t frames_rejected{0};          // wrong size or LUT mismatch
  std::uint64_t bus_errors{0};               // CAN frames dropped by the receiver
  std::uint64_t plans{0};
  bool detour{false};                        // the planner steers by the route guide this cycle
};

class Copilot {
 public:
  // luts: one per sensor in chair.sensors order, or empty for none.
  Copilot(const ChairModel& chair, const CopilotConfig& config, std::vector<std::optional<DepthLut>> luts = {});

  // frames: one entry per chair sensor (chair.sensors order), nullptr where no
  // new frame arrived; stamps in the same clock as t_s.
  std::vector<can_frame> step(double t_s, const std::vector<const DepthImage*>& frames, const std::vector<bus::TimedFrame>& rx);

  const CopilotStatus& status() const { return status_; }
  const RollingCostmap& costmap() const { return costmap_; }
  const FusedDepth& fused() const { return fused_; }
  const ChairModel& chair() const { return chair_; }
  const CopilotConfig& config() const { return config_; }
  // State, door icon and the committed door for the simulator's bookkeeping (the bridge's telemetry).
  bus::BridgeTelemetry telemetry() const;
  // The frames this step sends when the process stops: zero demand, drive released.
  std::vector<can_frame> stop_frames();

 private:
  void receive(const std::vector<bus::TimedFrame>& rx);
  void perceive(double t_s, const std::vector<const DepthImage*>& frames);
  void plan(double t_s);
  void presume_leaves(const Eigen::Vector2d& along_door);
  void control(double t_s, std::vector<can_frame>& tx);

  const ChairModel& chair_;
  CopilotConfig config_;
  WarpFuse fuse_;
  FusedDepth fused_;
  std::vector<ColumnBoundary> columns_;
  HistogramScratch histogram_scratch_;
  ObstacleScan scan_;
  DoorTracker tracker_;
  RollingCostmap costmap_;
  std::vector<Eigen::Vector2d> presumed_;  // this cycle's presumed jamb and leaf points (plan), reused
  DiffDriveOdometry odometry_;
  LocalPlanner planner_;
  RouteGuide guide_;
  VelocityController velocity_;
  SharedControl shared_;
  bus::FrameReceiver receiver_;
  bus::FrameEncoder encoder_;
  CopilotStatus status_;

  std::vector<DepthImage> latest_;        // per sensor: the newest frame (raw; the LUT is applied as it is fused)
  std::vector<bool> have_;
  std::vector<const DepthImage*> fuse_inputs_;  // the frames fresh enough to fuse
  double joystick_x_{0}, joystick_y_{0}, joystick_t_{-1e9};
  bool head_array_mode_{false};
  bool pads_[3]{false, false, false};     // back, left, right
  double pad_down_t_[3]{0, 0, 0};
  bool traverse_pressed_{false}, tapped_{false}, pad_pressed_{false};
  double sensors_t_{-1e9}, encoders_t_{-1e9};
  std::optional<TrackedDoor> committed_;
  double offered_width_m_{0.0};  // committed_'s width when its track was first offered (a leaf's length)
  bool resumable_{false};  // committed_ is a stopped traversal's door, offered again while it is near
  int blocked_{0};
  bool fault_{false};
  double next_control_t_{-1e9}, next_plan_t_{-1e9}, next_display_t_{-1e9}, next_heartbeat_t_{-1e9};
  bus::Display last_display_{};
  bool display_sent_{false};
};

}  // namespace copilot
