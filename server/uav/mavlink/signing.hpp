// MAVLink 2 message signing: signs outgoing frames and verifies incoming ones with a shared 32-byte
// secret key, keeping the timestamp rules per stream (sysid, compid, link id). See docs/mavlink.md
// "Signing".
//
// Pure: no clock, socket, file or log. The caller passes the current signing time (`now_ts`, in
// the MAVLink unit: 10 us since 2015-01-01 00:00:00 UTC, from signing_timestamp()) into every call.
// SHA-256 and the constant-time comparison are libsodium's.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "uav/mavlink/codec.hpp"

namespace g2u::mavlink {

inline constexpr std::size_t kSigningKeyLen = 32;
inline constexpr std::size_t kSignatureValueLen = 6;  ///< the first 6 bytes of the SHA-256
using SigningKey = std::array<std::uint8_t, kSigningKeyLen>;
using SignatureValue = std::array<std::uint8_t, kSignatureValueLen>;

/// 2015-01-01 00:00:00 UTC, the signing epoch, in Unix seconds.
inline constexpr std::int64_t kSigningEpochUnixS = 1'420'070'400;
/// The largest 48-bit timestamp.
inline constexpr std::uint64_t kSigningTimestampMax = (std::uint64_t{1} << 48) - 1;
/// One minute in timestamp units: how far behind the newest timestamp a new stream may start.
inline constexpr std::uint64_t kNewStreamWindow = 6'000'000;

/// The signing timestamp (10 us units since 2015-01-01 00:00:00 UTC) of a Unix time in us; 0 before
/// the epoch, kSigningTimestampMax after 48 bits run out (in the year 2104).
std::uint64_t signing_timestamp(std::int64_t unix_us);

/// The key from its text form: 64 hex digits (either case), whitespace before and after allowed.
/// nullopt with *error set (never quoting the text) when malformed or all zero (ArduPilot reads
/// an all-zero key as "signing off").
std::optional<SigningKey> parse_signing_key(std::string_view text, std::string* error);

/// signature = first 6 bytes of SHA-256(key + frame_to_crc + link_id + timestamp as 48-bit LE), where
/// frame_to_crc is the frame from its magic byte to the end of its checksum (incompat flag 0x01 set).
SignatureValue compute_signature(const SigningKey& key, std::span<const std::uint8_t> frame_to_crc,
                                 std::uint8_t link_id, std::uint64_t timestamp);

/// Overwrites n bytes at p with zeros in a way the compiler keeps (sodium_memzero): key material.
void secure_zero(void* p, std::size_t n);

/// What a receiver does with frames that carry no signature.
enum class UnsignedPolicy : std::uint8_t {
  reject,  ///< ignored and counted (the default once a key is given)
  accept,  ///< passed on and counted (migration: a vehicle that does not sign yet)
};

/// The fate of one received frame.
enum class SignatureVerdict : std::uint8_t {
  signed_ok,          ///< signature valid, timestamp newer than the stream's last: accept
  unsigned_accepted,  ///< no signature, UnsignedPolicy::accept: accept
  unsigned_rejected,  ///< no signature, UnsignedPolicy::reject: ignore
  bad_signature,      ///< signed with another key, or altered on the way: ignore
  old_timestamp,      ///< valid signature, but not newer than its stream's last (a replay), or a
                      ///< new stream starting more than a minute behind the newest timestamp: ignore
};
const char* to_string(SignatureVerdict v);
/// True for the verdicts whose frame is passed on.
inline bool accepted(SignatureVerdict v) {
  return v == SignatureVerdict::signed_ok || v == SignatureVerdict::unsigned_accepted;
}

/// What one datagram's frames showed about its sender, for a UDP listener with a key.
struct SenderEvidence {
  bool passed_on = false;  ///< a frame was passed on (signed_ok, or unsigned_accepted)
  bool holds_key = false;  ///< a frame had a valid signature but an old timestamp (old_timestamp)
  void add(SignatureVerdict v) {
    passed_on = passed_on || accepted(v);
    holds_key = holds_key || v == SignatureVerdict::old_timestamp;
  }
};

/// Whether a UDP listener with a key may send its frames to a datagram's sender: when one of its
/// frames was passed on; and, while the link is down, when one had a valid signature with an old
/// timestamp. That sender holds the key but its signing clock is behind ours by over a minute (an
/// ArduPilot that booted without GPS time starts at its stored timestamp + 1 minute, found on
/// ArduCopter SITL, docs/mavlink.md "Signing"): only a newer signed frame from us moves it forward,
/// so without our frames it would never be heard. Unsigned and badly signed senders never qualify.
inline bool may_follow_sender(const SenderEvidence& e, bool link_up) {
  return e.passed_on || (e.holds_key && !link_up);
}

/// Every frame judged or signed, by fate.
struct SigningCounters {
  std::uint64_t signed_ok = 0;
  std::uint64_t unsigned_accepted = 0;
  std::uint64_t unsigned_rejected = 0;
  std::uint64_t bad_signature = 0;
  std::uint64_t old_timestamp = 0;
  std::uint64_t signed_out = 0;  ///< outgoing frames signed
  std::uint64_t rejected() const { return unsigned_rejected + bad_signature + old_timestamp; }
};

struct SigningParams {
  UnsignedPolicy unsigned_policy = UnsignedPolicy::reject;
  std::uint8_t link_id = 0;  ///< link id of the frames we sign. Default 0
};

/// Signing and verification on one link with one key. The local timestamp is the newest of: the
/// clock passed in, the last timestamp sent + 1, and the newest valid timestamp received (as the
/// MAVLink C library keeps it).
class Signing {
 public:
  explicit Signing(const SigningKey& key, SigningParams p = {});
  ~Signing();
  Signing(const Signing&) = default;
  Signing& operator=(const Signing&) = default;

  /// Signs one unsigned v2 frame in place: sets incompat flag 0x01, recomputes the checksum and
  /// appends link id, timestamp and signature (13 bytes). The timestamp is max(now_ts, last sent
  /// + 1, newest received): strictly increasing per frame and never behind the clock. Returns
  /// false and leaves the frame unchanged when it is not a complete unsigned v2 frame of a message
  /// in our table (the checksum needs its CRC_EXTRA).
  bool sign(std::vector<std::uint8_t>& frame, std::uint64_t now_ts);

  /// Judges one received frame (CRC already checked by the Parser) at now_ts and counts it. A valid
  /// signature is checked before its timestamp, so a frame without the key cannot move any state.
  SignatureVerdict check(const Frame& f, std::uint64_t now_ts);

  const SigningCounters& counters() const { return counters_; }
  const SigningParams& params() const { return p_; }
  /// The local timestamp (see the class comment).
  std::uint64_t timestamp() const { return local_ts_; }
  /// Streams heard with a valid signature: (sysid << 16 | compid << 8 | link_id) -> last timestamp.
  const std::map<std::uint32_t, std::uint64_t>& streams() const { return streams_; }

 private:
  SigningKey key_;
  SigningParams p_;
  std::uint64_t local_ts_ = 0;
  std::map<std::uint32_t, std::uint64_t> streams_;
  SigningCounters counters_;
};

}  // namespace g2u::mavlink
