// copilot-bench end to end: a tiny regression in two worker processes, its
// files, resuming, the --min-success gate, and the report opened in a real
// headless browser (Debian's chromium).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/regression.h"
#include "bench/report.h"

namespace copilot::bench {
namespace {

namespace fs = std::filesystem;

struct Shell {
  int status{-1};
  std::string output;
};
Shell sh(const std::string& cmd) {
  Shell r;
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[512];
  while (fgets(buf, sizeof buf, pipe)) r.output += buf;
  const int st = pclose(pipe);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}
const std::string kBench = COPILOT_BINARY_DIR "/bench/copilot-bench";

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CopilotBench, RunsResumesGatesAndReports) {
  const fs::path out = fs::path(::testing::TempDir()) / "bench_run";
  fs::remove_all(out);
  const std::string base = kBench + " run --profile negatives --count 3 --seed 5 --jobs 2 --fast-depth --quiet --out " + out.string();
  Shell r = sh(base);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("episodes           3"), std::string::npos) << r.output;
  const auto results = read_results((out / "results.jsonl").string());
  ASSERT_EQ(results.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(results[static_cast<std::size_t>(i)].value("index", -1), i);  // merged in index order
    EXPECT_EQ(results[static_cast<std::size_t>(i)].value("contacts", -1), 0);
  }
  const auto summary = nlohmann::json::parse(read(out / "summary.json"));
  EXPECT_EQ(summary.value("episodes", 0), 3);
  EXPECT_EQ(summary.value("collisions", -1), 0);
  EXPECT_EQ(summary.value("calibration", ""), "sim");  // the default: the stack runs on calibrated units
  EXPECT_TRUE(fs::exists(out / "report.html"));
  for (const auto& e : fs::directory_iterator(out)) EXPECT_EQ(e.path().filename().string().rfind("results.part-", 0), std::string::npos);

  // Resume: a longer run of the same profile only runs the new episode.
  r = sh(kBench + " run --profile negatives --count 4 --seed 5 --jobs 1 --fast-depth --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resuming: 3 episodes"), std::string::npos) << r.output;
  EXPECT_EQ(read_results((out / "results.jsonl").string()).size(), 4u);

  // Another profile into the same folder is refused, naming the folder's run.
  r = sh(kBench + " run --profile paper --count 1 --quiet --out " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("'negatives' run"), std::string::npos) << r.output;
}

TEST(CopilotBench, MinSuccessGatesTheExitStatus) {
  const fs::path out = fs::path(::testing::TempDir()) / "bench_gate";
  fs::remove_all(out);
  // Every depth frame dropped: the door is never offered, nothing succeeds.
  const Shell r = sh(kBench + " run --profile paper --count 1 --seed 2 --fast-depth --quiet --no-record --faults depth_drop=1 "
                   "--min-success 0.5 --out " + out.string());
  EXPECT_EQ(r.status, 4) << r.output;
  EXPECT_NE(r.output.find("below --min-success"), std::string::npos) << r.output;
  const auto results = read_results((out / "results.jsonl").string());
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(results[0].value("outcome", ""), "never_detected");
}

TEST(CopilotBench, BadFlagsAreNamed) {
  const struct {
    std::string args, expect;
  } cases[] = {
      {"run --out /tmp/x --shard 3/2", "--shard '3/2'"},
      {"run --out /tmp/x --shard a", "--shard 'a'"},
      {"run --out /tmp/x --faults bogus=1", "unknown key 'bogus'"},
      {"run --out /tmp/x --faults depth_drop=2", "depth_drop: must be in [0, 1]"},
      {"run --out /tmp/x --faults depth_drop", "expected KEY=VALUE"},
      {"run --out /tmp/x --profile nope", "--profile 'nope'"},
      {"sweep --out /tmp/x --param noise_scale", "expected KEY=V1,V2"},
      {"run --out /tmp/x --calibration factory", "--calibration: factory not in {sim,none}"},
  };
  for (const auto& c : cases) {
    const Shell r = sh(kBench + " " + c.args);
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.args << "\n" << r.output;
  }
}

TEST(ReportHtml, OpensInAHeadlessBrowserOffline) {
  if (sh("command -v chromium").status != 0) GTEST_SKIP() << "chromium is not installed (./dev deps installs it)";
  // A report from made-up results: what matters here is that a real browser renders it.
  std::vector<nlohmann::json> results;
  for (int i = 0; i < 12; ++i) {
    results.push_back({{"scenario", "paper_" + std::to_string(i)}, {"index", i}, {"outcome", i == 3 ? "collision" : "success"},
                       {"passable", true}, {"clear_width_m", 0.82 + 0.05 * i}, {"start_x_m", -2.0 - 0.1 * i},
                       {"start_y_m", 0.1 * (i - 6)}, {"start_yaw_deg", 5.0 * (i - 6)}, {"detection_distance_m", 2.0 + 0.1 * i},
                       {"time_to_traverse_s", 10.0}, {"min_clearance_m", 0.1}, {"contacts", i == 3 ? 1 : 0},
                       {"record", i == 3 ? "records/paper_3" : ""}, {"detail", "x"}});
  }
  const Summary s = summarize(results);
  EXPECT_EQ(s.successes, 11);
  EXPECT_EQ(s.collisions, 1);
  EXPECT_GT(s.ci_low, 0.6);
  EXPECT_LT(s.ci_high, 1.0);
  const fs::path html = fs::path(::testing::TempDir()) / "report_test.html";
  write_report_html(html.string(), "report test", results, s, {SweepCurve{"noise_scale", {{"1", s}, {"2", s}}}});
  const std::string page = read(html);
  EXPECT_EQ(page.find("http://"), page.find("http://www.w3.org/2000/svg"));  // nothing fetched from the network
  EXPECT_EQ(page.find("https://"), std::string::npos);
  const Shell r = sh("timeout 60 chromium --headless --no-sandbox --disable-gpu --dump-dom file://" + html.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("id=\"success-rate\""), std::string::npos) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("91.7 %"), std::string::npos);
  EXPECT_NE(r.output.find("records/paper_3/top_down.png"), std::string::npos);
  EXPECT_NE(r.output.find("Success against noise_scale"), std::string::npos);

  std::size_t svgs = 0;
  for (std::size_t at = r.output.find("<svg"); at != std::string::npos; at = r.output.find("<svg", at + 1)) ++svgs;
  EXPECT_GE(svgs, 7u);
}

}  // namespace
}  // namespace copilot::bench
