#include "sim/demand_script.h"

#include <gtest/gtest.h>

namespace copilot::sim {
namespace {

TEST(DemandScript, RowsHoldUntilTheNext) {
  const DemandScript s = parse_demand_script("# comment\nt_s,left,right,send\n0,0.1,0.2\n1.5,-0.3,0.3,1\n3,0,0,0\n", "d.csv");
  ASSERT_EQ(s.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(s.at(1.0).left, 0.1);
  EXPECT_DOUBLE_EQ(s.at(1.5).left, -0.3);
  EXPECT_TRUE(s.at(2.0).send);
  EXPECT_FALSE(s.at(10.0).send);
  EXPECT_DOUBLE_EQ(s.end_s(), 3.0);
}

TEST(DemandScript, BadRowsNameTheLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"0,0.1\n", "d.csv:1: 2 fields"},
      {"0,0.1,0.2\n1,fast,0.2\n", "d.csv:2: left 'fast' is not a number"},
      {"0,1.5,0\n", "d.csv:1: demands must be in [-1, 1]"},
      {"1,0,0\n0.5,0,0\n", "d.csv:2: t_s must not decrease"},
      {"0,0,0,2\n", "d.csv:1: send must be 0 or 1"},
      {"-1,0,0\n", "t_s must be >= 0"},
      {"# nothing\n", "d.csv: no demand rows"},
  };
  for (const auto& [text, expected] : cases) {
    try {
      parse_demand_script(text, "d.csv");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << text << " -> " << e.what();
    }
  }
}

}  // namespace
}  // namespace copilot::sim
