// Fuzz target: virtual-glove scenario files (glove/scenario.hpp: parse_scenario, Scenario). The
// input is the file's text.
//
// Checks: parse_scenario returns or throws ScenarioError (no other exception escapes); an accepted
// scenario has at least one keyframe, strictly increasing finite times within its duration, and
// the hand motion it makes is finite at any time (before, inside, at the end, after, looped),
// with a unit wrist quaternion.
#include <cmath>
#include <string>

#include "fuzz/fuzz_check.hpp"
#include "glove/scenario.hpp"

namespace {

using g2u::fuzz::check;
namespace gl = g2u::glove;

bool finite(const g2u::Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_spec(const gl::ScenarioSpec& s) {
  check(!s.keyframes.empty(), "no keyframes");
  double prev = -INFINITY;
  for (const gl::Keyframe& k : s.keyframes) {
    check(std::isfinite(k.t_s) && k.t_s > prev, "keyframe times not strictly increasing (%g after %g)", k.t_s,
          prev);
    prev = k.t_s;
    check(std::isfinite(k.roll_deg) && std::isfinite(k.pitch_deg) && std::isfinite(k.yaw_deg) &&
              finite(k.pos_m),
          "keyframe at %g s not finite", k.t_s);
    for (double f : k.flex_deg) check(std::isfinite(f), "flex not finite at %g s", k.t_s);
  }
  check(std::isfinite(s.duration_s) && s.duration_s >= s.keyframes.back().t_s,
        "duration %g before the last keyframe", s.duration_s);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(g2u::fuzz::as_text(data, size));
  gl::ScenarioSpec spec;
  try {
    spec = gl::parse_scenario(text, "fuzz.json");
  } catch (const gl::ScenarioError& e) {
    check(e.what()[0] != '\0', "a scenario error without a message");
    return 0;
  }
  check_spec(spec);
  const gl::Scenario motion(spec, size);
  const double d = spec.duration_s;
  for (double t : {-1.0, 0.0, 0.37 * d, 0.5 * d, d, d + 0.01, 2.5 * d + 1.0, 1e6}) {
    const gl::HandState h = motion.at(t);
    const g2u::Quat& q = h.wrist_q;
    const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    check(std::isfinite(n) && std::fabs(n - 1.0) < 1e-6, "wrist quaternion norm %g at t %g", n, t);
    check(finite(h.pos_m), "hand position not finite at t %g", t);
    for (double f : h.flex_deg) check(std::isfinite(f), "flex not finite at t %g", t);
  }
  return 0;
}
