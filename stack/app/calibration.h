#pragma once
// `copilot-calibrate`: the intrinsic calibration of CoPilot §4.1 at the edge:
// a folder of flat-wall captures with tape-measured distances (captures.yaml,
// as `copilot-sim wall-capture` or a real rig writes it) -> per-pixel LUTs,
// and the before/after error report (the paper's Fig. 2).

#include <string>
#include <vector>

#include "stack/core/depth_intrinsics.h"
#include "stack/perception/depth_lut.h"
#include "stack/perception/wall_plane.h"

namespace copilot {

class ParamReader;

struct CaptureEntry {
  std::string file;       // depth PNG (mm), relative to the folder
  double distance_m{0.0}; // tape-measured perpendicular distance from the optical centre to the wall
  double tilt_deg{0.0};
  int frame{0};
};

struct CaptureSet {
  std::string dir;
  std::string sensor;  // the sensor's link name on the chair
  std::string serial;
  std::string preset;  // informational (simulated captures)
  int width_px{0};
  int height_px{0};
  std::vector<CaptureEntry> captures;
};
void load(ParamReader& r, CaptureEntry& c);
void load(ParamReader& r, CaptureSet& s);

// Reads DIR/captures.yaml strictly; throws ParamError (file, line, key) or std::runtime_error.
CaptureSet load_capture_set(const std::string& dir);

// Reads every capture: its depth frame, the wall's orientation by RANSAC on its
// points (least-squares refined on the inliers) and its offset from the tape
// measure. Throws naming the bad capture (size, "plane not found").
std::vector<WallCapture> read_wall_captures(const CaptureSet& set, const DepthIntrinsics& intrinsics,
                                            const WallPlaneParams& plane = {});
// The same for frames in memory (entries[k] describes frames[k]; `where` names them in errors).
std::vector<WallCapture> wall_captures(std::vector<DepthImage> frames, const std::vector<CaptureEntry>& entries,
                                       const DepthIntrinsics& intrinsics, const WallPlaneParams& plane = {},
                                       const std::string& where = "captures");

// `copilot-calibrate align`: one frame's wall plane and how far the optical
// axis is from square to it. The turn is in the sensor's native image axes
// (x right, y down): turning by turn_right_deg and tilting by tilt_down_deg
// squares it. found == false (error says why) where no plane holds.
struct AlignReading {
  bool found{false};
  std::string error;
  WallPlane plane;
  double angle_deg{0.0};       // optical axis to wall normal
  double turn_right_deg{0.0};  // about the image's y axis, + = towards image +x
  double tilt_down_deg{0.0};   // about the image's x axis, + = towards image +y
  bool aligned{false};         // angle_deg <= the tolerance
};
AlignReading align_reading(const DepthImage& depth, const DepthIntrinsics& intrinsics, double tolerance_deg = 1.0,
                           const WallPlaneParams& plane = {});
// "angle 0.62 deg  ALIGNED  (...)", "angle 3.10 deg  turn right 3.08 deg, tilt down 0.31 deg  (...)" or "no wall  (...)".
std::string format_align_line(const AlignReading& reading);

// Per distance: the mean |error| of the per-pixel mean depth against the wall,
// and the mean per-pixel standard deviation over frames (the paper's Fig. 2).
struct DepthErrorRow {
  double distance_m{0.0};
  double mean_abs_error_m{0.0};
  double std_m{0.0};
  int frames{0};
};
std::vector<DepthErrorRow> depth_errors(const std::vector<WallCapture>& captures, const DepthIntrinsics& intrinsics,
                                        const DepthLut* lut);

// A PNG with both curves before and after correction.
void draw_calibration_report(const std::vector<DepthErrorRow>& before, const std::vector<DepthErrorRow>& after,
                             const std::string& title, const std::string& path);

}  // namespace copilot
