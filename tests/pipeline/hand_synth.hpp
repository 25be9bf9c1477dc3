// Test helper: synthetic glove frames (wrist + finger IMUs) from a known hand/finger trajectory.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "g2u/types.hpp"

namespace g2u::test {

/// Ground truth of the hand at one instant.
struct HandTruth {
  Quat wrist_q;                                 ///< hand-to-earth (ENU)
  Vec3 wrist_rate_deg_s;                        ///< hand frame
  std::array<double, kFingerCount> flex_deg{};  ///< + closing, about hand +y
  std::array<double, kFingerCount> flex_rate_deg_s{};
  std::array<double, kFingerCount> flex_acc_deg_s2{};
  Vec3 lin_acc_hand_g;  ///< linear acceleration of the hand, hand frame (all IMUs)
};

/// Sensor imperfections of the synthetic glove.
struct SynthNoise {
  double gyro_sigma_deg_s = 0.0;
  double acc_sigma_g = 0.0;
  std::array<Vec3, kImuCount> gyro_bias_deg_s{};
  double lever_m = 0.03;   ///< finger IMU distance from the knuckle (adds tangential/centripetal acc)
  bool wrist_mag = false;  ///< the wrist IMU carries a magnetometer reading of field_enu_uT
  Vec3 field_enu_uT{0.0, 19.0, -45.0};
  double mag_sigma_uT = 0.0;
};

class GloveSynth {
 public:
  explicit GloveSynth(std::uint64_t seed, SynthNoise noise = {}) : rng_(seed), noise_(noise) {}

  /// A frame with the wrist and the fingers in finger_mask (bit i = finger i, thumb = 0).
  GloveFrame frame(std::uint64_t t_us, const HandTruth& h, unsigned finger_mask) {
    GloveFrame f;
    f.t_us = t_us;
    f.seq = seq_++;
    const Vec3 up_hand = rotate(conj(h.wrist_q), Vec3{0, 0, 1});  // specific force at rest, g
    f.imu[0].acc_g = up_hand + h.lin_acc_hand_g + acc_noise();
    f.imu[0].gyr_deg_s = h.wrist_rate_deg_s + noise_.gyro_bias_deg_s[0] + gyro_noise();
    if (noise_.wrist_mag) {
      f.imu[0].has_mag = true;
      f.imu[0].mag_uT =
          rotate(conj(h.wrist_q), noise_.field_enu_uT) +
          Vec3{gauss(noise_.mag_sigma_uT), gauss(noise_.mag_sigma_uT), gauss(noise_.mag_sigma_uT)};
    }
    f.present_mask = 1u;
    for (int i = 0; i < kFingerCount; ++i) {
      if (!((finger_mask >> i) & 1u)) continue;
      const double th = h.flex_deg[i] * kDegToRad;
      const double w = h.flex_rate_deg_s[i] * kDegToRad;
      const double a = h.flex_acc_deg_s2[i] * kDegToRad;
      // Position r*(cos th, 0, -sin th) in the (still) hand frame, differentiated twice.
      const double r = noise_.lever_m;
      const Vec3 lin{r * (-a * std::sin(th) - w * w * std::cos(th)), 0.0,
                     r * (-a * std::cos(th) + w * w * std::sin(th))};
      const Vec3 sf_hand = up_hand + h.lin_acc_hand_g + lin / kGravity_m_s2;
      const Quat finger_in_hand = from_axis_angle({0, 1, 0}, th);
      ImuSample& s = f.imu[i + 1];
      s.acc_g = rotate(conj(finger_in_hand), sf_hand) + acc_noise();
      s.gyr_deg_s = rotate(conj(finger_in_hand), h.wrist_rate_deg_s) + Vec3{0, h.flex_rate_deg_s[i], 0} +
                    noise_.gyro_bias_deg_s[i + 1] + gyro_noise();
      f.present_mask = static_cast<std::uint8_t>(f.present_mask | (1u << (i + 1)));
    }
    return f;
  }

 private:
  Vec3 gyro_noise() {
    return {gauss(noise_.gyro_sigma_deg_s), gauss(noise_.gyro_sigma_deg_s), gauss(noise_.gyro_sigma_deg_s)};
  }
  Vec3 acc_noise() {
    return {gauss(noise_.acc_sigma_g), gauss(noise_.acc_sigma_g), gauss(noise_.acc_sigma_g)};
  }
  double gauss(double sigma) {
    if (sigma <= 0.0) return 0.0;
    return sigma * normal_(rng_);
  }

  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  SynthNoise noise_;
  std::uint32_t seq_ = 0;
};

inline constexpr unsigned kIndexMiddle = (1u << 1) | (1u << 2);

}  // namespace g2u::test
