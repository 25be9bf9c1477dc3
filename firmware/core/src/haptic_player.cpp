// Haptic pattern player: cue state, ttl expiry, pulse timing, event formatting.
#include "g2u_fw/haptic_player.hpp"

#include <cstdio>

namespace g2u::fw {
namespace {

bool same_cue(const HapticCommand& a, const HapticCommand& b) {
  return a.level == b.level && a.pattern == b.pattern && a.intensity == b.intensity &&
         a.period_ms == b.period_ms;
}

/// Wrap-aware "a is newer than b" for uint32 counters.
bool seq_newer(std::uint32_t a, std::uint32_t b) { return static_cast<std::int32_t>(a - b) > 0; }

}  // namespace

const char* to_string(HapticOffReason r) {
  switch (r) {
    case HapticOffReason::none:
      return "none";
    case HapticOffReason::boot:
      return "boot";
    case HapticOffReason::level_zero:
      return "level 0";
    case HapticOffReason::ttl_expired:
      return "ttl expired";
    case HapticOffReason::malformed:
      return "malformed";
  }
  return "unknown";
}

HapticEvent HapticPlayer::stop(HapticOffReason reason) {
  HapticEvent e;
  e.kind = HapticEvent::Kind::stopped;
  e.reason = reason;
  state_.active = false;
  state_.off_reason = reason;
  return e;
}

HapticEvent HapticPlayer::on_command(const HapticCommand& c, std::uint64_t now_us) {
  // A stale or repeated seq is ignored while a cue plays (datagrams may be reordered); once the
  // motors are off any seq is accepted, so a restarted console is obeyed at once.
  if (state_.active && state_.have_seq && !seq_newer(c.seq, state_.last_seq)) {
    HapticEvent e;
    e.kind = HapticEvent::Kind::ignored;
    e.cue = state_.cue;
    return e;
  }
  state_.have_seq = true;
  state_.last_seq = c.seq;
  const bool off = c.level == 0 || c.pattern == HapticPatternKind::off || c.intensity <= 0.0;
  if (off) {
    if (!state_.active) return {};
    return stop(HapticOffReason::level_zero);
  }
  const bool refresh = state_.active && same_cue(state_.cue, c);
  if (!refresh) state_.phase_us = now_us;
  state_.active = true;
  state_.cue = c;
  state_.expires_us = now_us + static_cast<std::uint64_t>(c.ttl_ms) * 1000u;
  state_.off_reason = HapticOffReason::none;
  HapticEvent e;
  e.kind = refresh ? HapticEvent::Kind::refreshed : HapticEvent::Kind::started;
  e.cue = c;
  return e;
}

HapticEvent HapticPlayer::on_malformed(const HapticDecodeResult& why, std::uint64_t /*now_us*/) {
  HapticEvent e;
  if (state_.active) {
    e = stop(HapticOffReason::malformed);
  } else {
    e.kind = HapticEvent::Kind::rejected;
    e.reason = HapticOffReason::malformed;
    state_.off_reason = HapticOffReason::malformed;
  }
  e.decode = why;
  return e;
}

HapticEvent HapticPlayer::on_datagram(const char* data, std::size_t len, std::uint64_t now_us) {
  HapticCommand c;
  const HapticDecodeResult r = decode_haptic(data, len, &c);
  if (!r.ok()) return on_malformed(r, now_us);
  return on_command(c, now_us);
}

HapticEvent HapticPlayer::update(std::uint64_t now_us) {
  if (state_.active && now_us >= state_.expires_us) return stop(HapticOffReason::ttl_expired);
  return {};
}

MotorOutput HapticPlayer::output(std::uint64_t now_us) const {
  if (!state_.active || now_us >= state_.expires_us) return {};
  const HapticCommand& c = state_.cue;
  if (c.pattern == HapticPatternKind::pulse) {
    const std::uint64_t period_us = static_cast<std::uint64_t>(c.period_ms) * 1000u;
    const std::uint64_t phase = (now_us - state_.phase_us) % period_us;
    if (phase >= period_us / 2) return {};
  }
  return {true, c.intensity};
}

std::size_t format_haptic_event(const HapticEvent& e, char* out, std::size_t cap) {
  if (cap == 0) return 0;
  out[0] = '\0';
  int n = 0;
  const HapticCommand& c = e.cue;
  switch (e.kind) {
    case HapticEvent::Kind::none:
    case HapticEvent::Kind::refreshed:
      return 0;
    case HapticEvent::Kind::started:
      if (c.pattern == HapticPatternKind::pulse) {
        n = std::snprintf(out, cap, "haptic level=%d pattern=%s intensity=%.2f period_ms=%u ttl_ms=%u",
                          c.level, to_string(c.pattern), c.intensity, c.period_ms, c.ttl_ms);
      } else {
        n = std::snprintf(out, cap, "haptic level=%d pattern=%s intensity=%.2f ttl_ms=%u", c.level,
                          to_string(c.pattern), c.intensity, c.ttl_ms);
      }
      break;
    case HapticEvent::Kind::stopped:
      if (e.reason == HapticOffReason::malformed) {
        n = std::snprintf(out, cap, "haptic off (malformed: %s%s%s)", to_string(e.decode.error),
                          e.decode.field[0] != '\0' ? " " : "", e.decode.field);
      } else {
        n = std::snprintf(out, cap, "haptic off (%s)", to_string(e.reason));
      }
      break;
    case HapticEvent::Kind::rejected:
      n = std::snprintf(out, cap, "haptic rejected (malformed: %s%s%s)", to_string(e.decode.error),
                        e.decode.field[0] != '\0' ? " " : "", e.decode.field);
      break;
    case HapticEvent::Kind::ignored:
      n = std::snprintf(out, cap, "haptic ignored (stale seq)");
      break;
  }
  if (n < 0) return 0;
  return static_cast<std::size_t>(n) < cap ? static_cast<std::size_t>(n) : cap - 1;
}

}  // namespace g2u::fw
