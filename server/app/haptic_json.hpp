// The console -> glove haptic datagram (docs/protocol.md): {"v":1,"type":"haptic","seq":..,"level":..,...}.
#pragma once

#include <cstdint>
#include <string>

#include "g2u/types.hpp"

namespace g2u::app {

/// Encodes a cue as the protocol's haptic datagram. Non-finite or out-of-range values are clamped
/// (intensity 0..1, level 0..9), so whatever the policy produced the glove gets a valid command.
std::string haptic_datagram(const HapticCue& cue, std::uint32_t seq);

}  // namespace g2u::app
