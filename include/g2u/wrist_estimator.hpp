// The wrist orientation estimator behind one interface: Madgwick or `robust`, chosen by configuration.
#pragma once

#include <cstdint>
#include <variant>

#include "g2u/estimator_input.hpp"
#include "g2u/madgwick.hpp"
#include "g2u/math.hpp"
#include "g2u/robust_estimator.hpp"
#include "g2u/types.hpp"

namespace g2u {

enum class WristFilterKind : std::uint8_t { madgwick, robust };

/// "madgwick" / "robust".
const char* to_string(WristFilterKind k);
/// Parses "madgwick" / "robust"; false on anything else (out unchanged).
bool parse_wrist_filter_kind(const char* text, WristFilterKind& out);

struct WristEstimatorParams {
  WristFilterKind kind = WristFilterKind::robust;  ///< Default robust.
  /// Use the magnetometer when samples carry one (overrides the per-filter use_mag). Default true.
  bool use_mag = true;
  MadgwickParams madgwick;       ///< used when kind == madgwick
  RobustEstimatorParams robust;  ///< used when kind == robust
};

/// The evolving state of whichever filter runs.
using WristEstimatorState = std::variant<MadgwickState, RobustEstimatorState>;

/// A value type (no heap): copy it to fork, get/set its state to save, restore and replay.
class WristEstimator {
 public:
  explicit WristEstimator(const WristEstimatorParams& params = {});

  /// One step from a sample in sensor units (ImuSample: deg/s, g, uT; has_mag false -> 6-axis)
  /// over dt_s seconds since the previous sample (glove time). Bad input is skipped and counted
  /// (counters()); the result is always a finite unit quaternion, sensor-to-earth, ENU.
  Quat update(const ImuSample& s, double dt_s);
  /// Re-initialises the orientation from one sample (the filter's reacquire: inclination from the
  /// accelerometer, heading from the magnetometer when usable, else kept). For the pipeline's
  /// Reacquisition: after a gap in the glove stream or a persistent disagreement with the
  /// accelerometer. heading_step_rad() reports the heading re-alignment it made (Madgwick) or that
  /// the next update makes (robust). Returns orientation().
  Quat reacquire(const ImuSample& s);

  /// Sensor-to-earth, ENU, scalar first.
  Quat orientation() const;
  /// Restart from the initial state (counters are cleared too).
  void reset();
  WristEstimatorState state() const;
  /// Restores a state saved from an estimator of the same kind; false (and no change) otherwise.
  bool set_state(const WristEstimatorState& s);

  const EstimatorCounters& counters() const;
  /// Magnetometer status (Madgwick: ok when it used a field last step, else absent).
  MagStatus mag_status() const;
  /// Gyro bias estimate (robust only; zero for Madgwick), deg/s.
  Vec3 bias_deg_s() const;
  /// Heading re-alignment made by the latest update or reacquire (RobustEstimator::heading_step_rad;
  /// Madgwick makes one only in reacquire, from the magnetometer), rad.
  double heading_step_rad() const;
  WristFilterKind kind() const { return params_.kind; }
  const WristEstimatorParams& params() const { return params_; }

 private:
  WristEstimatorParams params_;
  std::variant<Madgwick, RobustEstimator> filter_;
  bool madgwick_used_mag_ = false;
};

/// When the wrist estimate must be re-acquired from the measurements (docs/estimators.md,
/// "Re-acquisition"). Durations are glove time (t_us). The estimate is judged by the difference
/// between the measured up (acc / |acc|) and the estimated one (the earth's up in the sensor
/// frame), averaged over blocks of samples in which the hand is quiet and |acc| ~ 1 g: tremor
/// (8-12 Hz) moves the accelerometer of a hand 6-8 cm from the wrist by 1-4 deg per sample and
/// averages out over a block; an unusable sample starts the block again.
struct ReacquisitionParams {
  /// Off: no gap or disagreement handling (the estimators integrate across gaps up to their
  /// max_dt as before). Default true.
  bool enabled = true;
  /// Frames further apart than this (glove time) are a gap: the estimate re-initialises from the
  /// frame after it instead of extrapolating that frame's rate across the gap, ms. Default 100 ms:
  /// the finger filter's and reference pose's max_dt_ms; above the 60 ms the safety arbiter rides
  /// through unchanged (Wi-Fi jitter); extrapolating a hand that starts or stops a tilt (4 rad/s^2,
  /// the `tilts` scenario) across 100 ms misses ~1 deg, across 250 ms 7 deg, across 1.5 s anything.
  double max_gap_ms = 100.0;
  /// ... and at least this many frame periods of the measured glove rate (a slow glove's frame
  /// period is not a gap). Default 5.
  double min_gap_frames = 5.0;
  /// Cut-off of the low-pass (two first-order stages) on the bias-corrected gyro before the quiet
  /// test: below the 8-12 Hz tremor band, as ReferencePose. Default 2 Hz.
  double gyro_filter_hz = 2.0;
  /// A sample is judged only while that filtered rate is below this: a hand turning that fast
  /// about the wrist and starting or stopping within 0.5 s accelerates the wrist IMU (~8 cm from
  /// the joint) by < 0.03 g, < 2 deg of apparent tilt ... Default 30 deg/s.
  double quiet_gyro_deg_s = 30.0;
  /// ... and | |acc| - 1 g | is below this (a hand accelerated along gravity by more is not judged;
  /// an uncalibrated MPU-9250 reads up to ~0.06 g off at rest). Default 0.1 g.
  double acc_norm_tol_g = 0.1;
  /// Disagreement: a block of disagree_ms whose mean difference exceeds disagree_deg
  /// re-initialises the estimate from the block's mean measured up. Default 5 deg (the tilt
  /// deadzone: an error the operator would fly on).
  double disagree_deg = 5.0;
  /// Default 100 ms (one tremor period).
  double disagree_ms = 100.0;
  /// Re-acquiring ends with the first block of agree_ms after the last re-initialisation whose
  /// mean difference is below agree_deg; a block above it re-initialises again from its mean.
  /// Default 2.5 deg (half the tilt deadzone).
  double agree_deg = 2.5;
  /// Default 50 ms (half a tremor period: tremor leaves at most ~2/3 of its amplitude in the mean).
  double agree_ms = 50.0;
  /// Re-acquiring ends after this even without agreement (a hand that never holds quiet, an
  /// accelerometer far from 1 g): the filter's own estimate then flies, as after start-up, ms.
  /// Default 1000 ms.
  double max_reacquire_ms = 1000.0;
};

/// Everything that evolves in the re-acquisition monitor.
struct ReacquisitionState {
  bool have_frame = false;
  std::uint64_t last_t_us = 0;
  bool reacquiring = false;
  std::uint64_t reacquiring_since_us = 0;  ///< glove time re-acquiring began
  std::uint64_t block_since_us = 0;        ///< the current block began after this frame
  Vec3 block_sum;                          ///< sum of (measured - estimated up) over the block
  std::uint32_t block_n = 0;               ///< samples in the block
  bool gyro_lp_set = false;
  Vec3 gyro_lp1_deg_s, gyro_lp2_deg_s;  ///< two low-pass stages of the bias-corrected gyro
  double error_deg = 0.0;               ///< measured vs estimated up, latest frame, deg
  double block_error_deg = 0.0;         ///< the same, mean of the latest completed block, deg
  std::uint64_t gaps = 0;               ///< re-initialisations after a gap
  std::uint64_t disagreements = 0;      ///< re-initialisations after a persistent disagreement
  std::uint64_t reinits = 0;            ///< every re-initialisation (gaps, disagreements, re-acquiring)
  std::uint64_t timeouts = 0;           ///< re-acquiring ended by max_reacquire_ms, not by agreement
};

/// What to do with one frame.
struct ReacquisitionStep {
  /// Re-initialise: WristEstimator::reacquire with this frame's sample, its acc replaced by up.
  bool reinitialise = false;
  Vec3 up;                   ///< the measured up to re-initialise from, sensor frame, unit
  bool reacquiring = false;  ///< the estimate is not trusted yet: no motion, Finger Lock held
};

/// Watches the wrist estimate against the accelerometer. Pure: glove time only.
class Reacquisition {
 public:
  explicit Reacquisition(const ReacquisitionParams& params = {}) : params_(params) {}

  /// Before the estimator's step: true when this frame follows a gap (dt_us from the sequence
  /// tracker, time_restart its verdict, rate_hz the measured glove rate, 0 unknown). The caller
  /// then re-initialises the estimator from this frame instead of updating it.
  bool is_gap(bool first, bool time_restart, std::uint64_t dt_us, double rate_hz) const;
  /// After the estimator's step (q its output, bias its gyro bias estimate): judges the estimate.
  /// gap: the estimator was re-initialised from this frame (is_gap): re-acquiring starts.
  ReacquisitionStep update(std::uint64_t t_us, const ImuSample& s, Quat q, Vec3 bias_deg_s, bool gap);

  bool reacquiring() const { return state_.reacquiring; }
  const ReacquisitionParams& params() const { return params_; }
  void set_params(const ReacquisitionParams& params) { params_ = params; }
  const ReacquisitionState& state() const { return state_; }
  void set_state(const ReacquisitionState& state) { state_ = state; }
  void reset() { state_ = {}; }

  /// Angle between the measured up (acc) and the estimated up (q: sensor -> earth), deg.
  static double inclination_error_deg(Vec3 acc, Quat q);

 private:
  void restart_block(std::uint64_t t_us);

  ReacquisitionParams params_;
  ReacquisitionState state_;
};

}  // namespace g2u
