#pragma once
// The procedural scenario generator: profiles of doors, starts, clutter,
// pedestrians and users. Scenario i of (profile, seed) depends only on those
// three, so `--count 10` is a prefix of `--count 1000`.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "worlds/scenario.h"

namespace copilot::worlds {

enum class Profile {
  kPaper,      // ADA doors 0.82-1.62 m (most near the lower end), clean approach, 1.5-3.5 m, +-1 m, +-45 deg
  kHard,       // clutter near the door, leaves at awkward angles, double and sliding doors, thick walls,
               // glass, dark and specular surfaces, pedestrians, head-array and override users
  kNegatives,  // must never be offered: gaps of 0.55-0.80 m, file cabinets with a gap, a table over open
               // floor, an open corridor with no door
};

std::optional<Profile> profile_from_name(std::string_view name);
const char* name(Profile p);
inline constexpr std::string_view kProfileNames = "paper, hard, negatives";

// The ADA minimum clear width: what the stack may offer, and below which a gap is impassable.
inline constexpr double kAdaMinWidth_m = 0.82;
inline constexpr double kAdaMaxWidth_m = 1.62;

Scenario generate_scenario(Profile profile, std::uint64_t seed, int index);

// Writes scenarios 0..count-1 as DIR/<profile>_<index 5 digits>.yaml and
// returns their paths; throws std::runtime_error naming a file it cannot write.
std::vector<std::string> write_scenarios(Profile profile, int count, std::uint64_t seed, const std::string& out_dir);

}  // namespace copilot::worlds
