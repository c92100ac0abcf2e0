#pragma once
// The structured-light depth sensor model: turns what the camera sees
// (RenderedView) into the depth frame a Primesense Carmine 1.09 would give.
//
// Presets: "ideal" (true depth, rounded to mm), "quadratic" (only the axial
// noise |dz| ~ z^2 |dd| of CoPilot §4.1), "carmine-1.09" (every artefact below,
// the default). Each artefact can be switched off and scaled:
//   disparity d = f b / z with Gaussian noise (sigma_z = k z^2, Khoshelham &
//   Elberink's Kinect fit, partly spatially correlated as measured on real
//   frames), quantised to 1/8 px, back to depth; lateral jitter and flying
//   pixels at depth discontinuities; projector shadows; no return below the
//   minimum range, growing dropout beyond the nominal range up to the maximum;
//   per-unit irregular distortion (the measured Redwood model, or a smooth
//   pattern seeded by the unit's serial); dark surfaces, specular surfaces and
//   grazing incidence drop returns; glass returns nothing (or what is behind
//   it, decided when rendering).
// Output: uint16 mm, 0 = no return. Deterministic in (seed, sensor, frame index).

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sim/render/depth_renderer.h"
#include "stack/core/depth_image.h"
#include "stack/core/depth_intrinsics.h"

namespace copilot {
class ParamReader;
}

namespace copilot::sim {

enum class DistortionModel { kNone, kRedwood, kSynthetic };

struct StructuredLightParams {
  std::string preset{"carmine-1.09"};
  // Axial noise: total sigma_z = noise_k * z^2 (m), quantisation included.
  bool noise{true};
  double noise_k{1.43e-3};
  double noise_scale{1.0};
  double noise_correlation{0.6};     // share of the disparity noise variance that is spatially smooth
  double correlation_length_px{16.0};
  bool quantize{true};
  double subpixel_steps{8.0};        // disparity quantised to 1/subpixel_steps px
  // Edges: where neighbouring depths differ by more than edge_threshold_m + edge_threshold_k * z.
  bool edges{true};
  double edge_threshold_m{0.04};
  double edge_threshold_k{0.03};
  double jitter_probability{0.35};   // take the depth across the edge (lateral jitter of the boundary)
  double flying_probability{0.2};    // a mixed depth between the two sides
  double edge_hole_probability{0.2}; // no return at the edge
  double edge_scale{1.0};
  bool shadows{true};                // projector shadows (needs the projector pass)
  // Range.
  bool range{true};
  double min_range_m{0.35};
  double nominal_range_m{1.4};
  double max_range_m{4.0};
  double far_dropout{0.05};          // extra dropout probability reached at max_range_m, linear from nominal
  // Irregular distortion.
  DistortionModel distortion{DistortionModel::kRedwood};
  double distortion_scale{1.0};
  double synthetic_amplitude_per_m{0.004};  // synthetic pattern RMS, per metre of depth
  std::string redwood_path;          // empty: the copy in sim/sensor/data
  // Surfaces.
  bool materials{true};
  double dark_dropout{0.5};          // at 1 m, growing with depth
  double specular_dropout{0.6};      // unless seen head-on
  bool grazing{true};
  double grazing_start_deg{65.0};    // dropout starts ...
  double grazing_full_deg{82.0};     // ... and is total here
  double base_dropout{0.08};         // holes inside surfaces (real frames: 7-12 %)
  double dropout_scale{1.0};         // scales every dropout probability
  double projector_baseline_m{0.075};
  // Fast mode: the image is rendered and modelled at this fraction of the sensor's native
  // resolution (0.5: QVGA for a VGA unit) and replicated up to it; disparity steps, noise and
  // correlation stay in native pixels, so the model is the same where the stack samples it
  // (it fuses every 2nd pixel). 1 = native, the reference.
  double resolution_scale{1.0};
};

// The named preset; throws std::invalid_argument naming it if unknown.
StructuredLightParams structured_light_preset(std::string_view name);
// Reads `preset` first, then any field as an override.
void load(ParamReader& r, StructuredLightParams& p);

class StructuredLightSensor {
 public:
  // seed: the scenario seed; name: the sensor (link) name, for the random streams;
  // serial: the unit's serial, which seeds the synthetic distortion pattern.
  // Throws std::runtime_error if the Redwood model cannot be read.
  StructuredLightSensor(const DepthIntrinsics& intrinsics, const StructuredLightParams& params, std::uint64_t seed,
                        const std::string& name);
  ~StructuredLightSensor();
  StructuredLightSensor(const StructuredLightSensor&) = delete;
  StructuredLightSensor& operator=(const StructuredLightSensor&) = delete;

  const StructuredLightParams& params() const { return params_; }
  // The axial noise the model aims for at depth z (m): noise_k * noise_scale * z^2
  // (quantisation included; 0 with noise off).
  double axial_sigma_m(double z_m) const;
  // The standard deviation of the output at depth z: the axial noise with the
  // 1 mm storage step (1/12 mm^2) added in quadrature; what a flat wall shows.
  double sigma_z_m(double z_m) const;
  // The depth multiplier of the unit's distortion at pixel (u, v) and depth z (1 = none, 0 = no data).
  double distortion(int u, int v, double z_m) const;

  // Converts one rendered view into a depth frame.
  void apply(const RenderedView& view, std::uint64_t frame_index, double stamp_s, DepthImage& out);

  struct Tables;

 private:
  DepthIntrinsics intr_;
  StructuredLightParams params_;
  std::uint64_t seed_;
  std::string name_;
  std::unique_ptr<Tables> tables_;
};

}  // namespace copilot::sim
