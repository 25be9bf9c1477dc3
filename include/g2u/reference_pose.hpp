// Reference pose of the hand: Reset pose, Zero-back alignment and Finger Lock; produces the HandPose.
//
// Relative orientation: q_rel = conj(q_ref) * q (q maps hand -> earth ENU; hand x fingertips,
// y left/thumb side, z out of the back of the hand). q_rel is decomposed as intrinsic Z-Y'-X''
// angles in the reference's own frame (q_rel = Rz(yaw) * Ry(pitch) * Rx(roll)):
//   tilt_forward_deg = +pitch  (rotation about +y moves x toward -z: fingertips down)
//   tilt_right_deg   = +roll   (rotation about +x moves y (left) up: right side down)
//   yaw_left_deg     = +yaw    (rotation about +z: counter-clockwise seen from above)
// Being in the reference's frame, the angles do not depend on the heading the operator faces.
#pragma once

#include <array>
#include <cstdint>

#include "g2u/types.hpp"

namespace g2u {

struct ReferencePoseParams {
  /// Tilt (forward or right) beyond this counts as the wrist commanding motion, deg. Keep equal to
  /// the control mapping's forward/right deadzone. Default 5 deg.
  double deadzone_tilt_deg = 5.0;
  /// Yaw beyond this counts as the wrist commanding motion, deg. Keep equal to the control
  /// mapping's yaw deadzone. Default 8 deg.
  double deadzone_yaw_deg = 8.0;
  /// Finger Lock stays engaged this long after the hand returns inside the deadzone, ms. Default 500.
  double lock_holdoff_ms = 500.0;
  /// The hand is still while |wrist rate| (bias-corrected, low-passed: still_filter_hz) is below
  /// this, deg/s. Default 3 deg/s.
  double still_gyro_deg_s = 3.0;
  /// Cut-off of the low-pass (two first-order stages) applied to the bias-corrected wrist rate
  /// before the still test, Hz: below the 8-12 Hz band of physiological tremor, so a hand that
  /// only trembles is still (0.2 deg of tremor at 9 Hz is 11 deg/s peak, 0.5 deg/s after it);
  /// 0 = no low-pass. Default 2 Hz.
  double still_filter_hz = 2.0;
  /// Quasi-static after being still this long, ms. Default 500 ms.
  double still_min_ms = 500.0;
  /// Zero-back works only within this angle of the reference, deg. Default 3 deg.
  double zero_back_max_deg = 3.0;
  /// Zero-back moves the reference toward the current orientation at most this fast, deg/s
  /// (0 disables Zero-back). Default 0.5 deg/s.
  double zero_back_rate_deg_s = 0.5;
  /// Frames further apart than this do not advance the still timer or Zero-back, ms. Default 100.
  double max_dt_ms = 100.0;
};

/// Input of one step, from one glove frame.
struct ReferencePoseInput {
  std::uint64_t t_us = 0;  ///< glove time of the frame
  Quat wrist_q;            ///< wrist estimate, hand -> earth (ENU), unit
  Vec3 wrist_rate_deg_s;   ///< calibrated wrist gyro, hand frame, deg/s
  Vec3 wrist_bias_deg_s;   ///< the estimator's gyro bias estimate (subtracted for the still test), deg/s
  /// The wrist estimator re-aligned its heading frame in this step (earth turned about up by this,
  /// + counter-clockwise; WristEstimator::heading_step_rad), rad: the reference turns with it, so
  /// the relative attitude does not jump. Default 0.
  double heading_step_rad = 0.0;
  std::array<FingerState, kFingerCount> fingers{};  ///< from the finger filter, copied to the pose
  std::uint32_t btn = 0;                            ///< glove button bits; a rising bit 0 resets the pose
  bool reset_requested = false;   ///< console's Reset pose (one shot, e.g. POST /api/pose/reset)
  bool motion_requested = false;  ///< optional: the latest FlightIntent requests motion
  /// The wrist estimate is being re-acquired after a gap or a disagreement (Pipeline, Reacquisition):
  /// a Finger Lock engaged when frames stopped stays engaged and its hold-off counts from the last
  /// such frame (the first time the hand is seen at neutral), and Zero-back pauses. Default false.
  bool reacquiring = false;
};

/// Hand attitude relative to the reference, deg (signs in the file comment).
struct HandAttitude {
  double tilt_forward_deg = 0.0;
  double tilt_right_deg = 0.0;
  double yaw_left_deg = 0.0;
};

struct ReferencePoseCounters {
  std::uint64_t rejected_q = 0;         ///< non-finite or non-unit wrist_q: neutral pose, lock engaged
  std::uint64_t resets = 0;             ///< reference captured (button, request or set_reference)
  double zero_back_total_deg = 0.0;     ///< total angle Zero-back has moved the reference
  std::uint64_t heading_reanchors = 0;  ///< reference turned with an estimator heading re-alignment
};

/// Everything that evolves in the reference pose.
struct ReferencePoseState {
  bool reference_set = false;
  Quat ref_q;               ///< the neutral orientation, hand -> earth
  bool have_frame = false;  ///< last_t_us and last_btn are valid
  std::uint64_t last_t_us = 0;
  std::uint32_t last_btn = 0;
  bool still = false;                  ///< filtered rate below the still threshold now
  bool still_filter_set = false;       ///< the still low-pass holds a value (restarts after a gap)
  Vec3 still_lp1_deg_s;                ///< first low-pass stage of the bias-corrected rate
  Vec3 still_lp2_deg_s;                ///< second stage: the rate the still test judges
  std::uint64_t still_since_us = 0;    ///< glove time the current still period began
  bool lock_holdoff = false;           ///< a hold-off is running since last_motion_t_us
  std::uint64_t last_motion_t_us = 0;  ///< last frame with the wrist outside the deadzone
  ReferencePoseCounters counters;
};

class ReferencePose {
 public:
  explicit ReferencePose(const ReferencePoseParams& params = {});

  /// One step per glove frame, in glove-time order. Returns the pose with the reference applied.
  HandPose update(const ReferencePoseInput& in);

  /// Sets the reference explicitly (e.g. restored from calibration).
  void set_reference(Quat ref_q);
  void clear_reference() {
    state_.reference_set = false;
    state_.ref_q = Quat{};
  }

  const ReferencePoseParams& params() const { return params_; }
  void set_params(const ReferencePoseParams& params) { params_ = params; }
  const ReferencePoseState& state() const { return state_; }
  void set_state(const ReferencePoseState& state) { state_ = state; }
  void reset() { state_ = {}; }

  /// Attitude of a relative orientation (see the file comment), deg.
  static HandAttitude attitude_of(Quat q_rel);
  /// True when the attitude is outside the deadzones of params.
  static bool outside_deadzone(const HandAttitude& a, const ReferencePoseParams& params);

 private:
  bool reset_edge(const ReferencePoseInput& in) const;
  void update_still(const ReferencePoseInput& in, double dt_s);
  void zero_back(Quat q, double dt_s);
  bool finger_lock(std::uint64_t t_us, bool motion, bool reacquiring);

  ReferencePoseParams params_;
  ReferencePoseState state_;
};

}  // namespace g2u
