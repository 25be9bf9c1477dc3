// Boot-time gyro zero-offset compensation (see zero_offset.hpp).
#include "g2u_fw/zero_offset.hpp"

#include <cmath>

namespace g2u::fw {

const char* to_string(ZeroOffsetStatus s) {
  switch (s) {
    case ZeroOffsetStatus::collecting:
      return "collecting";
    case ZeroOffsetStatus::moving:
      return "moving";
    case ZeroOffsetStatus::calibrated:
      return "calibrated";
    case ZeroOffsetStatus::failed:
      return "failed";
  }
  return "unknown";
}

void ZeroOffset::restart(std::uint64_t t_us, const std::array<ImuReading, kMaxImus>& imu, std::uint8_t mask) {
  state_.window_start_us = t_us;
  state_.count = 1;
  state_.mask = mask;
  for (std::size_t s = 0; s < kMaxImus; ++s) {
    state_.gyr_first[s] = imu[s].gyr_dps;
    state_.acc_first[s] = imu[s].acc_g;
    state_.gyr_sum[s] = imu[s].gyr_dps;
  }
}

ZeroOffsetStatus ZeroOffset::update(std::uint64_t t_us, const std::array<ImuReading, kMaxImus>& imu,
                                    std::uint8_t mask) {
  ZeroOffsetStatus& st = state_.status;
  if (st == ZeroOffsetStatus::calibrated || st == ZeroOffsetStatus::failed) return st;
  if (state_.count == 0 || mask != state_.mask) {
    restart(t_us, imu, mask);
    st = ZeroOffsetStatus::collecting;
    return st;
  }
  bool moved = false;
  for (std::size_t s = 0; s < kMaxImus && !moved; ++s) {
    if (((mask >> s) & 1u) == 0) continue;
    for (std::size_t i = 0; i < 3; ++i) {
      if (std::fabs(imu[s].gyr_dps[i] - state_.gyr_first[s][i]) > params_.max_gyro_dev_dps ||
          std::fabs(imu[s].acc_g[i] - state_.acc_first[s][i]) > params_.max_acc_dev_g) {
        moved = true;
      }
    }
  }
  if (moved) {
    ++state_.attempts;
    restart(t_us, imu, mask);
    st = state_.attempts >= params_.max_attempts ? ZeroOffsetStatus::failed : ZeroOffsetStatus::moving;
    return st;
  }
  for (std::size_t s = 0; s < kMaxImus; ++s) {
    for (std::size_t i = 0; i < 3; ++i) state_.gyr_sum[s][i] += imu[s].gyr_dps[i];
  }
  ++state_.count;
  const double elapsed_s = static_cast<double>(t_us - state_.window_start_us) * 1e-6;
  if (elapsed_s + 1e-9 >= params_.duration_s) {
    for (std::size_t s = 0; s < kMaxImus; ++s) {
      for (std::size_t i = 0; i < 3; ++i) {
        state_.offset_dps[s][i] = state_.gyr_sum[s][i] / static_cast<double>(state_.count);
      }
    }
    st = ZeroOffsetStatus::calibrated;
  } else {
    st = ZeroOffsetStatus::collecting;
  }
  return st;
}

void ZeroOffset::apply(int slot, ImuReading& r) const {
  if (state_.status != ZeroOffsetStatus::calibrated || slot < 0 || slot >= kMaxImus) return;
  const auto& off = state_.offset_dps[static_cast<std::size_t>(slot)];
  for (std::size_t i = 0; i < 3; ++i) r.gyr_dps[i] -= off[i];
}

}  // namespace g2u::fw
