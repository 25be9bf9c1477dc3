// The recorded streams: their column layouts, the mapping of value types to rows, and the named
// numeric series the review API serves.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "g2u/types.hpp"
#include "storage/column_codec.hpp"

namespace g2u::storage {

/// Stream ids as stored in chunks.stream (stable: part of the schema).
enum class Stream : std::uint8_t { inputs = 0, estimate = 1, command = 2, telemetry = 3, haptic = 4 };
inline constexpr int kNumericStreams = 4;  ///< estimate..haptic
const char* to_string(Stream s);
std::optional<Stream> stream_from_string(std::string_view s);

/// Column layout of a numeric stream; column 0 is always the console time now_us ("t_us").
std::span<const ColSpec> columns_of(Stream s);

// Row writers (column order as in columns_of).
void encode_estimate(ColumnEncoder& e, TimeUs now_us, const HandPose& p);
void encode_command(ColumnEncoder& e, TimeUs now_us, const FlightCommand& c);
void encode_telemetry(ColumnEncoder& e, const Telemetry& t);
void encode_haptic(ColumnEncoder& e, TimeUs now_us, const HapticCue& c);

/// A recorded command, exact (doubles bit-identical).
struct CommandRow {
  TimeUs now_us = 0;
  FlightCommand command;
};
/// A recorded haptic cue, exact.
struct HapticRow {
  TimeUs now_us = 0;
  HapticCue cue;
};
void decode_commands(const ColumnDecoder& d, std::vector<CommandRow>& out);
void decode_haptics(const ColumnDecoder& d, std::vector<HapticRow>& out);

/// A named numeric series: one column of one stream (optionally masked by a flag bit: null
/// where the bit is clear, e.g. a finger that was absent).
struct SeriesSpec {
  std::string name;
  Stream stream;
  std::size_t column;
  int mask_column = -1;  ///< -1: none
  int mask_bit = 0;
  double scale = 1.0;  ///< applied to the stored value (uav.pos_d_m is -altitude)
};
const std::vector<SeriesSpec>& series_specs();
const SeriesSpec* find_series(std::string_view name);

}  // namespace g2u::storage
