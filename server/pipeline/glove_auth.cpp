// Authenticated glove frames, console side (see glove_auth.hpp).
#include "g2u/glove_auth.hpp"

#include <sodium.h>

#include <cstring>
#include <stdexcept>

namespace g2u {

namespace {

constexpr std::string_view kMacOpen = ",\"mac\":\"";
constexpr std::string_view kMacClose = "\"}";

// Exactly 2 * n hex digits (either case) -> n bytes; libsodium's decoder runs in constant time.
bool decode_hex(std::string_view hex, unsigned char* out, std::size_t n) {
  if (hex.size() != 2 * n) return false;
  std::size_t len = 0;
  const char* end = nullptr;
  return sodium_hex2bin(out, n, hex.data(), hex.size(), nullptr, &len, &end) == 0 && len == n &&
         end == hex.data() + hex.size();
}

// Appends n bytes as 2 * n lowercase hex digits.
void append_hex(std::string& s, const unsigned char* bytes, std::size_t n) {
  const std::size_t at = s.size();
  s.resize(at + 2 * n + 1);  // sodium_bin2hex writes a terminating NUL
  sodium_bin2hex(s.data() + at, 2 * n + 1, bytes, n);
  s.pop_back();
}

}  // namespace

std::optional<GloveKey> parse_glove_key(std::string_view hex) {
  GloveKey k{};
  if (!decode_hex(hex, k.data(), k.size())) return std::nullopt;
  return k;
}

std::string glove_key_hex(const GloveKey& key) {
  std::string s;
  append_hex(s, key.data(), key.size());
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
  const std::string_view hex = suffix.substr(kMacOpen.size(), kGloveMacHexChars);
  // lowercase only: one spelling per tag
  if (hex.find_first_of("ABCDEF") != std::string_view::npos) return RejectReason::unauthenticated;
  unsigned char given[kGloveMacBytes];
  if (!decode_hex(hex, given, kGloveMacBytes)) return RejectReason::unauthenticated;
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
  s += kMacOpen;
  append_hex(s, t, kGloveMacBytes);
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
