#include "stack/core/rng.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace copilot {
namespace {

std::vector<double> draw(Rng rng, int n) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (auto& x : v) x = u(rng);
  return v;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(RngFor, SameSeedAndNameGiveSameSequence) {
  EXPECT_EQ(draw(rng_for(42, "left_sensor.noise"), 1000), draw(rng_for(42, "left_sensor.noise"), 1000));
}

TEST(RngFor, StreamKeyIsStableAcrossBuilds) {
  // Pinned to values computed by an independent (Python) implementation of the
  // documented SplitMix64/FNV-1a mix: a change here changes every recorded episode.
  EXPECT_EQ(stream_key(42, "left_sensor.noise"), 0xc996c8bf1bd6e9edULL);
  EXPECT_EQ(stream_key(0, ""), 0xf2b00dd545995d54ULL);
  EXPECT_NE(stream_key(1, "a"), stream_key(1, "b"));
  EXPECT_NE(stream_key(1, "a"), stream_key(2, "a"));
  const std::uint64_t first = rng_for(7, "bus")();
  EXPECT_EQ(first, rng_for(7, "bus")());
}

TEST(RngFor, DifferentNamesOrSeedsGiveIndependentStreams) {
  const int n = 20000;
  const auto a = draw(rng_for(42, "left_sensor.noise"), n);
  const auto b = draw(rng_for(42, "right_sensor.noise"), n);
  const auto c = draw(rng_for(43, "left_sensor.noise"), n);
  const auto d = draw(rng_for(42, "left_sensor.noisf"), n);  // one character apart
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
  // Uncorrelated: |r| within ~4 standard errors (1/sqrt(n) = 0.007) of zero.
  EXPECT_LT(std::abs(correlation(a, b)), 0.03);
  EXPECT_LT(std::abs(correlation(a, c)), 0.03);
  EXPECT_LT(std::abs(correlation(a, d)), 0.03);
  // Shifted by one: no lagged copy of one stream inside another.
  std::vector<double> b_shift(b.begin() + 1, b.end());
  std::vector<double> a_trim(a.begin(), a.end() - 1);
  EXPECT_LT(std::abs(correlation(a_trim, b_shift)), 0.03);
}

TEST(RngFor, DrawsAreUniform) {
  const auto v = draw(rng_for(5, "uniformity"), 100000);
  std::vector<int> bins(10, 0);
  for (double x : v) ++bins[static_cast<std::size_t>(x * 10)];
  for (int count : bins) EXPECT_NEAR(count, 10000, 400);  // ~4 sigma (sigma = 95)
}

}  // namespace
}  // namespace copilot
