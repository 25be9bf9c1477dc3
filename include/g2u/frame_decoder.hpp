// Glove protocol v1 decoder (docs/protocol.md): one JSON datagram -> a validated GloveFrame.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "g2u/types.hpp"

namespace g2u {

/// Why a datagram was rejected. The snake_case names from to_string() are stable: they are the
/// keys of the reject counters in the API and in the session database.
enum class RejectReason : std::uint8_t {
  none,                ///< accepted
  oversized,           ///< datagram longer than kMaxDatagramBytes
  malformed_json,      ///< not valid JSON (syntax, truncation, trailing bytes, bad UTF-8, empty)
  wrong_version,       ///< "v" is a number other than 1
  missing_field,       ///< a required field is absent: v, glove, seq, t_us, imu, or an IMU's acc/gyr
  wrong_type,          ///< a field has the wrong JSON type (e.g. seq is a string, acc is not an array)
  missing_wrist,       ///< "imu" has no "wrist"
  unknown_imu,         ///< an "imu" key other than wrist, thumb, index, middle, ring, little
  wrong_array_length,  ///< acc, gyr or mag is not exactly 3 numbers
  non_finite,          ///< a number overflows a double (1e400) or is written nan/inf/Infinity
  out_of_range,        ///< a value beyond DecoderLimits, a negative or too wide integer
  duplicate_field,     ///< the same key twice in one object (ambiguous, so refused)
  bad_glove_id,        ///< glove id empty, too long, or a character outside [A-Za-z0-9_.-]
  // Authentication (GloveAuthenticator, glove_auth.hpp), only with a glove key configured:
  unauthenticated,  ///< no `"mac"` tag at the end of the datagram, or signed but without `boot`
  bad_mac,          ///< the tag is not the HMAC of the frame with the paired glove's key
  replayed,         ///< (boot, seq) not newer than the anti-replay window allows: an old or repeated frame
  count             ///< number of reasons (keep last)
};
inline constexpr std::size_t kRejectReasonCount = static_cast<std::size_t>(RejectReason::count);

/// Stable snake_case name of a reason ("none", "oversized", ...); "unknown" beyond count.
const char* to_string(RejectReason reason);

/// Protocol limits (docs/protocol.md, "Limits in one place"). Values equal to a limit are accepted.
struct DecoderLimits {
  std::size_t max_datagram_bytes = 1400;  ///< datagram size limit, bytes. Default 1400.
  double max_abs_acc_g = 16.0;            ///< per-component |acc| limit, g. Default 16 (MPU-9250 full scale).
  double max_abs_gyr_deg_s = 2000.0;      ///< per-component |gyr| limit, deg/s. Default 2000.
  /// Per-component |mag| limit, uT. Default 4912: the AK8963 range, which the firmware encoder clamps
  /// to, so a saturated magnetometer is not a reject (the brief's 4900 would drop saturated frames).
  double max_abs_mag_uT = 4912.0;
  double max_bat_v = 10.0;              ///< bat_v must be in [0, max_bat_v], V. Default 10.
  std::size_t max_glove_id_chars = 32;  ///< glove id length limit, characters. Default 32.
};

/// Decodes protocol v1 datagrams. Holds reusable parse buffers (no allocation per frame once warm);
/// not thread-safe: one decoder per thread. Pure: no clock, no I/O.
class FrameDecoder {
 public:
  FrameDecoder();
  explicit FrameDecoder(const DecoderLimits& limits);
  ~FrameDecoder();
  FrameDecoder(const FrameDecoder&) = delete;
  FrameDecoder& operator=(const FrameDecoder&) = delete;
  FrameDecoder(FrameDecoder&&) noexcept;
  FrameDecoder& operator=(FrameDecoder&&) noexcept;

  /// Decodes one datagram into `out`. Returns RejectReason::none on success, when every field of
  /// `out` is set (absent IMUs zeroed, present_mask set, bat_v NaN when absent, btn 0 when absent).
  /// On a reject `out` holds garbage and must not be used. Unknown top-level and per-IMU fields are
  /// ignored (forward compatible). When several things are wrong, the first one met in document
  /// order is reported.
  RejectReason decode(std::string_view datagram, GloveFrame& out);

  /// Human detail of the last rejection, e.g. "imu.index.acc: expected 3 numbers"; empty after an
  /// accepted frame.
  const std::string& last_detail() const;

  const DecoderLimits& limits() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reject counts by reason (index = RejectReason value; by_reason[none] counts accepted frames
/// when add(none) is called, and is not part of total()).
struct RejectCounters {
  std::array<std::uint64_t, kRejectReasonCount> by_reason{};
  void add(RejectReason reason);
  /// Sum of all rejections (every reason except none).
  std::uint64_t total() const;
  std::uint64_t count(RejectReason reason) const { return by_reason[static_cast<std::size_t>(reason)]; }
};

}  // namespace g2u
