// Exact binary packing of a Telemetry for the recorded inputs (replay feeds back what the pipeline saw).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "g2u/types.hpp"

namespace g2u::storage {

/// Little-endian fixed layout, every double bit-exact, mode up to 255 bytes (longer is cut).
std::string pack_telemetry(const Telemetry& t);
/// nullopt when the bytes are not a packed telemetry of a known version.
std::optional<Telemetry> unpack_telemetry(std::string_view bytes);

}  // namespace g2u::storage
