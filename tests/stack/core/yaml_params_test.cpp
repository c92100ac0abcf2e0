#include "stack/core/yaml_params.h"

#include <gtest/gtest.h>

#include <fstream>

namespace copilot {
namespace {

struct Tracker {
  int min_hits{3};        // detections before a door is offered
  double gate_m{0.25};    // association gate
};
void load(ParamReader& r, Tracker& t) {
  r.field("min_hits", t.min_hits);
  r.field("gate_m", t.gate_m);
  r.ensure(t.min_hits >= 1, "min_hits", "must be at least 1");
}

enum class Detector { kHistogram, kFeatures };

struct Pedestrian {
  double speed_mps{1.2};
  Eigen::Vector2d start_m{0, 0};
};
void load(ParamReader& r, Pedestrian& p) {
  r.field("speed_mps", p.speed_mps, Presence::kRequired);
  r.field("start_m", p.start_m);
}

struct Params {
  double min_width_m{0.82};
  double max_width_m{1.62};
  bool enabled{true};
  std::string name{"default"};
  std::uint64_t seed{0};
  std::vector<double> depths_m;
  Detector detector{Detector::kHistogram};
  Tracker tracker;
  std::vector<Pedestrian> pedestrians;
};
void load(ParamReader& r, Params& p) {
  r.field("min_width_m", p.min_width_m, Presence::kRequired);
  r.field("max_width_m", p.max_width_m);
  r.field("enabled", p.enabled);
  r.field("name", p.name);
  r.field("seed", p.seed);
  r.field("depths_m", p.depths_m);
  r.choice("detector", p.detector, {{"histogram", Detector::kHistogram}, {"features", Detector::kFeatures}});
  r.section("tracker", p.tracker);
  r.list("pedestrians", p.pedestrians);
}

Params parse(const std::string& text) { return load_params_string<Params>(text, "test.yaml"); }

// Runs parse() and returns the error, failing the test if none was thrown.
ParamError parse_error(const std::string& text) {
  try {
    parse(text);
  } catch (const ParamError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return ParamError("", 0, "", "");
}

TEST(YamlParams, LoadsEveryTypeAndKeepsDefaults) {
  const Params p = parse(
      "min_width_m: 0.9\n"
      "enabled: false\n"
      "name: corridor\n"
      "seed: 18446744073709551615\n"
      "depths_m: [0.5, 1.0, 1.5]\n"
      "detector: features\n"
      "tracker:\n"
      "  min_hits: 5\n"
      "pedestrians:\n"
      "  - {speed_mps: 0.8, start_m: [1, 2]}\n"
      "  - speed_mps: 1.5\n");
  EXPECT_DOUBLE_EQ(p.min_width_m, 0.9);
  EXPECT_DOUBLE_EQ(p.max_width_m, 1.62);  // default kept
  EXPECT_FALSE(p.enabled);
  EXPECT_EQ(p.name, "corridor");
  EXPECT_EQ(p.seed, 18446744073709551615ULL);
  EXPECT_EQ(p.depths_m, (std::vector<double>{0.5, 1.0, 1.5}));
  EXPECT_EQ(p.detector, Detector::kFeatures);
  EXPECT_EQ(p.tracker.min_hits, 5);
  EXPECT_DOUBLE_EQ(p.tracker.gate_m, 0.25);
  ASSERT_EQ(p.pedestrians.size(), 2u);
  EXPECT_DOUBLE_EQ(p.pedestrians[0].start_m.y(), 2.0);
  EXPECT_DOUBLE_EQ(p.pedestrians[1].speed_mps, 1.5);
}

TEST(YamlParams, UnknownKeyNamesFileLineAndKey) {
  const ParamError e = parse_error("min_width_m: 0.9\nmax_widht_m: 1.5\n");
  EXPECT_EQ(e.file(), "test.yaml");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.key(), "max_widht_m");
  EXPECT_NE(std::string(e.what()).find("test.yaml:2: max_widht_m: unknown key"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("max_width_m"), std::string::npos) << "should list the known keys";
}

TEST(YamlParams, UnknownNestedKeyHasFullPath) {
  const ParamError e = parse_error("min_width_m: 0.9\ntracker:\n  min_hits: 2\n  gate: 0.3\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "tracker.gate");
}

TEST(YamlParams, MissingRequiredKey) {
  const ParamError e = parse_error("max_width_m: 1.5\n");
  EXPECT_EQ(e.key(), "min_width_m");
  EXPECT_NE(std::string(e.what()).find("missing required key"), std::string::npos);
  const ParamError in_list = parse_error("min_width_m: 1\npedestrians:\n  - {start_m: [0, 0]}\n");
  EXPECT_EQ(in_list.key(), "pedestrians[0].speed_mps");
  EXPECT_EQ(in_list.line(), 3);
}

TEST(YamlParams, MistypedValues) {
  struct Case {
    const char* text;
    const char* key;
    int line;
    const char* expected;
  };
  const Case cases[] = {
      {"min_width_m: wide\n", "min_width_m", 1, "expected a number, got 'wide'"},
      {"min_width_m: 1\nenabled: maybe\n", "enabled", 2, "expected true or false"},
      {"min_width_m: 1\nseed: -3\n", "seed", 2, "expected an unsigned integer"},
      {"min_width_m: 1\ntracker:\n  min_hits: 2.5\n", "tracker.min_hits", 3, "expected an integer"},
      {"min_width_m: [1, 2]\n", "min_width_m", 1, "expected a number, got a list"},
      {"min_width_m: 1\ndepths_m: 3\n", "depths_m", 2, "expected a list of numbers"},
      {"min_width_m: 1\ndepths_m: [1, x]\n", "depths_m", 2, "expected a number, got 'x'"},
      {"min_width_m: 1\ntracker: 3\n", "tracker", 2, "expected a map"},
      {"min_width_m: 1\ndetector: lidar\n", "detector", 2, "one of histogram, features"},
      {"min_width_m: 1\npedestrians:\n  - {speed_mps: 1, start_m: [1]}\n", "pedestrians[0].start_m", 3,
       "expected a list of 2 numbers"},
      {"min_width_m: .nan\n", "min_width_m", 1, "finite"},
      {"min_width_m: 1\nname: {a: 1}\n", "name", 2, "expected a string, got a map"},
  };
  for (const auto& c : cases) {
    const ParamError e = parse_error(c.text);
    EXPECT_EQ(e.key(), c.key) << c.text;
    EXPECT_EQ(e.line(), c.line) << c.text;
    EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << c.text << " -> " << e.what();
  }
}

TEST(YamlParams, RangeCheckNamesKey) {
  const ParamError e = parse_error("min_width_m: 1\ntracker:\n  min_hits: 0\n");
  EXPECT_EQ(e.key(), "tracker.min_hits");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("must be at least 1"), std::string::npos);
}

TEST(YamlParams, DuplicateKeyAndSyntaxErrorAndTopLevelType) {
  const ParamError dup = parse_error("min_width_m: 1\nmin_width_m: 2\n");
  EXPECT_EQ(dup.line(), 2);
  EXPECT_NE(std::string(dup.what()).find("duplicate key"), std::string::npos);
  const ParamError syntax = parse_error("min_width_m: 1\ntracker: [1, 2\n");
  EXPECT_GT(syntax.line(), 1);
  EXPECT_NE(std::string(syntax.what()).find("not valid YAML"), std::string::npos);
  const ParamError top = parse_error("- 1\n- 2\n");
  EXPECT_NE(std::string(top.what()).find("expected a map of keys at the top"), std::string::npos);
}

TEST(YamlParams, MissingFileIsNamed) {
  try {
    load_params_file<Params>("/nonexistent/params.yaml");
    FAIL() << "expected an error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/params.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(YamlParams, LoadsFromFile) {
  const std::string path = ::testing::TempDir() + "/params_ok.yaml";
  std::ofstream(path) << "min_width_m: 0.85\ntracker: {gate_m: 0.4}\n";
  const Params p = load_params_file<Params>(path);
  EXPECT_DOUBLE_EQ(p.min_width_m, 0.85);
  EXPECT_DOUBLE_EQ(p.tracker.gate_m, 0.4);
}

}  // namespace
}  // namespace copilot
