// Fuzz target: the glove firmware's haptic command reader (g2u_fw/haptic_command.hpp) and the
// pattern player fed with what it reads. The input is a run of records separated by NUL bytes; each
// record is a 2-byte little-endian time step (ms of glove time) then one datagram.
//
// Checks: an accepted command is within the protocol's bounds (docs/protocol.md: level 0..9,
// intensity 0..1, period 20..5000 ms for a pulse, ttl 1..10000 ms) and an oversized datagram is
// too_long; decoding is deterministic; the console's encoder (app/haptic_json.hpp) writes the
// command back into a datagram that decodes to the same command (intensity to its 2 decimals); the
// player never drives the motors past the ttl of the last command, stops on a malformed datagram,
// keeps the duty within 0..1, and its log line is NUL-terminated within the buffer.
#include <cmath>
#include <cstring>
#include <string>
#include <string_view>

#include "app/haptic_json.hpp"
#include "fuzz/fuzz_check.hpp"
#include "g2u_fw/haptic_command.hpp"
#include "g2u_fw/haptic_player.hpp"

namespace {

using g2u::fuzz::check;
namespace fw = g2u::fw;

void check_bounds(const fw::HapticCommand& c) {
  check(c.level >= 0 && c.level <= fw::kMaxHapticLevel, "level %d", c.level);
  check(std::isfinite(c.intensity) && c.intensity >= 0.0 && c.intensity <= 1.0, "intensity %g", c.intensity);
  check(c.ttl_ms >= 1 && c.ttl_ms <= fw::kMaxHapticTtl_ms, "ttl_ms %u", c.ttl_ms);
  check(c.pattern == fw::HapticPatternKind::off || c.pattern == fw::HapticPatternKind::pulse ||
            c.pattern == fw::HapticPatternKind::continuous,
        "pattern %d", static_cast<int>(c.pattern));
  if (c.level > 0 && c.pattern == fw::HapticPatternKind::pulse)
    check(c.period_ms >= fw::kMinPulsePeriod_ms && c.period_ms <= fw::kMaxPulsePeriod_ms, "period_ms %u",
          c.period_ms);
}

bool same(const fw::HapticCommand& a, const fw::HapticCommand& b) {
  return a.seq == b.seq && a.level == b.level &&
         std::memcmp(&a.intensity, &b.intensity, sizeof(double)) == 0 && a.pattern == b.pattern &&
         a.period_ms == b.period_ms && a.ttl_ms == b.ttl_ms;
}

// The console's encoder over the decoded command, decoded again.
void check_round_trip(const fw::HapticCommand& c) {
  g2u::HapticCue cue;
  cue.level = c.level;
  cue.intensity = c.intensity;
  cue.pattern = static_cast<g2u::HapticPattern>(static_cast<int>(c.pattern));
  cue.period_ms = c.period_ms;
  cue.ttl_ms = c.ttl_ms;
  const std::string text = g2u::app::haptic_datagram(cue, c.seq);
  fw::HapticCommand back;
  const fw::HapticDecodeResult r = fw::decode_haptic(text.data(), text.size(), &back);
  check(r.ok(), "re-encoded '%s' rejected: %s %s", text.c_str(), fw::to_string(r.error), r.field);
  check(back.seq == c.seq && back.level == c.level && back.ttl_ms == c.ttl_ms, "'%s': seq/level/ttl changed",
        text.c_str());
  if (c.level > 0) {
    check(back.pattern == c.pattern, "'%s': pattern changed", text.c_str());
    check(std::fabs(back.intensity - c.intensity) <= 0.005 + 1e-12, "'%s': intensity %g became %g",
          text.c_str(), c.intensity, back.intensity);
    if (c.pattern == fw::HapticPatternKind::pulse) check(back.period_ms == c.period_ms, "period changed");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fw::HapticPlayer player;
  std::uint64_t now_us = 1'000'000;
  std::string_view rest = g2u::fuzz::as_text(data, size);
  while (!rest.empty()) {
    const std::size_t nul = rest.find('\0');
    std::string_view record = rest.substr(0, nul);
    rest.remove_prefix(nul == std::string_view::npos ? rest.size() : nul + 1);
    std::uint32_t step_ms = 0;
    for (int i = 0; i < 2 && !record.empty(); ++i) {
      step_ms |= static_cast<std::uint32_t>(static_cast<unsigned char>(record.front())) << (8 * i);
      record.remove_prefix(1);
    }
    now_us += static_cast<std::uint64_t>(step_ms) * 1000u;
    player.update(now_us);

    fw::HapticCommand cmd, cmd2;
    const fw::HapticDecodeResult r = fw::decode_haptic(record.data(), record.size(), &cmd);
    const fw::HapticDecodeResult r2 = fw::decode_haptic(record.data(), record.size(), &cmd2);
    check(r.error <= fw::HapticDecodeError::bad_pattern, "error %d", static_cast<int>(r.error));
    check(r.field != nullptr && r.error == r2.error && std::strcmp(r.field, r2.field) == 0,
          "not deterministic");
    if (record.size() > fw::kMaxHapticCommandBytes)
      check(r.error == fw::HapticDecodeError::too_long, "%zu bytes: %s", record.size(),
            fw::to_string(r.error));
    if (r.ok()) {
      check_bounds(cmd);
      check(same(cmd, cmd2), "decoded twice, different commands");
      check_round_trip(cmd);
    }

    const fw::HapticEvent e = player.on_datagram(record.data(), record.size(), now_us);
    const fw::HapticPlayer::State& s = player.state();
    if (!r.ok())
      check(!s.active && !player.output(now_us).on, "a malformed datagram left the motors running");
    if (s.active) {
      check(s.expires_us <= now_us + static_cast<std::uint64_t>(fw::kMaxHapticTtl_ms) * 1000u,
            "cue expires beyond the longest ttl");
      check(!player.output(s.expires_us).on, "motors on at the ttl");
    }
    const fw::MotorOutput out = player.output(now_us);
    check(out.duty >= 0.0 && out.duty <= 1.0 && (out.on || out.duty == 0.0), "duty %g", out.duty);
    char line[96];
    const std::size_t n = fw::format_haptic_event(e, line, sizeof line);
    check(n < sizeof line && std::memchr(line, '\0', sizeof line) != nullptr, "log line not terminated");
  }
  return 0;
}
