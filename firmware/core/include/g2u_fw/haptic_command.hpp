// Console -> glove haptic command decoder (docs/protocol.md, "Console -> glove: haptic command"): a small,
// strict JSON reader for one object, tolerant of unknown keys and whitespace, strict on types and bounds. No
// allocation.
#pragma once

#include <cstddef>
#include <cstdint>

namespace g2u::fw {

enum class HapticPatternKind : std::uint8_t { off = 0, pulse, continuous };
const char* to_string(HapticPatternKind p);

/// Bounds of a valid command (anything outside is rejected, never clamped).
inline constexpr int kMaxHapticLevel = 9;  ///< levels 0 (off) .. 9
inline constexpr std::uint32_t kMinPulsePeriod_ms = 20;
inline constexpr std::uint32_t kMaxPulsePeriod_ms = 5000;
inline constexpr std::uint32_t kMaxHapticTtl_ms = 10000;  ///< ttl 1..10000 ms
inline constexpr std::size_t kMaxHapticCommandBytes = 512;

/// A decoded, validated haptic command.
struct HapticCommand {
  std::uint32_t seq = 0;                               ///< console's command counter (wraps)
  int level = 0;                                       ///< 0 = off, 1..kMaxHapticLevel graded
  double intensity = 0.0;                              ///< PWM duty while on, 0..1 (required when level > 0)
  HapticPatternKind pattern = HapticPatternKind::off;  ///< required when level > 0
  std::uint32_t period_ms = 0;  ///< pulse period (required for pulse), on for the first half
  std::uint32_t ttl_ms = 0;     ///< motors stop when no refresh arrives within ttl_ms (required)
};

enum class HapticDecodeError : std::uint8_t {
  none = 0,
  too_long,       ///< more than kMaxHapticCommandBytes
  syntax,         ///< not valid JSON (or trailing bytes after the object)
  not_object,     ///< the top-level value is not an object
  too_deep,       ///< nesting beyond 8 levels inside an unknown key
  duplicate_key,  ///< a known key appears twice
  missing_field,  ///< a required field is absent
  wrong_type,     ///< a known field has the wrong JSON type (e.g. "level":"2", "seq":1.5)
  out_of_range,   ///< a known field is outside its bounds
  bad_version,    ///< "v" is not 1
  bad_type,       ///< "type" is not "haptic"
  bad_pattern     ///< "pattern" is not off, pulse or continuous
};
const char* to_string(HapticDecodeError e);

struct HapticDecodeResult {
  HapticDecodeError error = HapticDecodeError::none;
  const char* field = "";  ///< the field at fault ("" when none or not field-specific); static text
  bool ok() const { return error == HapticDecodeError::none; }
};

/// Decodes and validates one datagram. On error *out is left unspecified.
HapticDecodeResult decode_haptic(const char* data, std::size_t len, HapticCommand* out);

}  // namespace g2u::fw
