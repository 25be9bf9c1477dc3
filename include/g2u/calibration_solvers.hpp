// Calibration solvers: pure functions over recorded samples, each returns a result with a quality or a
// refusal.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>

#include "g2u/calibration.hpp"
#include "g2u/math.hpp"
#include "g2u/types.hpp"

namespace g2u {

/// Outcome of a solver. When ok is false, value is default and reason says why.
template <class T>
struct SolveResult {
  bool ok = false;
  T value{};
  /// Fit quality in the unit of the value, lower is better: residual std-dev (gyro bias, deg/s),
  /// RMS angular spread (neutral pose, deg), RMS radial residual (magnetometer, uT), pooled std-dev
  /// of the two poses (finger range, deg). Also filled on most refusals, for the wizard to show.
  double quality = 0.0;
  /// Stable snake_case refusal code, empty when ok: too_few_samples, non_finite, moving,
  /// bias_implausible, insufficient_rotation, insufficient_coverage, not_ellipsoid, poor_fit,
  /// noisy, range_too_small.
  std::string reason;
  std::string detail;  ///< human text, e.g. "gyro std-dev 2.31 deg/s > 1.00"
};

// ---- Gyro bias from a still window ------------------------------------------------------------

/// A resting human hand trembles (8-12 Hz, up to ~0.2 deg: 11 deg/s peak) but does not move: the
/// movement checks judge the signals below the tremor band, and the bias is the window mean
/// whatever the tremor (it has zero mean).
struct GyroBiasParams {
  std::size_t min_samples = 100;  ///< fewer samples: too_few_samples. Default 100 (1 s at 100 Hz).
  /// Rate of the samples, Hz: sets the low-pass and the rotation integral (the wizard passes the
  /// measured rate). Default 100 Hz.
  double sample_rate_hz = 100.0;
  /// Cut-off of the low-pass (two first-order stages) applied before the std-dev checks, Hz; below
  /// the tremor band. 0 = raw samples. Default 2 Hz.
  double tremor_cutoff_hz = 2.0;
  double max_gyro_std_deg_s =
      1.0;  ///< per-axis std-dev of the low-passed gyro above this: moving. Default 1 deg/s.
  double max_acc_std_g =
      0.02;  ///< per-axis std-dev of the low-passed acc above this: moving. Default 0.02 g.
  /// The hand turned: largest angle of the integrated rate (window mean removed) from the start
  /// of the window above this: moving (a slow sway the std-dev check misses). A resting hand
  /// turns well under 1 deg (tremor ~0.2 deg); the glove's own boot zero-offset, applied ~1 s
  /// after power-up, shifts the mean rate once and reads as ~2 deg over 5 s. Default 5 deg.
  double max_rotation_deg = 5.0;
  double max_bias_deg_s = 30.0;  ///< |bias| component above this: bias_implausible. Default 30 deg/s.
};

/// Mean gyro over a still window of raw samples (sensor frame). quality = RMS over axes of the
/// raw gyro std-dev (noise and tremor), deg/s.
SolveResult<Vec3> solve_gyro_bias(std::span<const ImuSample> samples, const GyroBiasParams& params = {});

// ---- Neutral reference pose -------------------------------------------------------------------

struct NeutralPoseParams {
  std::size_t min_samples = 50;  ///< Default 50.
  double max_spread_deg = 3.0;   ///< any sample farther than this from the mean: moving. Default 3 deg.
};

/// Average orientation of a still window (Markley's quaternion average: the principal eigenvector of
/// sum q q^T, so q and -q count the same). quality = RMS angle to the mean, deg.
SolveResult<Quat> solve_neutral_pose(std::span<const Quat> orientations,
                                     const NeutralPoseParams& params = {});

// ---- Magnetometer hard/soft iron --------------------------------------------------------------

struct MagFitParams {
  std::size_t min_samples = 200;  ///< Default 200.
  /// Magnitude of the local field the corrected data should have, uT; 0 = from the fit (the radius
  /// of the sphere with the ellipsoid's volume). Default 0.
  double field_uT = 0.0;
  /// Smallest / largest eigenvalue of the centred sample covariance below this:
  /// insufficient_rotation (the data lies near a plane or a line). Default 0.05.
  double min_eigen_ratio = 0.05;
  /// Fraction of the 32 equal-area direction cells (4 latitude bands x 8 sectors) the corrected
  /// directions must visit: insufficient_coverage below. Default 0.4.
  double min_coverage = 0.4;
  /// RMS radial residual above this fraction of the field: poor_fit. Default 0.05.
  double max_residual_fraction = 0.05;
};

struct MagCalibration {
  Vec3 hard_iron_uT;                                           ///< ellipsoid centre, uT
  std::array<double, 9> soft_iron{1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< symmetric, row-major: maps onto the sphere
  double field_uT = 0.0;                                       ///< radius of the corrected sphere, uT
  double coverage = 0.0;                                       ///< fraction of direction cells visited, 0..1
};

/// General ellipsoid least-squares fit (algebraic, on centred and scaled data), then
/// soft_iron = field * sqrtm(M) for the fitted (x - c)^T M (x - c) = 1, so that
/// |soft_iron (raw - hard_iron)| = field. The symmetric soft iron is returned: any rotation of it
/// fits the data equally, the mounting carries the rotation. quality = RMS radial residual, uT.
SolveResult<MagCalibration> solve_mag_ellipsoid(std::span<const Vec3> mag_uT,
                                                const MagFitParams& params = {});

// ---- Finger open/closed range -----------------------------------------------------------------

struct FingerRangeParams {
  std::size_t min_samples = 20;  ///< per pose. Default 20.
  double min_range_deg = 30.0;   ///< closed - open below this: range_too_small. Default 30 deg.
  double max_noise_deg = 5.0;    ///< std-dev of either pose above this: noisy. Default 5 deg.
};

/// Means of the flex angles recorded in the open and in the closed pose (closed must be the larger:
/// + flex = closing). quality = pooled std-dev of the two poses, deg.
SolveResult<FingerRange> solve_finger_range(std::span<const double> open_flex_deg,
                                            std::span<const double> closed_flex_deg,
                                            const FingerRangeParams& params = {});

}  // namespace g2u
