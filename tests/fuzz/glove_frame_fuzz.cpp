// Fuzz target: glove protocol v1 datagrams (g2u::FrameDecoder) and the sequence tracker on the
// frames it accepts. The input is one or more datagrams separated by NUL bytes (NUL is never valid
// JSON, so a separator never hides a frame).
//
// Checks: a datagram over the size limit is `oversized`; a reject has a detail and an accepted
// frame none; an accepted frame holds only what docs/protocol.md allows (a wrist, values finite and
// within DecoderLimits, absent IMUs zero, a valid glove id, bat_v NaN or 0..10); decoding is
// deterministic; the tracker's verdicts follow its table (accept, time_restart, lost and dt_us per
// class), its counters add up to the frames given, and its rate and loss stay finite, loss in 0..1.
#include <cmath>
#include <cstring>
#include <string_view>

#include "fuzz/fuzz_check.hpp"
#include "g2u/frame_decoder.hpp"
#include "g2u/sequence_tracker.hpp"

namespace {

using g2u::fuzz::check;

bool valid_id_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
         c == '-';
}

bool within(const g2u::Vec3& v, double limit) {
  for (double x : {v.x, v.y, v.z}) {
    if (!std::isfinite(x) || std::fabs(x) > limit) return false;
  }
  return true;
}

bool is_zero(const g2u::Vec3& v) { return v.x == 0.0 && v.y == 0.0 && v.z == 0.0; }

void check_frame(const g2u::GloveFrame& f, const g2u::DecoderLimits& lim) {
  check(!f.glove_id.empty() && f.glove_id.size() <= lim.max_glove_id_chars, "glove id length %zu",
        f.glove_id.size());
  for (char c : f.glove_id)
    check(valid_id_char(c), "glove id character 0x%02x", static_cast<unsigned char>(c));
  check(f.has(g2u::ImuId::wrist), "accepted without a wrist (mask 0x%02x)", f.present_mask);
  check(f.present_mask < (1u << g2u::kImuCount), "present mask 0x%02x", f.present_mask);
  for (int i = 0; i < g2u::kImuCount; ++i) {
    const g2u::ImuSample& s = f.imu[static_cast<std::size_t>(i)];
    if (!f.has(static_cast<g2u::ImuId>(i))) {
      check(is_zero(s.acc_g) && is_zero(s.gyr_deg_s) && is_zero(s.mag_uT) && !s.has_mag,
            "absent IMU %d not zeroed", i);
      continue;
    }
    check(within(s.acc_g, lim.max_abs_acc_g), "IMU %d acc beyond the limit", i);
    check(within(s.gyr_deg_s, lim.max_abs_gyr_deg_s), "IMU %d gyr beyond the limit", i);
    check(within(s.mag_uT, lim.max_abs_mag_uT), "IMU %d mag beyond the limit", i);
    if (!s.has_mag) check(is_zero(s.mag_uT), "IMU %d mag set without has_mag", i);
  }
  check(std::isnan(f.bat_v) || (f.bat_v >= 0.0 && f.bat_v <= lim.max_bat_v), "bat_v %g", f.bat_v);
}

bool same_vec(const g2u::Vec3& a, const g2u::Vec3& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool same_frame(const g2u::GloveFrame& a, const g2u::GloveFrame& b) {
  if (a.glove_id != b.glove_id || a.seq != b.seq || a.t_us != b.t_us || a.present_mask != b.present_mask ||
      a.btn != b.btn || a.boot != b.boot || a.has_boot != b.has_boot)
    return false;
  if (std::memcmp(&a.bat_v, &b.bat_v, sizeof a.bat_v) != 0) return false;
  for (std::size_t i = 0; i < a.imu.size(); ++i) {
    const g2u::ImuSample &x = a.imu[i], &y = b.imu[i];
    if (!same_vec(x.acc_g, y.acc_g) || !same_vec(x.gyr_deg_s, y.gyr_deg_s) || !same_vec(x.mag_uT, y.mag_uT) ||
        x.has_mag != y.has_mag)
      return false;
  }
  return true;
}

void check_verdict(const g2u::SeqVerdict& v, const g2u::SequenceTrackerState& before, std::uint64_t t_us,
                   const g2u::SequenceTrackerParams& p) {
  using g2u::SeqClass;
  const bool accepted_class = v.cls == SeqClass::first || v.cls == SeqClass::in_order ||
                              v.cls == SeqClass::gap || v.cls == SeqClass::clock_jump ||
                              v.cls == SeqClass::restart;
  const bool restart_class =
      v.cls == SeqClass::first || v.cls == SeqClass::clock_jump || v.cls == SeqClass::restart;
  check(v.cls < SeqClass::count, "class %d", static_cast<int>(v.cls));
  check(v.accept == accepted_class, "%s: accept %d", g2u::to_string(v.cls), v.accept);
  check(v.time_restart == restart_class, "%s: time_restart %d", g2u::to_string(v.cls), v.time_restart);
  check(v.cls == SeqClass::first || before.started, "first class after the start");
  if (v.time_restart || !v.accept)
    check(v.dt_us == 0, "%s with dt_us %llu", g2u::to_string(v.cls),
          static_cast<unsigned long long>(v.dt_us));
  if (v.cls == SeqClass::in_order || v.cls == SeqClass::gap) {
    check(t_us >= before.newest_t_us && v.dt_us == t_us - before.newest_t_us, "%s: dt_us does not match t_us",
          g2u::to_string(v.cls));
  }
  if (v.cls == SeqClass::gap) {
    check(v.lost >= 1 && v.lost < p.max_gap_frames, "gap of %u lost", v.lost);
  } else if (v.cls != SeqClass::clock_jump) {
    check(v.lost == 0, "%s with %u lost", g2u::to_string(v.cls), v.lost);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static g2u::FrameDecoder decoder;
  static g2u::FrameDecoder second;
  const g2u::DecoderLimits& lim = decoder.limits();
  g2u::SequenceTracker tracker;
  std::uint64_t given = 0;
  std::string_view rest = g2u::fuzz::as_text(data, size);
  while (true) {
    const std::size_t nul = rest.find('\0');
    const std::string_view datagram = rest.substr(0, nul);
    g2u::GloveFrame frame;
    const g2u::RejectReason reason = decoder.decode(datagram, frame);
    check(reason < g2u::RejectReason::count, "reason %d", static_cast<int>(reason));
    if (datagram.size() > lim.max_datagram_bytes)
      check(reason == g2u::RejectReason::oversized, "%zu bytes rejected as %s", datagram.size(),
            g2u::to_string(reason));
    g2u::GloveFrame again;
    const g2u::RejectReason reason2 = second.decode(datagram, again);
    check(reason2 == reason, "decoded twice: %s then %s", g2u::to_string(reason), g2u::to_string(reason2));
    if (reason != g2u::RejectReason::none) {
      check(!decoder.last_detail().empty(), "reject %s without a detail", g2u::to_string(reason));
    } else {
      check(decoder.last_detail().empty(), "accepted with detail '%s'", decoder.last_detail().c_str());
      check_frame(frame, lim);
      check(same_frame(frame, again), "decoded twice, different frames");
      const g2u::SequenceTrackerState before = tracker.state();
      const g2u::SeqVerdict v = tracker.update(frame.seq, frame.t_us);
      ++given;
      check_verdict(v, before, frame.t_us, tracker.params());
      if (v.accept) check(tracker.state().newest_seq == frame.seq, "accepted but not the newest");
      const double rate = tracker.frame_rate_hz(), loss = tracker.loss_fraction();
      check(std::isfinite(rate) && rate >= 0.0, "frame rate %g", rate);
      check(std::isfinite(loss) && loss >= 0.0 && loss <= 1.0, "loss fraction %g", loss);
    }
    if (nul == std::string_view::npos) break;
    rest.remove_prefix(nul + 1);
  }
  std::uint64_t counted = 0;
  for (std::uint64_t n : tracker.counters().by_class) counted += n;
  check(counted == given, "tracker counted %llu of %llu frames", static_cast<unsigned long long>(counted),
        static_cast<unsigned long long>(given));
  return 0;
}
