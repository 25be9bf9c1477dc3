// The wrist orientation estimator behind one interface: Madgwick or `robust`, chosen by configuration.
#pragma once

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
  /// Heading re-alignment made by the latest update (robust only, RobustEstimator::heading_step_rad;
  /// zero for Madgwick), rad.
  double heading_step_rad() const;
  WristFilterKind kind() const { return params_.kind; }
  const WristEstimatorParams& params() const { return params_; }

 private:
  WristEstimatorParams params_;
  std::variant<Madgwick, RobustEstimator> filter_;
  bool madgwick_used_mag_ = false;
};

}  // namespace g2u
