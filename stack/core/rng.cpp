#include "stack/core/rng.h"

#include <array>

namespace copilot {
namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t fnv1a64(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  return h;
}

}  // namespace

std::uint64_t stream_key(std::uint64_t seed, std::string_view stream_name) {
  std::uint64_t state = seed;
  const std::uint64_t a = splitmix64(state);
  state ^= fnv1a64(stream_name);
  return a ^ splitmix64(state);
}

Rng rng_for(std::uint64_t seed, std::string_view stream_name) {
  // Fill the generator's whole state from the key, so nearby keys do not give
  // correlated streams (a single-word seed of mt19937_64 would).
  std::uint64_t state = stream_key(seed, stream_name);
  std::array<std::uint32_t, 16> words{};
  for (std::size_t i = 0; i < words.size(); i += 2) {
    const std::uint64_t w = splitmix64(state);
    words[i] = static_cast<std::uint32_t>(w);
    words[i + 1] = static_cast<std::uint32_t>(w >> 32);
  }
  std::seed_seq seq(words.begin(), words.end());
  return Rng(seq);
}

}  // namespace copilot
