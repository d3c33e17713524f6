#pragma once
// status_json() filled from a state ring reader (newest sample + header counters): the `status` answer of
// both the daemon's control socket (reading its own ring) and bikesimctl.
#include <nlohmann/json.hpp>

#include "bikesim/ipc/control_protocol.hpp"
#include "bikesim/ipc/state_ring_reader.hpp"

namespace bikesim::ipc {

[[nodiscard]] nlohmann::json ring_status_json(const StateRingReader& reader);

}  // namespace bikesim::ipc
