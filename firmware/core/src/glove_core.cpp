// The glove firmware core (see glove_core.hpp).
#include "g2u_fw/glove_core.hpp"

namespace g2u::fw {

GloveCore::GloveCore(const GloveCoreParams& p)
    : params_(p), zero_(p.zero_offset), button_(p.button), battery_(p.battery) {
  params_.glove_id[kMaxGloveIdChars] = '\0';
  for (auto& m : median_) m.set_half_width(p.median_half_width);
}

SampleResult GloveCore::sample(std::uint64_t t_us, const std::array<ImuReading, kMaxImus>& raw,
                               std::uint8_t read_ok_mask, bool button_raw, char* out, std::size_t cap) {
  FrameContent c;
  c.t_us = t_us;
  c.present_mask = static_cast<std::uint8_t>(read_ok_mask & params_.layout_mask);
  for (std::size_t s = 0; s < kMaxImus; ++s) {
    if (((c.present_mask >> s) & 1u) == 0) continue;
    ImuReading r = raw[s];
    r.has_mag = r.has_mag && params_.send_mag;
    median_[s].update(r.acc_g.data(), r.gyr_dps.data(), r.has_mag ? r.mag_uT.data() : nullptr);
    c.imu[s] = r;
  }
  SampleResult res;
  if (params_.zero_offset_enabled) {
    res.zero = zero_.update(t_us, c.imu, c.present_mask);
    for (std::size_t s = 0; s < kMaxImus; ++s) zero_.apply(static_cast<int>(s), c.imu[s]);
  } else {
    res.zero = ZeroOffsetStatus::failed;
  }
  res.button = button_.update(button_raw, t_us);
  c.btn = res.button ? 1u : 0u;
  c.bat_v = battery_.update(t_us);
  c.seq = seq_;
  res.len = encode_frame(params_.glove_id, c, out, cap, &res.error);
  if (res.len > 0 && params_.sign) {
    res.len = sign_frame(params_.key, params_.boot, out, res.len, cap);
    if (res.len == 0) res.error = EncodeError::buffer_too_small;
  }
  if (res.len > 0) {
    res.seq = seq_++;
    ++counters_.frames;
  } else {
    ++counters_.encode_errors;
  }
  return res;
}

HapticEvent GloveCore::on_datagram(const char* data, std::size_t len, std::uint64_t now_us) {
  const HapticEvent e = haptics_.on_datagram(data, len, now_us);
  if (e.kind == HapticEvent::Kind::rejected ||
      (e.kind == HapticEvent::Kind::stopped && e.reason == HapticOffReason::malformed)) {
    ++counters_.haptic_bad;
  } else {
    ++counters_.haptic_ok;
  }
  return e;
}

}  // namespace g2u::fw
