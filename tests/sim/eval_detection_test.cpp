// eval-detection's summary: what counts towards recall, the width tail, false positives and
// offers on impassable scenes.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/eval_detection.h"
#include "tests/support/sim_fixtures.h"
#include "worlds/generator.h"

namespace copilot::sim {
namespace {

PoseResult positive(bool correct, double width_error_m) {
  PoseResult r;
  r.in_range = r.visible = r.expected = true;
  r.detected = r.correct = correct;
  r.width_error_m = width_error_m;
  return r;
}

TEST(EvalDetectionSummary, CountsTheDoorsFoundAndThoseFoundWithTheirWidth) {
  std::vector<PoseResult> results = {positive(true, 0.004), positive(true, -0.049), positive(true, 0.094),
                                     positive(true, -0.2), positive(false, 0.0)};
  PoseResult far_off = positive(true, 0.3);  // out of range: neither recall nor its width count
  far_off.in_range = false;
  results.push_back(far_off);
  PoseResult wrong = positive(false, 0.0);  // a door reported, but not this one
  wrong.detected = true;
  results.push_back(wrong);
  PoseResult offered;  // an impassable gap offered
  offered.detected = true;
  results.push_back(offered);

  const EvalSummary s = summarize(results);
  EXPECT_EQ(s.poses, 8);
  EXPECT_EQ(s.positives_in_range, 6);
  EXPECT_EQ(s.true_positives, 4);
  EXPECT_EQ(s.true_positives_within_width, 2);  // 0.4 cm and 4.9 cm; not 9.4 cm nor 20 cm
  EXPECT_DOUBLE_EQ(s.recall(), 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.recall_within_width(), 2.0 / 6.0);
  EXPECT_EQ(s.false_positives, 2);
  EXPECT_EQ(s.negatives, 1);
  EXPECT_EQ(s.negatives_offered, 1);

  std::ostringstream json;
  write_eval_json(json, s, results);
  EXPECT_NE(json.str().find("\"true_positives_within_width\": 2"), std::string::npos) << json.str();
  EXPECT_NE(json.str().find("\"width_within_m\": 0.05"), std::string::npos);
}

TEST(EvalDetectionSummary, NothingToFindIsNoRecall) {
  const EvalSummary s = summarize({});
  EXPECT_EQ(s.recall(), 0.0);
  EXPECT_EQ(s.recall_within_width(), 0.0);
}

// The width and height in a PNG file's header, or {0, 0} if it is none.
std::array<unsigned, 2> png_size(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 24> h{};
  if (!in.read(reinterpret_cast<char*>(h.data()), h.size())) return {0, 0};
  const std::array<unsigned char, 8> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(signature.begin(), signature.end(), h.begin()) || std::string(h.begin() + 12, h.begin() + 16) != "IHDR")
    return {0, 0};
  const auto be32 = [&](std::size_t i) {
    return static_cast<unsigned>(h[i]) << 24 | static_cast<unsigned>(h[i + 1]) << 16 | static_cast<unsigned>(h[i + 2]) << 8 | h[i + 3];
  };
  return {be32(16), be32(20)};
}

TEST(EvalDetection, PicturesEveryPoseAskedForWithEitherDetector) {
  // picture_error_m < 0: every door found is drawn, as a badly measured one would be. (What the
  // pictures show, the detector's own boundaries, is for the eye.)
  const std::vector<worlds::Scenario> scenes = {worlds::generate_scenario(worlds::Profile::kPaper, 2, 0)};
  for (const Detector d : {Detector::kHistogram, Detector::kFeatures}) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("copilot_eval_pictures_" + std::string(name(d)) + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    EvalDetectionParams params;
    params.detector = d;
    params.pictures_dir = dir.string();
    params.picture_error_m = -1.0;
    const std::vector<PoseResult> results = evaluate_detection(scenes, copilot::testing::test_chair(), params);
    int drawn = 0;
    for (std::size_t k = 0; k < results.size(); ++k) {
      if (!results[k].correct) continue;  // the right door found: drawn at any error
      const std::string stem = (dir / (scenes[0].name + "_" + std::to_string(k))).string();
      for (const std::string& path : {stem + ".png", stem + "_fused.png"}) {
        const auto [w, h] = png_size(path);
        EXPECT_GT(w, 100u) << name(d) << ": " << path;
        EXPECT_GT(h, 100u) << name(d) << ": " << path;
      }
      ++drawn;
    }
    EXPECT_GT(drawn, 0) << name(d) << ": no door found to draw";
    std::filesystem::remove_all(dir);
  }
}

}  // namespace
}  // namespace copilot::sim
