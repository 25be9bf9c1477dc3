// Authenticated glove frames, console side (docs/protocol.md, "Authenticated frames"): the tag check
// with the paired glove's key, and the anti-replay window over (boot, seq). Pure: no clock, no I/O.
// HMAC-SHA256 and the constant-time comparison come from libsodium.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "g2u/frame_decoder.hpp"

namespace g2u {

inline constexpr std::size_t kGloveKeyBytes = 32;     ///< the per-glove secret
inline constexpr std::size_t kGloveMacBytes = 16;     ///< HMAC-SHA256 truncated to its first 16 bytes
inline constexpr std::size_t kGloveMacHexChars = 32;  ///< the tag as lowercase hex
/// The datagram's last bytes when signed: `,"mac":"` + 32 lowercase hex + `"}`.
inline constexpr std::size_t kGloveMacSuffixChars = 8 + kGloveMacHexChars + 2;

using GloveKey = std::array<std::uint8_t, kGloveKeyBytes>;

/// Exactly 64 hex digits (either case) as a key; nullopt for anything else.
std::optional<GloveKey> parse_glove_key(std::string_view hex);
/// The key as 64 lowercase hex digits.
std::string glove_key_hex(const GloveKey& key);

/// Checks the tag of a datagram with one glove's key. The HMAC state keyed once is copied per check.
class GloveAuthenticator {
 public:
  explicit GloveAuthenticator(const GloveKey& key);
  ~GloveAuthenticator();
  GloveAuthenticator(const GloveAuthenticator&) = delete;
  GloveAuthenticator& operator=(const GloveAuthenticator&) = delete;

  /// none: the datagram ends in `,"mac":"<32 lowercase hex>"}` and the tag is the truncated
  /// HMAC-SHA256 of the datagram with that member removed. unauthenticated: no such ending.
  /// bad_mac: the ending is there, the tag is wrong. The JSON itself is not looked at.
  RejectReason verify(std::string_view datagram) const;

  /// The signed datagram for frame (a JSON object ending in '}', no "boot" or "mac" yet): the
  /// console's own tools and tests; the glove signs with g2u_fw/frame_signer.hpp.
  std::string sign(std::string_view frame, std::uint32_t boot) const;

 private:
  void tag(std::string_view head, unsigned char out[kGloveMacBytes]) const;

  struct State;
  std::unique_ptr<State> state_;
};

/// Where an authenticated stream may resume: the newest (boot, seq) accepted before, e.g. saved in
/// the operator profile when the console stopped.
struct ReplayMark {
  std::uint32_t boot = 0;
  std::uint32_t seq = 0;
};

/// The anti-replay window of authenticated frames. Within one boot, seq must grow, except that a
/// frame up to kWindowFrames - 1 behind the newest is let through once (reordered by Wi-Fi; the
/// sequence tracker then drops it as late). A higher boot starts afresh (the glove powered up
/// again); a lower one is refused. Everything refused is `replayed`.
class ReplayWindow {
 public:
  static constexpr std::uint32_t kWindowFrames = 64;

  ReplayWindow() = default;
  /// resume: only frames after this mark are accepted (nullopt: the first frame is).
  explicit ReplayWindow(std::optional<ReplayMark> resume) : resume_(resume) {}

  /// none (and remembered) or replayed.
  RejectReason admit(std::uint32_t boot, std::uint32_t seq);
  /// The newest accepted (boot, seq), or the resume mark before any.
  std::optional<ReplayMark> newest() const;
  /// True once after a frame began a new boot (the caller saves the mark).
  bool take_new_boot();

 private:
  std::optional<ReplayMark> resume_;
  bool started_ = false;
  std::uint32_t boot_ = 0;
  std::uint32_t newest_ = 0;
  std::uint64_t seen_ = 0;  ///< bit k: seq newest_ - k accepted
  bool new_boot_ = false;
};

}  // namespace g2u
