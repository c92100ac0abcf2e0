#pragma once
// A top-down SVG of the chair model: footprint, drive wheels, casters and each
// depth sensor's horizontal field of view, with an 82 cm doorway for scale.

#include <string>

#include "stack/core/chair_model.h"

namespace copilot {

// door_distance_m: where the reference doorway's plane is drawn, ahead of the vehicle origin.
std::string chair_svg(const ChairModel& model, double door_distance_m = 2.0);

}  // namespace copilot
