// Authenticated glove frames (docs/protocol.md, "Authenticated frames"): appends the boot counter and
// a truncated HMAC-SHA256 tag to an encoded frame. HMAC from mbedTLS, the same library on the host
// (Debian's libmbedtls) and on the ESP32 (ESP-IDF's mbedtls component). No allocation.
#pragma once

#include <cstddef>
#include <cstdint>

#include "g2u_fw/frame_encoder.hpp"

namespace g2u::fw {

inline constexpr std::size_t kGloveKeyBytes = 32;     ///< the per-glove secret
inline constexpr std::size_t kGloveKeyHexChars = 64;  ///< as written in Kconfig and `g2u glove pair`
inline constexpr std::size_t kGloveMacBytes = 16;     ///< HMAC-SHA256 truncated to its first 16 bytes
inline constexpr std::size_t kGloveMacHexChars = 32;  ///< the tag as lowercase hex
/// `,"boot":4294967295` at its widest.
inline constexpr std::size_t kBootFieldMaxChars = 18;
/// `,"mac":"` + 32 hex + `"` (the closing brace is the frame's own).
inline constexpr std::size_t kMacFieldChars = 8 + kGloveMacHexChars + 1;
/// Bytes signing adds to a frame at most.
inline constexpr std::size_t kSignatureOverheadChars = kBootFieldMaxChars + kMacFieldChars;

static_assert(max_frame_bytes() + kSignatureOverheadChars <= kMaxDatagramBytes,
              "a signed worst-case frame exceeds the datagram limit");

struct GloveKey {
  std::uint8_t bytes[kGloveKeyBytes] = {};
};

/// Reads exactly 64 hex digits (either case) into *key. False (key untouched) for anything else.
bool parse_glove_key(const char* hex, GloveKey* key);

/// Signs the encoded frame in buf[0, len) (a JSON object ending in '}') in place: inserts
/// `,"boot":BOOT` before the closing brace, computes tag = HMAC-SHA256(key, that frame)[0..16),
/// then inserts `,"mac":"<tag as 32 lowercase hex>"` before the brace. Returns the new length, or 0
/// when buf does not end in '}' or cap is too small (len + kSignatureOverheadChars).
std::size_t sign_frame(const GloveKey& key, std::uint32_t boot, char* buf, std::size_t len, std::size_t cap);

}  // namespace g2u::fw
