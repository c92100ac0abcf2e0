// eval-detection's summary: what counts towards recall, the width tail, false positives and
// offers on impassable scenes.

#include <gtest/gtest.h>

#include <sstream>

#include "sim/eval_detection.h"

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

}  // namespace
}  // namespace copilot::sim
