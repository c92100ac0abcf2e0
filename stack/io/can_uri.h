#pragma once
// The `copilot` executable's --can URIs:
//   socketcan://IFACE   a SocketCAN interface (can0 on the chair)
//   candump://FILE      replays a candump -L log's frames at their recorded pace
//                       (what the stack sends is accepted and dropped; log it with --log-can)
// (bridge:// — the simulator — is opened by the bridge itself.)

#include <memory>
#include <string>

#include "stack/io/can_bus.h"

namespace copilot::bus {

// Throws std::runtime_error with a one-line message naming the URI and the problem.
std::unique_ptr<CanBus> open_can_bus(const std::string& uri);

}  // namespace copilot::bus
