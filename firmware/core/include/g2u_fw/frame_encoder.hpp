// Protocol v1 frame encoder (docs/protocol.md): writes one JSON frame into a fixed buffer, never more
// than 1400 bytes, with fixed-point numbers (no printf, no locale, no allocation).
#pragma once

#include <cstddef>
#include <cstdint>

#include "g2u_fw/imu_reading.hpp"

namespace g2u::fw {

/// Hard protocol limit of one datagram, bytes.
inline constexpr std::size_t kMaxDatagramBytes = 1400;
/// Longest glove id accepted, characters ([A-Za-z0-9_.-] only, so it never needs escaping).
inline constexpr std::size_t kMaxGloveIdChars = 16;

/// Encoder number format: decimals per field and the clamp range that bounds their width.
/// Values beyond a range are clamped to it (a saturated sensor reads its full scale anyway).
inline constexpr int kAccDecimals = 4;           ///< 0.1 mg resolution (the ±8 g LSB is 0.24 mg)
inline constexpr int kGyrDecimals = 3;           ///< 1 mdeg/s (the ±1000 dps LSB is 30 mdeg/s)
inline constexpr int kMagDecimals = 2;           ///< 0.01 uT (the AK8963 LSB is 0.15 uT)
inline constexpr int kBatDecimals = 3;           ///< 1 mV
inline constexpr double kAccLimit_g = 16.0;      ///< MPU-9250 largest full scale
inline constexpr double kGyrLimit_dps = 2000.0;  ///< MPU-9250 largest full scale
inline constexpr double kMagLimit_uT = 4912.0;   ///< AK8963 measurement range
inline constexpr double kBatLimit_v = 9.999;     ///< one Li-ion cell or two in series at most

/// Length of a string literal at compile time.
constexpr std::size_t literal_length(const char* s) {
  std::size_t n = 0;
  while (s[n] != '\0') ++n;
  return n;
}

/// Characters of the widest number "-LIMIT.ddd" for a limit with int_digits integer digits.
constexpr std::size_t number_width(std::size_t int_digits, int decimals) {
  return 1 + int_digits + (decimals > 0 ? 1 + static_cast<std::size_t>(decimals) : 0);
}

/// Worst-case frame length: longest id, 10-digit seq and btn, 20-digit t_us, all six IMUs with
/// magnetometer, every number at its widest, battery present. Checked against the hard limit.
constexpr std::size_t max_frame_bytes() {
  const std::size_t acc = number_width(2, kAccDecimals);
  const std::size_t gyr = number_width(4, kGyrDecimals);
  const std::size_t mag = number_width(4, kMagDecimals);
  // "NAME":{"acc":[a,a,a],"gyr":[g,g,g],"mag":[m,m,m]}  with the longest name "middle"/"little"
  const std::size_t vec_overhead = 8 + 2;  // "acc":[ ... ] with two commas
  const std::size_t imu =
      2 + 6 + 2 + (vec_overhead + 3 * acc) + 1 + (vec_overhead + 3 * gyr) + 1 + (vec_overhead + 3 * mag) + 1;
  const std::size_t head =
      literal_length("{\"v\":1,\"glove\":\"\",\"seq\":,\"t_us\":,\"imu\":{") + kMaxGloveIdChars + 10 + 20;
  const std::size_t tail = literal_length("},\"bat_v\":,\"btn\":}") + number_width(1, kBatDecimals) + 10;
  return head + kMaxImus * imu + (kMaxImus - 1) + tail;
}
static_assert(max_frame_bytes() <= kMaxDatagramBytes, "worst-case frame exceeds the datagram limit");

enum class EncodeError : std::uint8_t {
  none = 0,
  bad_glove_id,     ///< empty, too long or a character outside [A-Za-z0-9_.-]
  no_wrist,         ///< the wrist slot is not present
  non_finite,       ///< a NaN or infinite reading (never sent: the frame is refused)
  buffer_too_small  ///< capacity below max_frame_bytes()
};
const char* to_string(EncodeError e);

/// True when id is a valid glove id.
bool valid_glove_id(const char* id);

/// Encodes c as one protocol v1 frame into out (capacity cap >= max_frame_bytes(), checked),
/// no terminating NUL counted. Returns the length, or 0 and sets *err. Pure, no allocation.
std::size_t encode_frame(const char* glove_id, const FrameContent& c, char* out, std::size_t cap,
                         EncodeError* err);

/// Writes v as fixed-point text with `decimals` digits after the point, after clamping to
/// [-limit, limit]; round half away from zero; "-0" is written as "0". Returns chars written
/// (<= number_width of the limit). out needs room for 24 chars. v must be finite.
std::size_t format_fixed(double v, int decimals, double limit, char* out);

}  // namespace g2u::fw
