#pragma once
// The simulated calibration rig (CoPilot §4.1): a unit on a tripod 1.5 m up,
// squared to a flat matte wall (its optical axis along the wall normal, turned
// by tilt_deg about the vertical), frames taken at tape-measured distances.
// What `copilot-sim wall-capture` writes to disk, and what the closed loop uses
// to calibrate each simulated unit as its real counterpart would be before use.

#include <cstdint>
#include <optional>
#include <vector>

#include "sim/sensor/structured_light_model.h"
#include "stack/core/chair_model.h"
#include "stack/core/depth_image.h"
#include "stack/perception/depth_lut.h"

namespace copilot::sim {

// `frames` frames of the wall at distance_m (frame indices first_frame, first_frame + 1, ...).
std::vector<DepthImage> capture_wall(const SensorMount& mount, const StructuredLightParams& params, std::uint64_t seed,
                                     double distance_m, double tilt_deg, int frames, std::uint64_t first_frame);

struct CalibrationPlan {
  std::vector<double> distances_m{0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  int frames_per_wall{6};
  std::uint64_t seed{0xCA1B};  // the rig's noise seed (not the scenario's: a unit is calibrated once)
};

// The unit's LUT as `copilot-calibrate intrinsic` makes it from the rig's captures: each
// wall's orientation by RANSAC, its offset from the tape. Throws std::runtime_error naming a bad capture.
DepthLut calibrate_simulated_unit(const SensorMount& mount, const StructuredLightParams& params,
                                  const CalibrationPlan& plan = {});
// One LUT per chair sensor, in chair.sensors order (Copilot's constructor takes them so).
std::vector<std::optional<DepthLut>> calibrate_simulated_chair(const ChairModel& chair, const StructuredLightParams& params,
                                                               const CalibrationPlan& plan = {});

}  // namespace copilot::sim
