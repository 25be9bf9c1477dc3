// Authenticated glove frames, console side (see glove_auth.hpp).
#include "g2u/glove_auth.hpp"

#include <sodium.h>

#include <cstring>
#include <stdexcept>

namespace g2u {

namespace {

constexpr std::string_view kMacOpen = ",\"mac\":\"";
constexpr std::string_view kMacClose = "\"}";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::optional<GloveKey> parse_glove_key(std::string_view hex) {
  if (hex.size() != 2 * kGloveKeyBytes) return std::nullopt;
  GloveKey k{};
  for (std::size_t i = 0; i < kGloveKeyBytes; ++i) {
    const int hi = hex_value(hex[2 * i]);
    const int lo = hex_value(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    k[i] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  return k;
}

std::string glove_key_hex(const GloveKey& key) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s;
  s.reserve(2 * key.size());
  for (const std::uint8_t b : key) {
    s += kHex[b >> 4];
    s += kHex[b & 0x0F];
  }
  return s;
}

struct GloveAuthenticator::State {
  crypto_auth_hmacsha256_state keyed;
};

GloveAuthenticator::GloveAuthenticator(const GloveKey& key) : state_(std::make_unique<State>()) {
  if (sodium_init() < 0) throw std::runtime_error("libsodium failed to initialise");
  crypto_auth_hmacsha256_init(&state_->keyed, key.data(), key.size());
}

GloveAuthenticator::~GloveAuthenticator() { sodium_memzero(state_.get(), sizeof(State)); }

void GloveAuthenticator::tag(std::string_view head, unsigned char out[kGloveMacBytes]) const {
  crypto_auth_hmacsha256_state s = state_->keyed;  // the keyed state, copied: no re-keying per frame
  crypto_auth_hmacsha256_update(&s, reinterpret_cast<const unsigned char*>(head.data()), head.size());
  const unsigned char brace = '}';
  crypto_auth_hmacsha256_update(&s, &brace, 1);
  unsigned char full[crypto_auth_hmacsha256_BYTES];
  crypto_auth_hmacsha256_final(&s, full);
  std::memcpy(out, full, kGloveMacBytes);
}

RejectReason GloveAuthenticator::verify(std::string_view datagram) const {
  if (datagram.size() < kGloveMacSuffixChars + 1) return RejectReason::unauthenticated;
  const std::size_t at = datagram.size() - kGloveMacSuffixChars;
  const std::string_view suffix = datagram.substr(at);
  if (suffix.substr(0, kMacOpen.size()) != kMacOpen || suffix.substr(suffix.size() - 2) != kMacClose)
    return RejectReason::unauthenticated;
  unsigned char given[kGloveMacBytes];
  const std::string_view hex = suffix.substr(kMacOpen.size(), kGloveMacHexChars);
  for (std::size_t i = 0; i < kGloveMacBytes; ++i) {
    const char a = hex[2 * i], b = hex[2 * i + 1];
    // lowercase only: one spelling per tag
    if ((a >= 'A' && a <= 'F') || (b >= 'A' && b <= 'F')) return RejectReason::unauthenticated;
    const int hi = hex_value(a), lo = hex_value(b);
    if (hi < 0 || lo < 0) return RejectReason::unauthenticated;
    given[i] = static_cast<unsigned char>(hi << 4 | lo);
  }
  unsigned char expected[kGloveMacBytes];
  tag(datagram.substr(0, at), expected);
  return sodium_memcmp(given, expected, kGloveMacBytes) == 0 ? RejectReason::none : RejectReason::bad_mac;
}

std::string GloveAuthenticator::sign(std::string_view frame, std::uint32_t boot) const {
  if (frame.empty() || frame.back() != '}') throw std::invalid_argument("sign: not a JSON object");
  std::string s(frame.substr(0, frame.size() - 1));
  s += ",\"boot\":" + std::to_string(boot);
  unsigned char t[kGloveMacBytes];
  tag(s, t);
  static constexpr char kHex[] = "0123456789abcdef";
  s += kMacOpen;
  for (const unsigned char b : t) {
    s += kHex[b >> 4];
    s += kHex[b & 0x0F];
  }
  s += kMacClose;
  return s;
}

RejectReason ReplayWindow::admit(std::uint32_t boot, std::uint32_t seq) {
  if (!started_) {
    if (resume_ && (boot < resume_->boot || (boot == resume_->boot && seq <= resume_->seq)))
      return RejectReason::replayed;
    new_boot_ = !resume_ || boot > resume_->boot;
    started_ = true;
    boot_ = boot;
    newest_ = seq;
    seen_ = 1;
    return RejectReason::none;
  }
  if (boot < boot_) return RejectReason::replayed;
  if (boot > boot_) {
    boot_ = boot;
    newest_ = seq;
    seen_ = 1;
    new_boot_ = true;
    return RejectReason::none;
  }
  if (seq > newest_) {
    const std::uint32_t step = seq - newest_;
    seen_ = step >= kWindowFrames ? 1 : (seen_ << step) | 1;
    newest_ = seq;
    return RejectReason::none;
  }
  const std::uint32_t behind = newest_ - seq;
  if (behind >= kWindowFrames || ((seen_ >> behind) & 1u) != 0) return RejectReason::replayed;
  seen_ |= std::uint64_t{1} << behind;
  return RejectReason::none;
}

std::optional<ReplayMark> ReplayWindow::newest() const {
  if (!started_) return resume_;
  return ReplayMark{boot_, newest_};
}

bool ReplayWindow::take_new_boot() {
  const bool b = new_boot_;
  new_boot_ = false;
  return b;
}

}  // namespace g2u
