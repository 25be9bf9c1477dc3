// MAVLink 2 signing with libsodium's SHA-256 (see signing.hpp for the contracts).
#include "uav/mavlink/signing.hpp"

#include <sodium.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace g2u::mavlink {

namespace {

constexpr std::size_t kTimestampLen = 6;

void put_le48(std::uint64_t v, std::uint8_t* out) {
  for (std::size_t i = 0; i < kTimestampLen; ++i) out[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint64_t get_le48(const std::uint8_t* in) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < kTimestampLen; ++i) v |= static_cast<std::uint64_t>(in[i]) << (8 * i);
  return v;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::uint32_t stream_key(std::uint8_t sysid, std::uint8_t compid, std::uint8_t link_id) {
  return (static_cast<std::uint32_t>(sysid) << 16) | (static_cast<std::uint32_t>(compid) << 8) | link_id;
}

}  // namespace

std::uint64_t signing_timestamp(std::int64_t unix_us) {
  constexpr std::int64_t kEpochUs = kSigningEpochUnixS * 1'000'000;
  if (unix_us <= kEpochUs) return 0;
  return std::min(static_cast<std::uint64_t>(unix_us - kEpochUs) / 10, kSigningTimestampMax);
}

std::optional<SigningKey> parse_signing_key(std::string_view text, std::string* error) {
  auto fail = [error](const char* why) -> std::optional<SigningKey> {
    if (error) *error = why;
    return std::nullopt;
  };
  while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
  if (text.size() != 2 * kSigningKeyLen) return fail("expected 64 hex digits (the 32-byte secret key)");
  SigningKey key{};
  for (std::size_t i = 0; i < kSigningKeyLen; ++i) {
    const int hi = hex_value(text[2 * i]);
    const int lo = hex_value(text[2 * i + 1]);
    if (hi < 0 || lo < 0) return fail("expected 64 hex digits (the 32-byte secret key): not a hex digit");
    key[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  if (sodium_is_zero(key.data(), key.size()) == 1) {
    return fail("an all-zero key means \"signing off\" to ArduPilot: use a random key");
  }
  return key;
}

SignatureValue compute_signature(const SigningKey& key, std::span<const std::uint8_t> frame_to_crc,
                                 std::uint8_t link_id, std::uint64_t timestamp) {
  std::array<std::uint8_t, 1 + kTimestampLen> tail{};
  tail[0] = link_id;
  put_le48(timestamp, tail.data() + 1);
  crypto_hash_sha256_state st;
  crypto_hash_sha256_init(&st);
  crypto_hash_sha256_update(&st, key.data(), key.size());
  crypto_hash_sha256_update(&st, frame_to_crc.data(), frame_to_crc.size());
  crypto_hash_sha256_update(&st, tail.data(), tail.size());
  std::array<std::uint8_t, crypto_hash_sha256_BYTES> digest{};
  crypto_hash_sha256_final(&st, digest.data());
  SignatureValue sig{};
  std::copy_n(digest.begin(), sig.size(), sig.begin());
  sodium_memzero(&st, sizeof st);
  return sig;
}

void secure_zero(void* p, std::size_t n) { sodium_memzero(p, n); }

const char* to_string(SignatureVerdict v) {
  switch (v) {
    case SignatureVerdict::signed_ok:
      return "signed_ok";
    case SignatureVerdict::unsigned_accepted:
      return "unsigned_accepted";
    case SignatureVerdict::unsigned_rejected:
      return "unsigned_rejected";
    case SignatureVerdict::bad_signature:
      return "bad_signature";
    case SignatureVerdict::old_timestamp:
      return "old_timestamp";
  }
  return "bad_signature";
}

Signing::Signing(const SigningKey& key, SigningParams p) : key_(key), p_(p) {
  if (sodium_init() < 0) throw std::runtime_error("libsodium cannot be initialised");
}

Signing::~Signing() { sodium_memzero(key_.data(), key_.size()); }

bool Signing::sign(std::vector<std::uint8_t>& frame, std::uint64_t now_ts) {
  if (frame.size() < kHeaderLen + kChecksumLen || frame[0] != kMagicV2 || frame[2] != 0) return false;
  const std::size_t len = frame[1];
  if (frame.size() != kHeaderLen + len + kChecksumLen) return false;
  const std::uint32_t msgid = static_cast<std::uint32_t>(frame[7]) |
                              (static_cast<std::uint32_t>(frame[8]) << 8) |
                              (static_cast<std::uint32_t>(frame[9]) << 16);
  const MessageInfo* info = find_message_info(msgid);
  if (info == nullptr) return false;
  frame[2] = kIncompatSigned;  // the checksum covers the flags: recompute it
  const std::uint16_t crc =
      frame_crc(std::span<const std::uint8_t>(frame.data(), kHeaderLen + len), info->crc_extra);
  frame[kHeaderLen + len] = static_cast<std::uint8_t>(crc & 0xFF);
  frame[kHeaderLen + len + 1] = static_cast<std::uint8_t>(crc >> 8);
  local_ts_ = std::min(std::max({now_ts, local_ts_ + 1}), kSigningTimestampMax);
  const SignatureValue sig = compute_signature(key_, frame, p_.link_id, local_ts_);
  frame.push_back(p_.link_id);
  frame.resize(frame.size() + kTimestampLen);
  put_le48(local_ts_, frame.data() + frame.size() - kTimestampLen);
  frame.insert(frame.end(), sig.begin(), sig.end());
  ++counters_.signed_out;
  return true;
}

SignatureVerdict Signing::check(const Frame& f, std::uint64_t now_ts) {
  if (!f.is_signed()) {
    if (p_.unsigned_policy == UnsignedPolicy::accept) {
      ++counters_.unsigned_accepted;
      return SignatureVerdict::unsigned_accepted;
    }
    ++counters_.unsigned_rejected;
    return SignatureVerdict::unsigned_rejected;
  }
  std::array<std::uint8_t, kMaxFrameLen> wire{};
  const std::size_t n = wire_bytes_into(f, wire);
  const std::size_t to_crc = n - kSignatureLen;
  const std::uint8_t link_id = f.signature[0];
  const std::uint64_t ts = get_le48(f.signature.data() + 1);
  const SignatureValue expected =
      compute_signature(key_, std::span<const std::uint8_t>(wire.data(), to_crc), link_id, ts);
  if (sodium_memcmp(expected.data(), f.signature.data() + 1 + kTimestampLen, expected.size()) != 0) {
    ++counters_.bad_signature;
    return SignatureVerdict::bad_signature;
  }
  local_ts_ = std::max(local_ts_, now_ts);
  const std::uint32_t key = stream_key(f.sysid, f.compid, link_id);
  const auto it = streams_.find(key);
  const bool old = it != streams_.end() ? ts <= it->second : ts + kNewStreamWindow < local_ts_;
  if (old) {
    ++counters_.old_timestamp;
    return SignatureVerdict::old_timestamp;
  }
  streams_[key] = ts;
  local_ts_ = std::max(local_ts_, ts);
  ++counters_.signed_ok;
  return SignatureVerdict::signed_ok;
}

}  // namespace g2u::mavlink
