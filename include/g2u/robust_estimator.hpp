// The `robust` wrist orientation estimator: gyro strapdown, inclination from an accelerometer
// low-passed in an almost-inertial frame, gyro-bias estimation at rest and in motion, and a slow,
// disturbance-gated magnetometer heading correction that falls back to 6-axis when the field is
// unusable. Designed after the description of VQF (Laidig & Seel 2022, Information Fusion 91).
//
// Frames: q = Rz(delta) * q_acc * q_gyr maps sensor to earth (ENU): q_gyr sensor -> almost-inertial
// frame I (gyro only), q_acc I -> E' (tilt corrected, heading free), delta the heading offset E' -> E
// from the magnetometer (north = +y). Without a magnetometer E is the sensor's heading at start.
#pragma once

#include <array>
#include <cstdint>

#include "g2u/estimator_input.hpp"
#include "g2u/math.hpp"
#include "g2u/types.hpp"

namespace g2u {

/// Tuning in user units, independent of the sample rate (time constants in seconds).
struct RobustEstimatorParams {
  /// Time constant of the accelerometer low-pass in the almost-inertial frame. Longer rejects more
  /// linear acceleration, shorter follows gyro drift faster. Default 3.0 s.
  double tau_acc_s = 3.0;
  /// Time constant of the heading correction from the magnetometer. Default 9.0 s.
  double tau_mag_s = 9.0;
  /// Use the magnetometer for heading when samples carry it (false: 6-axis). Default true.
  bool use_mag = true;
  /// Estimate the gyro bias while the sensor rests. Default true.
  bool rest_bias_estimation = true;
  /// Estimate the horizontal gyro bias in motion from the inclination correction. Default true.
  bool motion_bias_estimation = true;
  /// Estimate the vertical gyro bias in motion from the magnetometer's heading correction while
  /// the field is trusted (the accelerometer cannot see it). Default true.
  bool mag_bias_estimation = true;
  /// Time constant with which that vertical bias follows the heading correction (the integral
  /// term of the heading loop; >= 4 tau_mag keeps the loop without overshoot). Default 100 s.
  double mag_bias_time_s = 100.0;
  /// Detect magnetic disturbances (norm, dip vs a learned reference) and stop heading corrections
  /// while disturbed. Default true (false: every magnetometer sample corrects the heading).
  bool mag_disturbance_rejection = true;

  /// Initial bias uncertainty (1 sigma). Default 0.5 deg/s.
  double bias_sigma_init_deg_s = 0.5;
  /// Time in which the bias uncertainty grows back to its initial value. Default 100 s.
  double bias_forgetting_time_s = 100.0;
  /// Bias estimates are clipped to +-this per axis; a rate above it is never taken as rest. Default 2 deg/s.
  double bias_clip_deg_s = 2.0;
  /// Converged bias uncertainty reached in motion (sets the measurement noise). Default 0.1 deg/s.
  double bias_sigma_motion_deg_s = 0.1;
  /// Weight of the pseudo-measurement that keeps the unobservable vertical bias bounded in motion,
  /// relative to the horizontal ones. Default 1e-4.
  double bias_vertical_forgetting_factor = 1e-4;
  /// Converged bias uncertainty reached at rest. Default 0.03 deg/s.
  double bias_sigma_rest_deg_s = 0.03;

  /// Rest: gyro and acc within the thresholds of their low-passed values for this long. Default 1.5 s.
  double rest_min_time_s = 1.5;
  /// Low-pass time constant of the rest detector. Default 0.5 s.
  double rest_filter_tau_s = 0.5;
  /// Rest threshold on |gyr - lp(gyr)|. Default 2.0 deg/s.
  double rest_th_gyr_deg_s = 2.0;
  /// Rest threshold on |acc - lp(acc)|. Default 0.05 g (0.49 m/s^2).
  double rest_th_acc_g = 0.05;
  /// The rest thresholds apply to gyro and acc low-passed at this cut-off first, below the
  /// 8-12 Hz band of physiological tremor: a hand that only trembles rests (its mean rate is the
  /// bias). 0 = raw signals (VQF's detector, which a human hand never satisfies). Default 2 Hz.
  double rest_tremor_cutoff_hz = 2.0;

  /// Low-pass time constant of the field norm and dip used for disturbance detection. Default 0.05 s.
  double mag_current_tau_s = 0.05;
  /// Time constant with which the reference norm and dip follow an undisturbed field. Default 20 s.
  double mag_ref_tau_s = 20.0;
  /// Disturbed when |norm - ref| > this * ref. Default 0.1.
  double mag_norm_th = 0.1;
  /// Disturbed when |dip - ref| > this. Default 10 deg.
  double mag_dip_th_deg = 10.0;
  /// A different field that stays consistent this long while the sensor turns (>= mag_new_min_gyr)
  /// becomes the new reference. Default 20 s.
  double mag_new_time_s = 20.0;
  /// Same for the very first reference (no turning needed). Default 5 s.
  double mag_new_first_time_s = 5.0;
  /// Turning rate that counts toward mag_new_time_s. Default 20 deg/s.
  double mag_new_min_gyr_deg_s = 20.0;
  /// After a disturbance, the field must match the reference this long before it is used. Default 0.5 s.
  double mag_min_undisturbed_time_s = 0.5;
  /// After a disturbance the heading correction is this much faster, for (rejected time / factor).
  /// Default 2.0.
  double mag_rejection_factor = 2.0;
  /// Disturbed this long: the magnetometer is reported unusable (the estimator runs 6-axis until a
  /// consistent field returns or becomes the new reference). Default 60 s.
  double mag_unusable_time_s = 60.0;

  /// Screening limits for bad input.
  InputLimits limits;
};

/// Second-order Butterworth low-pass, direct form II transposed, coefficients for one dt.
struct LowPassCoefficients {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
  double init_time_s = 0.0;  ///< inputs are averaged this long before the filter runs (= tau)
};

/// State of an N-channel low-pass: averaging phase, then the filter.
template <int N>
struct LowPassState {
  std::array<double, N> z1{};
  std::array<double, N> z2{};
  std::array<double, N> sum{};
  double time_s = 0.0;   ///< time spent averaging
  double count = 0.0;    ///< samples averaged
  bool running = false;  ///< averaging done, the filter runs
};

/// Coefficients derived once from the params and a sample period.
struct RobustEstimatorCoefficients {
  double dt_s = 0.0;              ///< the sample period they were computed for
  LowPassCoefficients acc_lp;     ///< tau_acc_s
  LowPassCoefficients rest_lp;    ///< rest_filter_tau_s
  LowPassCoefficients tremor_lp;  ///< rest_tremor_cutoff_hz (pass-through when 0)
  double k_mag = 0.0;             ///< heading correction gain per sample
  double k_mag_bias = 0.0;        ///< vertical bias integral gain per sample, dt / mag_bias_time_s
  double k_mag_ref = 0.0;         ///< reference norm/dip follower gain per sample
  double k_mag_current = 0.0;     ///< current norm/dip low-pass gain per sample
  double bias_p0 = 0.0;           ///< initial bias variance, (rad/s)^2
  double bias_v = 0.0;            ///< bias process variance per sample, (rad/s)^2
  double bias_r_motion = 0.0;     ///< motion measurement variance, (rad/s)^2
  double bias_r_rest = 0.0;       ///< rest measurement variance, (rad/s)^2
};

/// Magnetometer status, as reported to the console.
enum class MagStatus : std::uint8_t {
  absent,     ///< no magnetometer data (or use_mag false): 6-axis
  learning,   ///< no reference field yet: heading not corrected yet
  ok,         ///< field matches the reference: heading corrected
  disturbed,  ///< field differs from the reference: heading held by the gyro
  unusable,   ///< disturbed longer than mag_unusable_time_s: 6-axis until a usable field returns
};

/// Everything that evolves; get/set it to save, restore and replay.
struct RobustEstimatorState {
  Quat q_gyr;                          ///< sensor -> I, gyro strapdown
  Quat q_acc;                          ///< I -> E', inclination correction
  double delta_rad = 0.0;              ///< heading offset E' -> E about up (+ counter-clockwise)
  Vec3 bias_rad_s;                     ///< gyro bias estimate, sensor frame
  std::array<double, 9> bias_p{};      ///< bias covariance, (rad/s)^2, row-major; 0 = not set up
  LowPassState<3> acc_lp;              ///< acc in I, g
  LowPassState<12> motion_lp;          ///< rotation matrix S -> E' (9) and R * bias (3)
  Vec3 last_acc_earth{0.0, 0.0, 1.0};  ///< low-passed acc direction in E' before the correction

  LowPassState<3> rest_gyr_lp;    ///< raw gyro, rad/s
  LowPassState<3> rest_acc_lp;    ///< acc, g
  LowPassState<3> tremor_gyr_lp;  ///< raw gyro below the tremor band, rad/s
  LowPassState<3> tremor_acc_lp;  ///< acc below the tremor band, g
  double rest_time_s = 0.0;       ///< time the rest conditions have held
  bool rest = false;              ///< at rest now

  bool mag_seen = false;     ///< the current norm/dip filter is initialised
  double mag_norm_uT = 0.0;  ///< low-passed field norm
  double mag_dip_rad = 0.0;  ///< low-passed dip angle (+ up)
  bool mag_ref_set = false;
  double mag_ref_norm_uT = 0.0;
  double mag_ref_dip_rad = 0.0;
  double mag_cand_norm_uT = 0.0;  ///< candidate for a new reference
  double mag_cand_dip_rad = 0.0;
  double mag_cand_time_s = 0.0;  ///< time the candidate stayed consistent (while turning)
  bool mag_disturbed = true;     ///< true until a reference exists
  double mag_undisturbed_time_s = 0.0;
  double mag_disturbed_time_s = 0.0;  ///< length of the current disturbance
  double mag_recovery_time_s = 0.0;   ///< remaining time of faster correction after a disturbance
  double mag_heading_updates = 0.0;   ///< heading corrections since the heading was (re)aligned
  /// Sensor up direction (row 3 of S -> E') and its product with the bias, first-order low-passed
  /// with tau_mag so they match the age of the heading correction (vertical bias from the mag).
  std::array<double, 4> mag_bias_lp{};
  bool mag_bias_lp_set = false;
  bool heading_output = false;           ///< an orientation with a heading has been returned
  double heading_step_rad = 0.0;         ///< heading re-alignment made by the latest update (+ ccw)
  std::uint64_t heading_alignments = 0;  ///< re-alignments after the first output
  MagStatus mag_status = MagStatus::absent;
  double mag_elapsed_s = 0.0;  ///< time since the previous magnetometer sample

  double coeff_dt_s = 0.0;  ///< sample period the coefficients were computed for (0: not yet)
  double dt_avg_s = 0.0;    ///< running average of dt; coefficients follow it when it drifts > 10 %
  EstimatorCounters counters;
};

class RobustEstimator {
 public:
  explicit RobustEstimator(const RobustEstimatorParams& params = {});

  /// One step from a sample in sensor units (deg/s, g, uT) over dt_s seconds since the previous
  /// sample. Bad samples are skipped and counted; the result is always a finite unit quaternion.
  /// Returns orientation(). Allocation-free, deterministic.
  Quat update(const ImuSample& s, double dt_s);
  /// Re-initialises the inclination from one sample after a gap or a persistent disagreement
  /// (Reacquisition): q_acc takes the smallest rotation that explains the accelerometer (the
  /// heading is kept), the accelerometer, motion and rest filters restart from the next sample,
  /// and the next trusted magnetometer sample restarts the heading alignment (a reported
  /// heading_step_rad()). Bias and field reference are kept. An unusable accelerometer
  /// (non-finite, zero, saturated) changes nothing. Returns orientation().
  Quat reacquire(const ImuSample& s);

  /// Sensor-to-earth, ENU, scalar first.
  Quat orientation() const;
  /// Orientation without the heading correction (sensor -> E').
  Quat orientation_6d() const;
  Vec3 bias_deg_s() const { return state_.bias_rad_s * kRadToDeg; }
  bool at_rest() const { return state_.rest; }
  MagStatus mag_status() const { return state_.mag_status; }
  /// The step by which the latest update re-aligned the heading frame (E turned about up), rad;
  /// 0 on every other update. A re-alignment is the start of an alignment to a magnetometer field
  /// (the first field after samples without one, or a changed field while the first reference is
  /// learned): a reference pose captured before it turns with it (ReferencePoseInput).
  double heading_step_rad() const { return state_.heading_step_rad; }

  const RobustEstimatorState& state() const { return state_; }
  void set_state(const RobustEstimatorState& s);
  void reset();
  const RobustEstimatorParams& params() const { return params_; }
  const RobustEstimatorCoefficients& coefficients() const { return coeffs_; }

  // Maths helpers, public so each can be tested alone.
  static RobustEstimatorCoefficients make_coefficients(const RobustEstimatorParams& p, double dt_s);
  static LowPassCoefficients butterworth(double tau_s, double dt_s);
  template <int N>
  static std::array<double, N> low_pass(const std::array<double, N>& x, const LowPassCoefficients& c,
                                        double dt_s, LowPassState<N>& s);
  /// Smallest rotation that turns the unit vector a onto +z.
  static Quat rotation_to_up(Vec3 a);
  /// Angle wrapped to (-pi, pi].
  static double wrap_pi(double a_rad);

 private:
  void update_coefficients(double dt_s);
  void update_rest(Vec3 gyr_rad_s, Vec3 acc_g, double dt_s);
  void update_acc(Vec3 acc_g, double dt_s);
  void update_bias(Vec3 omega_corr_rad_s, bool motion_valid);
  void update_mag(Vec3 mag_uT, double gyr_norm_rad_s, double dt_s);
  void update_mag_reference(double dt_s, double gyr_norm_rad_s);
  void correct_heading(Vec3 mag_e, double dt_s, bool trusted);
  void update_mag_bias(double omega_h_rad_s, double dt_s);

  RobustEstimatorParams params_;
  RobustEstimatorCoefficients coeffs_;
  RobustEstimatorState state_;
};

}  // namespace g2u
