#include "stack/io/loopback_bus.h"

#include <gtest/gtest.h>

#include <cmath>

#include "stack/core/yaml_params.h"
#include "stack/io/chair_protocol.h"

namespace copilot::bus {
namespace {

can_frame numbered(std::uint32_t i) {
  can_frame f{};
  f.can_id = 0x123;
  f.len = 4;
  for (int b = 0; b < 4; ++b) f.data[b] = static_cast<std::uint8_t>(i >> (8 * b));
  return f;
}
std::uint32_t number_of(const can_frame& f) {
  return f.data[0] | (f.data[1] << 8) | (f.data[2] << 16) | (static_cast<std::uint32_t>(f.data[3]) << 24);
}

TEST(LoopbackBus, DeliversToEveryOtherNodeNotTheSender) {
  LoopbackHub hub(1);
  auto a = hub.connect("a");
  auto b = hub.connect("b");
  auto c = hub.connect("c");
  ASSERT_TRUE(a->send(numbered(7)));
  EXPECT_FALSE(a->receive(0.0).has_value());
  const auto fb = b->receive(0.0);
  const auto fc = c->receive(0.0);
  ASSERT_TRUE(fb && fc);
  EXPECT_EQ(number_of(fb->frame), 7u);
  EXPECT_EQ(number_of(fc->frame), 7u);
  EXPECT_FALSE(b->receive(0.0).has_value());
  EXPECT_EQ(hub.stats().delivered, 2u);
}

TEST(LoopbackBus, LatencyHoldsFramesUntilTheClockReachesThem) {
  LoopbackHub hub(1);
  LoopbackFaults f;
  f.latency_s = 0.05;
  auto a = hub.connect("a", f);
  auto b = hub.connect("b");
  hub.advance_to(1.0);
  a->send(numbered(1));
  hub.advance_to(1.049);
  EXPECT_FALSE(b->receive(0.0).has_value());
  hub.advance_to(1.05);
  const auto got = b->receive(0.0);
  ASSERT_TRUE(got.has_value());
  EXPECT_DOUBLE_EQ(got->t_s, 1.05);
  hub.advance_to(0.5);  // never back
  EXPECT_DOUBLE_EQ(hub.now_s(), 1.05);
}

TEST(LoopbackBus, JitterNeverReordersOneSendersFrames) {
  LoopbackHub hub(3);
  LoopbackFaults f;
  f.latency_s = 0.01;
  f.jitter_s = 0.05;
  auto a = hub.connect("a", f);
  auto b = hub.connect("b");
  for (std::uint32_t i = 0; i < 500; ++i) {
    hub.advance_to(0.001 * i);
    a->send(numbered(i));
  }
  hub.advance_to(10.0);
  std::uint32_t expected = 0;
  double last_t = 0.0;
  while (auto got = b->receive(0.0)) {
    EXPECT_EQ(number_of(got->frame), expected++);
    EXPECT_GE(got->t_s, last_t);
    last_t = got->t_s;
  }
  EXPECT_EQ(expected, 500u);
}

TEST(LoopbackBus, DropRateLandsWithinBinomialBounds) {
  LoopbackHub hub(2024);
  LoopbackFaults f;
  f.drop_probability = 0.05;
  auto a = hub.connect("a", f);
  auto b = hub.connect("b");
  const int n = 10000;
  for (int i = 0; i < n; ++i) a->send(numbered(static_cast<std::uint32_t>(i)));
  int received = 0;
  while (b->receive(0.0)) ++received;
  const int dropped = n - received;
  // mean 500, sigma = sqrt(n p (1-p)) = 21.8: allow 4 sigma.
  EXPECT_NEAR(dropped, 500, 4 * std::sqrt(n * 0.05 * 0.95));
  EXPECT_EQ(static_cast<std::uint64_t>(dropped), hub.stats().dropped);
}

TEST(LoopbackBus, CorruptionFlipsExactlyOneBitAndTheCrcCatchesIt) {
  LoopbackHub hub(9);
  LoopbackFaults f;
  f.corrupt_probability = 0.2;
  auto a = hub.connect("a", f);
  auto b = hub.connect("b");
  FrameEncoder tx;
  const int n = 5000;
  for (int i = 0; i < n; ++i) a->send(tx.encode(Joystick{i % 100, -(i % 100)}));
  int bad_crc = 0;
  int total = 0;
  while (auto got = b->receive(0.0)) {
    ++total;
    Decoded d;
    if (decode(got->frame, d) == DecodeError::kBadChecksum) ++bad_crc;
  }
  EXPECT_EQ(total, n);
  EXPECT_EQ(static_cast<std::uint64_t>(bad_crc), hub.stats().corrupted);
  EXPECT_NEAR(bad_crc, 1000, 4 * std::sqrt(n * 0.2 * 0.8));
}

TEST(LoopbackBus, SameSeedSameFaultsDifferentSeedDifferent) {
  const auto run = [](std::uint64_t seed) {
    LoopbackHub hub(seed);
    LoopbackFaults f;
    f.drop_probability = 0.3;
    auto a = hub.connect("a", f);
    auto b = hub.connect("b");
    std::vector<std::uint32_t> got;
    for (std::uint32_t i = 0; i < 200; ++i) a->send(numbered(i));
    while (auto r = b->receive(0.0)) got.push_back(number_of(r->frame));
    return got;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

TEST(LoopbackBus, AddingANodeDoesNotChangeAnotherNodesFaults) {
  const auto run = [](bool extra) {
    LoopbackHub hub(77);
    LoopbackFaults f;
    f.drop_probability = 0.3;
    auto a = hub.connect("a", f);
    auto b = hub.connect("b");
    auto c = extra ? hub.connect("c", f) : nullptr;
    std::vector<std::uint32_t> got;
    for (std::uint32_t i = 0; i < 200; ++i) {
      a->send(numbered(i));
      if (c) c->send(numbered(1000 + i));
    }
    while (auto r = b->receive(0.0)) {
      if (number_of(r->frame) < 1000) got.push_back(number_of(r->frame));
    }
    return got;
  };
  EXPECT_EQ(run(false), run(true));
}

TEST(LoopbackBus, BadFaultsAreRejected) {
  LoopbackHub hub(1);
  LoopbackFaults f;
  f.drop_probability = 1.5;
  EXPECT_THROW(hub.connect("a", f), std::invalid_argument);
  f = {};
  f.latency_s = -0.01;
  EXPECT_THROW(hub.connect("a", f), std::invalid_argument);
}

TEST(LoopbackBus, FaultsLoadFromYamlStrictly) {
  const auto f = load_params_string<LoopbackFaults>("latency_s: 0.05\ndrop_probability: 0.05\n", "faults.yaml");
  EXPECT_DOUBLE_EQ(f.latency_s, 0.05);
  EXPECT_DOUBLE_EQ(f.drop_probability, 0.05);
  EXPECT_THROW(load_params_string<LoopbackFaults>("drop_probability: 2\n", "faults.yaml"), ParamError);
  EXPECT_THROW(load_params_string<LoopbackFaults>("drop_prob: 0.1\n", "faults.yaml"), ParamError);
}

TEST(LoopbackBus, NodesOutliveTheHubHandle) {
  std::unique_ptr<CanBus> a, b;
  {
    LoopbackHub hub(1);
    a = hub.connect("a");
    b = hub.connect("b");
  }
  EXPECT_TRUE(a->send(numbered(3)));
  const auto got = b->receive(0.0);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(number_of(got->frame), 3u);
  EXPECT_EQ(a->name(), "loopback:a");
}

}  // namespace
}  // namespace copilot::bus
