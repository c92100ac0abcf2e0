// add_sparse_runs(): which coherent columns become sparse boundaries (on synthetic per-column
// medians; no rendering).

#include <gtest/gtest.h>

#include <vector>

#include "stack/perception/occupancy_histogram.h"

namespace copilot {
namespace {

struct Columns {
  FusedDepth depth;
  std::vector<float> median;
  std::vector<bool> coherent;
  std::vector<ColumnBoundary> out;

  explicit Columns(int width) : median(static_cast<std::size_t>(width), 0.0f), coherent(static_cast<std::size_t>(width), false),
                                out(static_cast<std::size_t>(width)) {
    depth.width = width;
    depth.height = 10;
    depth.fx_px = depth.fy_px = 100.0;
    depth.cx_px = width / 2.0;
    depth.cy_px = 5.0;
  }
  void set(int from, int to, float x) {  // columns [from, to) coherent at depth x
    for (int u = from; u < to; ++u) {
      median[static_cast<std::size_t>(u)] = x;
      coherent[static_cast<std::size_t>(u)] = true;
    }
  }
  void run(const SparseSurfaceParams& p = {}) { add_sparse_runs(depth, median, coherent, 0.35, p, out); }
  int sparse_count() const {
    int n = 0;
    for (const auto& c : out) n += (c.valid && c.sparse) ? 1 : 0;
    return n;
  }
};

TEST(SparseSurface, ARunOfCoherentColumnsIsABoundaryAtTheirDepths) {
  Columns c(40);
  c.set(10, 22, 1.0f);
  c.run();
  EXPECT_EQ(c.sparse_count(), 12);
  const ColumnBoundary& b = c.out[15];
  EXPECT_TRUE(b.valid && b.sparse);
  EXPECT_FLOAT_EQ(static_cast<float>(b.x_m), 1.0f);
  EXPECT_NEAR(b.y_m, c.depth.y_at(15, 1.0), 1e-12);
  EXPECT_FALSE(c.out[9].valid);
  EXPECT_FALSE(c.out[22].valid);
}

TEST(SparseSurface, AShortRunIsAJambsMixedEdgeNotASurface) {
  Columns c(40);
  c.set(10, 17, 1.0f);  // seven: one short of run_columns
  c.run();
  EXPECT_EQ(c.sparse_count(), 0);
  SparseSurfaceParams seven;
  seven.run_columns = 7;
  c.run(seven);
  EXPECT_EQ(c.sparse_count(), 7);
}

TEST(SparseSurface, AColumnFarFromTheRunIsNoMemberOfIt) {
  // Twelve coherent columns at 1 m with one at 3 m among them: the run goes on past it (it counts as
  // a gap), and it stays none.
  Columns c(40);
  c.set(10, 22, 1.0f);
  c.set(16, 17, 3.0f);
  c.run();
  EXPECT_FALSE(c.out[16].valid);
  EXPECT_EQ(c.sparse_count(), 11);
}

TEST(SparseSurface, MoreThanRunGapOtherColumnsEndARunAndADenseBoundaryStaysAsItIs) {
  Columns c(60);
  c.set(5, 10, 1.0f);
  c.set(12, 17, 1.0f);  // two columns between: one run of ten, one of them a boundary already
  c.set(30, 35, 2.0f);
  c.set(38, 42, 2.0f);  // three between: two runs of five and four, neither a surface
  c.out[7].valid = true;  // a boundary already: kept, not marked sparse
  c.out[7].x_m = 0.5;
  c.run();
  EXPECT_EQ(c.sparse_count(), 9);
  EXPECT_FALSE(c.out[7].sparse);
  EXPECT_DOUBLE_EQ(c.out[7].x_m, 0.5);
  EXPECT_FALSE(c.out[32].valid);
  SparseSurfaceParams off;
  off.min_returns = 0;
  EXPECT_FALSE(coherent_returns(50, 50, off));
  EXPECT_TRUE(coherent_returns(10, 11, SparseSurfaceParams{}));
  EXPECT_FALSE(coherent_returns(9, 9, SparseSurfaceParams{}));
  EXPECT_FALSE(coherent_returns(10, 12, SparseSurfaceParams{}));
}

}  // namespace
}  // namespace copilot
