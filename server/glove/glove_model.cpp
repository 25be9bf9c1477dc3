// The simulated glove board without I/O (see glove_model.hpp).
#include "glove/glove_model.hpp"

#include <cstring>
#include <stdexcept>

namespace g2u::glove {
namespace {

fw::GloveCoreParams core_params(const GloveModelParams& p) {
  fw::GloveCoreParams c;
  if (!fw::valid_glove_id(p.glove_id.c_str())) {
    throw std::invalid_argument("glove id '" + p.glove_id + "' is not 1..16 characters of [A-Za-z0-9_.-]");
  }
  std::strncpy(c.glove_id, p.glove_id.c_str(), fw::kMaxGloveIdChars);
  c.glove_id[fw::kMaxGloveIdChars] = '\0';
  c.layout_mask = static_cast<std::uint8_t>(p.layout_mask | 0x01);
  c.median_half_width = p.median_half_width;
  c.zero_offset_enabled = p.zero_offset;
  c.sign = p.sign;
  c.key = p.key;
  c.boot = p.boot;
  return c;
}

fw::ImuReading to_reading(const ImuSample& s) {
  fw::ImuReading r;
  r.acc_g = {s.acc_g.x, s.acc_g.y, s.acc_g.z};
  r.gyr_dps = {s.gyr_deg_s.x, s.gyr_deg_s.y, s.gyr_deg_s.z};
  r.mag_uT = {s.mag_uT.x, s.mag_uT.y, s.mag_uT.z};
  r.has_mag = s.has_mag;
  return r;
}

}  // namespace

SyntheticImuParams imu_params_for(const ScenarioSpec& spec, std::uint8_t layout_mask) {
  SyntheticImuParams p;
  p.layout_mask = static_cast<std::uint8_t>(layout_mask | 0x01);
  p.mag_mask = spec.mag_on_fingers ? p.layout_mask : 0x01;
  p.errors = spec.sensor;
  p.disturbances = spec.mag_disturbances;
  return p;
}

GloveModel::GloveModel(const GloveModelParams& p, const SyntheticImuParams& imu,
                       std::shared_ptr<const HandMotion> motion)
    : params_(p),
      motion_(std::move(motion)),
      imu_(imu, p.seed),
      core_(core_params(p)),
      scheduler_(fw::SampleScheduler::Params{p.rate_hz, 2}) {
  if (!motion_) throw std::invalid_argument("GloveModel needs a hand motion");
  if (!(p.rate_hz > 0.0) || p.rate_hz > 2000.0) throw std::invalid_argument("rate must be in (0, 2000] Hz");
  scheduler_.start(p.t0_us);
  core_.set_battery_hook({&GloveModel::battery_read, this});
}

double GloveModel::battery_read(void* ctx) {
  const auto* self = static_cast<const GloveModel*>(ctx);
  const double v =
      self->params_.battery_start_v - self->params_.battery_drain_v_per_h * self->now_t_s_ / 3600.0;
  return v > 3.0 ? v : 3.0;
}

ModelFrame GloveModel::frame(std::uint64_t k) {
  if (have_last_ && k <= last_k_) k = last_k_ + 1;
  have_last_ = true;
  last_k_ = k;
  ModelFrame f;
  f.k = k;
  f.t_us = t_us_of(k);
  f.t_s = t_s_of(k);
  now_t_s_ = f.t_s;
  last_raw_ = imu_.sample(*motion_, f.t_s);
  std::array<fw::ImuReading, fw::kMaxImus> raw{};
  for (std::size_t s = 0; s < raw.size(); ++s) raw[s] = to_reading(last_raw_[s]);
  const bool button = motion_->at(f.t_s).button;
  f.result = core_.sample(f.t_us, raw, imu_.params().layout_mask, button, buf_, sizeof buf_);
  f.seq = f.result.seq;
  f.bytes = std::string_view(buf_, f.result.len);
  return f;
}

}  // namespace g2u::glove
