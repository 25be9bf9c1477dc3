// The simulated glove board without I/O: hand motion -> synthetic IMUs -> firmware core -> protocol
// v1 frames. Deterministic: frame k depends only on the motion, the params and the seed.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "g2u_fw/glove_core.hpp"
#include "g2u_fw/sample_scheduler.hpp"
#include "glove/hand_motion.hpp"
#include "glove/scenario.hpp"
#include "glove/synthetic_imu.hpp"

namespace g2u::glove {

struct GloveModelParams {
  std::string glove_id = "G2U-SIM";  ///< "glove" field ([A-Za-z0-9_.-], 1..16 chars)
  double rate_hz = 200.0;            ///< sampling and frame rate, Hz; default 200
  std::uint64_t seed = 1;            ///< sensor errors and tremor phases; same seed -> same bytes
  std::uint8_t layout_mask = 0x0F;   ///< IMUs fitted (bit index_of(ImuId)); default wrist+thumb+index+middle
  std::uint64_t t0_us = 1000000;     ///< glove clock at sample 0, us (the board booted 1 s earlier)
  int median_half_width = 1;         ///< firmware median window half-width
  bool zero_offset = true;           ///< firmware boot gyro zero-offset
  double battery_start_v = 4.15;     ///< simulated cell voltage at t = 0, V
  double battery_drain_v_per_h = 0.3;  ///< simulated discharge, V per hour
  /// Authenticated frames (docs/protocol.md): sign every frame with key, boot counter `boot`.
  bool sign = false;
  fw::GloveKey key{};
  std::uint32_t boot = 0;
};

/// Sensor model parameters for a scenario and layout (the scenario's "sensor" settings).
SyntheticImuParams imu_params_for(const ScenarioSpec& spec, std::uint8_t layout_mask);

/// One generated frame.
struct ModelFrame {
  std::string_view bytes;  ///< the datagram (valid until the next call); empty if the core refused
  std::uint64_t k = 0;     ///< sample index
  std::uint32_t seq = 0;
  std::uint64_t t_us = 0;  ///< glove clock of the sample
  double t_s = 0.0;        ///< motion time of the sample (k / rate)
  fw::SampleResult result{};
};

class GloveModel {
 public:
  GloveModel(const GloveModelParams& p, const SyntheticImuParams& imu,
             std::shared_ptr<const HandMotion> motion);

  /// Generates sample k (k must exceed the previous one; skipped indices are never sampled, like a
  /// late firmware tick).
  ModelFrame frame(std::uint64_t k);
  /// The next sample after the last one.
  ModelFrame next() { return frame(have_last_ ? last_k_ + 1 : 0); }

  /// Glove clock and motion time of sample k.
  std::uint64_t t_us_of(std::uint64_t k) const { return scheduler_.deadline_us(k); }
  double t_s_of(std::uint64_t k) const { return static_cast<double>(t_us_of(k) - params_.t0_us) * 1e-6; }

  const GloveModelParams& params() const { return params_; }
  fw::GloveCore& core() { return core_; }
  const fw::GloveCore& core() const { return core_; }
  const SyntheticImu& imu() const { return imu_; }
  const HandMotion& motion() const { return *motion_; }
  /// The raw synthetic readings of the last sample (before the firmware's filter).
  const ImuSet& last_raw() const { return last_raw_; }

 private:
  static double battery_read(void* ctx);
  GloveModelParams params_;
  std::shared_ptr<const HandMotion> motion_;
  SyntheticImu imu_;
  fw::GloveCore core_;
  fw::SampleScheduler scheduler_;
  ImuSet last_raw_{};
  double now_t_s_ = 0.0;
  bool have_last_ = false;
  std::uint64_t last_k_ = 0;
  char buf_[fw::kMaxDatagramBytes]{};
};

}  // namespace g2u::glove
