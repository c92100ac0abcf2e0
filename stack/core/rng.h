#pragma once
// Deterministic, independent random streams (DESIGN.md "Determinism").
//
// There is no global generator: each consumer asks for its own stream by name,
// rng_for(scenario_seed, "left_sensor.noise"), so adding or removing one
// consumer never changes what another one draws.

#include <cstdint>
#include <random>
#include <string_view>

namespace copilot {

using Rng = std::mt19937_64;

// A stable 64-bit key for (seed, stream_name): FNV-1a over the name mixed with
// the seed through SplitMix64. The same on every platform and build.
std::uint64_t stream_key(std::uint64_t seed, std::string_view stream_name);

// A generator for the named stream of `seed`. Same arguments, same sequence.
Rng rng_for(std::uint64_t seed, std::string_view stream_name);

}  // namespace copilot
