#pragma once
// `copilot-sim eval-detection`: renders scenarios from several chair poses,
// runs the stack's door detection on both sensors' frames, and scores it
// against the scenario's ground truth (CoPilot §4 evaluation).

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "sim/sensor/structured_light_model.h"
#include "stack/core/chair_model.h"
#include "stack/perception/depth_lut.h"
#include "stack/perception/door_validation.h"
#include "stack/perception/occupancy_histogram.h"
#include "worlds/scenario.h"

namespace copilot::sim {

// Which boundary detector feeds VALIDATE-DOORS.
enum class Detector { kHistogram, kFeatures };
// "histogram" or "features"; throws std::invalid_argument naming `flag` and the allowed values.
Detector parse_detector(const std::string& name, const std::string& flag = "--detector");
const char* name(Detector d);

struct EvalDetectionParams {
  Detector detector{Detector::kHistogram};
  HistogramParams histogram;       // the stack's sections `histogram` and `validation` (copilot --config)
  DoorValidationParams validation;
  std::vector<double> approach_fractions{1.0, 0.7, 0.45};  // poses: the start pose scaled towards the door
  double min_distance_m{1.0};  // poses whose door distance lies in [min, max] count towards recall
  double max_distance_m{3.0};
  double match_m{0.3};         // a detection this close to the true opening is the right door
  // A door counts as visible when each jamb edge, and the wall for this far
  // beyond it, are in some sensor's view over most of their height: a jamb is
  // a depth step, seen only with something beside it (0: the edge alone).
  double wall_beside_m{0.15};
  StructuredLightParams sensor;
  // The perception's depth LUTs, one per chair sensor (calibrate_simulated_chair), or empty: raw depth.
  std::vector<std::optional<DepthLut>> luts;
  // If set, a top-down picture of every missed or wrong pose goes here: the world, the chair,
  // each column's boundary, and every opening found with why it was rejected.
  std::string pictures_dir;
  double picture_error_m{0.05};  // ... and of every found door whose width or centre is off by more than this, or yaw by 5 deg
};

struct PoseResult {
  std::string scenario;
  double distance_m{0.0};      // chair origin to the true door centre
  bool in_range{false};        // distance within [min, max]
  bool visible{false};         // both jambs (at 0.3-1.5 m height) are inside some sensor's image
  double relative_yaw_rad{0.0};  // the true door normal against the chair's heading
  bool expected{false};        // a passable door exists (positives)
  bool detected{false};        // the stack reported a door
  bool correct{false};         // ... and it is the true opening
  double width_error_m{0.0};   // detected - true clear width
  double centre_error_m{0.0};  // ground-plane distance to the true centre
  double yaw_error_rad{0.0};   // detected - true door normal yaw
  std::string why;             // when nothing was detected: "no opening" or the openings' rejections
};

// A correct detection is the right door by its centre (within 0.3 m); the summary also counts those
// whose width is within this.
inline constexpr double kWidthWithin_m = 0.05;

struct EvalSummary {
  int poses{0};
  int positives_in_range{0};  // visible, passable doors within the distance range and +-45 deg
  int true_positives{0};
  int true_positives_within_width{0};  // of those, the width within kWidthWithin_m (a door found by its centre can be far off in width)
  int false_positives{0};   // a door where there is none, or the wrong opening
  int negatives{0};
  int negatives_offered{0}; // poses on impassable scenes where a door was reported
  double median_width_error_m{0.0};
  double median_centre_error_m{0.0};
  double median_yaw_error_rad{0.0};
  double recall() const { return positives_in_range ? static_cast<double>(true_positives) / positives_in_range : 0.0; }
  double recall_within_width() const {
    return positives_in_range ? static_cast<double>(true_positives_within_width) / positives_in_range : 0.0;
  }
};

std::vector<PoseResult> evaluate_detection(const std::vector<worlds::Scenario>& scenarios, const ChairModel& chair,
                                           const EvalDetectionParams& params);
EvalSummary summarize(const std::vector<PoseResult>& results);
void write_eval_json(std::ostream& out, const EvalSummary& s, const std::vector<PoseResult>& results);

}  // namespace copilot::sim
