// The console -> glove haptic datagram.
#include "app/haptic_json.hpp"

#include <cmath>
#include <cstdio>

namespace g2u::app {

std::string haptic_datagram(const HapticCue& cue, std::uint32_t seq) {
  const int level = cue.level < 0 ? 0 : (cue.level > 9 ? 9 : cue.level);
  double intensity = std::isfinite(cue.intensity) ? cue.intensity : 0.0;
  intensity = intensity < 0.0 ? 0.0 : (intensity > 1.0 ? 1.0 : intensity);
  const HapticPattern pattern = level == 0 ? HapticPattern::off : cue.pattern;
  char buf[192];
  const int n = std::snprintf(buf, sizeof buf,
                              "{\"v\":1,\"type\":\"haptic\",\"seq\":%u,\"level\":%d,\"intensity\":%.2f,"
                              "\"pattern\":\"%s\",\"period_ms\":%u,\"ttl_ms\":%u}",
                              seq, level, level == 0 ? 0.0 : intensity, to_string(pattern),
                              cue.period_ms, cue.ttl_ms);
  return std::string(buf, static_cast<std::size_t>(n > 0 ? n : 0));
}

}  // namespace g2u::app
