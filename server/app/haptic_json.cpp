// The console -> glove haptic datagram.
#include "app/haptic_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace g2u::app {

std::string haptic_datagram(const HapticCue& cue, std::uint32_t seq) {
  const int level = cue.level < 0 ? 0 : (cue.level > 9 ? 9 : cue.level);
  double intensity = std::isfinite(cue.intensity) ? cue.intensity : 0.0;
  intensity = intensity < 0.0 ? 0.0 : (intensity > 1.0 ? 1.0 : intensity);
  const HapticPattern pattern = level == 0 ? HapticPattern::off : cue.pattern;
  // The glove rejects (never clamps) a field outside its bounds (docs/protocol.md) and then stops
  // the motors: period_ms goes only with a pulse (20..5000 ms), and every cue, off included,
  // carries a ttl_ms within 1..10000. A continuous or off cue with "period_ms":0 used to be
  // refused, so level 3 never buzzed.
  const std::uint32_t ttl_ms = std::clamp<std::uint32_t>(cue.ttl_ms, 1, 10000);
  char period[32] = "";
  if (pattern == HapticPattern::pulse) {
    std::snprintf(period, sizeof period, ",\"period_ms\":%u",
                  std::clamp<std::uint32_t>(cue.period_ms, 20, 5000));
  }
  char buf[192];
  const int n = std::snprintf(buf, sizeof buf,
                              "{\"v\":1,\"type\":\"haptic\",\"seq\":%u,\"level\":%d,\"intensity\":%.2f,"
                              "\"pattern\":\"%s\"%s,\"ttl_ms\":%u}",
                              seq, level, level == 0 ? 0.0 : intensity, to_string(pattern), period, ttl_ms);
  return std::string(buf, static_cast<std::size_t>(n > 0 ? n : 0));
}

}  // namespace g2u::app
