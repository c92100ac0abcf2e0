# What urdf/copilot_chair.urdf cannot say: drive-train resolution and the depth
# sensors' intrinsics, keyed by the name of each sensor's optical-frame link.
# Loaded strictly (unknown keys are errors); see stack/core/chair_model.h.

drive:
  encoder_ticks_per_rev: 4096     # quadrature counts per drive-wheel revolution

sensors:
  left_depth_optical:
    model: carmine-1.09
    serial: "1206240137"          # seeds the unit's own distortion pattern in simulation
    width_px: 640
    height_px: 480
    hfov_deg: 57.5                # along the image rows (native landscape); vertical once rolled
    vfov_deg: 45.0
    baseline_m: 0.075             # projector to IR camera
    border_px: 12                 # no depth this close to the image's edges (the measured unit)
    rate_hz: 30.0
    min_range_m: 0.35
    max_range_m: 4.0
  right_depth_optical:
    model: carmine-1.09
    serial: "1206240212"
    width_px: 640
    height_px: 480
    hfov_deg: 57.5
    vfov_deg: 45.0
    baseline_m: 0.075
    border_px: 12
    rate_hz: 30.0
    min_range_m: 0.35
    max_range_m: 4.0
