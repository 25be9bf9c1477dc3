// Authenticated glove frames (see frame_signer.hpp).
#include "g2u_fw/frame_signer.hpp"

#include <mbedtls/md.h>

namespace g2u::fw {

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// Writes `text` over buf[at, ...) and then the closing brace; returns the new length.
std::size_t put_before_brace(char* buf, std::size_t at, const char* text, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) buf[at + i] = text[i];
  buf[at + n] = '}';
  return at + n + 1;
}

}  // namespace

bool parse_glove_key(const char* hex, GloveKey* key) {
  if (hex == nullptr || key == nullptr) return false;
  GloveKey k;
  for (std::size_t i = 0; i < kGloveKeyBytes; ++i) {
    const int hi = hex_value(hex[2 * i]);
    if (hi < 0) return false;
    const int lo = hex_value(hex[2 * i + 1]);
    if (lo < 0) return false;
    k.bytes[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  if (hex[kGloveKeyHexChars] != '\0') return false;
  *key = k;
  return true;
}

std::size_t sign_frame(const GloveKey& key, std::uint32_t boot, char* buf, std::size_t len, std::size_t cap) {
  if (buf == nullptr || len < 2 || buf[len - 1] != '}' || cap < len + kSignatureOverheadChars) return 0;
  // ,"boot":N
  char field[kBootFieldMaxChars];
  std::size_t n = 0;
  for (const char c : {',', '"', 'b', 'o', 'o', 't', '"', ':'}) field[n++] = c;
  char digits[10];
  std::size_t d = 0;
  do {
    digits[d++] = static_cast<char>('0' + boot % 10);
    boot /= 10;
  } while (boot != 0);
  while (d > 0) field[n++] = digits[--d];
  len = put_before_brace(buf, len - 1, field, n);

  unsigned char tag[32];
  const mbedtls_md_info_t* sha256 = mbedtls_md_info_from_type(MBEDTLS_MD_SHA256);
  if (sha256 == nullptr || mbedtls_md_hmac(sha256, key.bytes, kGloveKeyBytes,
                                           reinterpret_cast<const unsigned char*>(buf), len, tag) != 0) {
    return 0;
  }
  // ,"mac":"<hex>"
  char mac[kMacFieldChars];
  n = 0;
  for (const char c : {',', '"', 'm', 'a', 'c', '"', ':', '"'}) mac[n++] = c;
  static constexpr char kHex[] = "0123456789abcdef";
  for (std::size_t i = 0; i < kGloveMacBytes; ++i) {
    mac[n++] = kHex[tag[i] >> 4];
    mac[n++] = kHex[tag[i] & 0x0F];
  }
  mac[n++] = '"';
  return put_before_brace(buf, len - 1, mac, n);
}

}  // namespace g2u::fw
