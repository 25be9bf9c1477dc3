// Calibration solvers over recorded windows; Eigen stays inside this file (never in a public header).
#include "g2u/calibration_solvers.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

namespace g2u {

namespace {

template <class T>
SolveResult<T> refuse(const char* reason, const std::string& detail, double quality = 0.0) {
  SolveResult<T> r;
  r.reason = reason;
  r.detail = detail;
  r.quality = quality;
  return r;
}

std::string fmt(const char* f, double a, double b) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

/// Running mean and variance per axis (Welford), for the stillness checks.
struct AxisStats {
  Vec3 mean;
  Vec3 m2;
  std::size_t n = 0;
  void add(Vec3 v) {
    ++n;
    const Vec3 d = v - mean;
    mean = mean + d / static_cast<double>(n);
    const Vec3 d2 = v - mean;
    m2 = m2 + Vec3{d.x * d2.x, d.y * d2.y, d.z * d2.z};
  }
  Vec3 std_dev() const {
    const double k = n > 1 ? 1.0 / static_cast<double>(n - 1) : 0.0;
    return {std::sqrt(m2.x * k), std::sqrt(m2.y * k), std::sqrt(m2.z * k)};
  }
};

double max_of(Vec3 v) { return std::max(v.x, std::max(v.y, v.z)); }
double rms_of(Vec3 v) { return std::sqrt((v.x * v.x + v.y * v.y + v.z * v.z) / 3.0); }

}  // namespace

namespace {

/// Movement measures of a window: std-dev of gyro and acc below the tremor band, and the largest
/// excursion of the integrated rate (mean removed), deg.
struct Movement {
  Vec3 gyr_lp_std_deg_s;
  Vec3 acc_lp_std_g;
  double rotation_deg = 0.0;
};

Movement movement_of(std::span<const ImuSample> samples, Vec3 gyr_mean, Vec3 acc_mean,
                     const GyroBiasParams& p) {
  const double dt = p.sample_rate_hz > 0.0 ? 1.0 / p.sample_rate_hz : 0.01;
  const double a = p.tremor_cutoff_hz > 0.0 ? 1.0 - std::exp(-2.0 * kPi * p.tremor_cutoff_hz * dt) : 1.0;
  // Both stages start at the window mean: no start-up transient from where the tremor happened to be.
  Vec3 g1 = gyr_mean, g2 = gyr_mean, a1 = acc_mean, a2 = acc_mean, angle_deg;
  AxisStats g_lp, a_lp;
  Movement m;
  for (const ImuSample& s : samples) {
    g1 = g1 + (s.gyr_deg_s - g1) * a;
    g2 = g2 + (g1 - g2) * a;
    a1 = a1 + (s.acc_g - a1) * a;
    a2 = a2 + (a1 - a2) * a;
    g_lp.add(g2);
    a_lp.add(a2);
    angle_deg = angle_deg + (s.gyr_deg_s - gyr_mean) * dt;  // small angles: the vector sum
    m.rotation_deg = std::max(m.rotation_deg, norm(angle_deg));
  }
  m.gyr_lp_std_deg_s = g_lp.std_dev();
  m.acc_lp_std_g = a_lp.std_dev();
  return m;
}

}  // namespace

SolveResult<Vec3> solve_gyro_bias(std::span<const ImuSample> samples, const GyroBiasParams& p) {
  if (samples.size() < p.min_samples) {
    return refuse<Vec3>("too_few_samples", fmt("%.0f samples < %.0f", static_cast<double>(samples.size()),
                                               static_cast<double>(p.min_samples)));
  }
  AxisStats gyr, acc;
  for (const auto& s : samples) {
    if (!is_finite(s.gyr_deg_s) || !is_finite(s.acc_g))
      return refuse<Vec3>("non_finite", "a sample is not finite");
    gyr.add(s.gyr_deg_s);
    acc.add(s.acc_g);
  }
  const double quality = rms_of(gyr.std_dev());
  // Refuse movement, not tremor: every check looks below the tremor band or at the net rotation.
  const Movement m = movement_of(samples, gyr.mean, acc.mean, p);
  if (max_of(m.gyr_lp_std_deg_s) > p.max_gyro_std_deg_s) {
    return refuse<Vec3>(
        "moving",
        fmt("low-passed gyro std-dev %.2f deg/s > %.2f", max_of(m.gyr_lp_std_deg_s), p.max_gyro_std_deg_s),
        quality);
  }
  if (max_of(m.acc_lp_std_g) > p.max_acc_std_g) {
    return refuse<Vec3>("moving",
                        fmt("low-passed acc std-dev %.4f g > %.4f", max_of(m.acc_lp_std_g), p.max_acc_std_g),
                        quality);
  }
  if (m.rotation_deg > p.max_rotation_deg) {
    return refuse<Vec3>("moving", fmt("the hand turned %.2f deg > %.2f", m.rotation_deg, p.max_rotation_deg),
                        quality);
  }
  const Vec3 b = gyr.mean;
  if (std::max({std::fabs(b.x), std::fabs(b.y), std::fabs(b.z)}) > p.max_bias_deg_s) {
    return refuse<Vec3>("bias_implausible",
                        fmt("bias %.1f deg/s > %.1f",
                            max_of({std::fabs(b.x), std::fabs(b.y), std::fabs(b.z)}), p.max_bias_deg_s),
                        quality);
  }
  return {true, b, quality, "", ""};
}

SolveResult<Quat> solve_neutral_pose(std::span<const Quat> orientations, const NeutralPoseParams& p) {
  if (orientations.size() < p.min_samples || orientations.empty()) {
    return refuse<Quat>("too_few_samples",
                        fmt("%.0f samples < %.0f", static_cast<double>(orientations.size()),
                            static_cast<double>(p.min_samples)));
  }
  Eigen::Matrix4d acc = Eigen::Matrix4d::Zero();
  for (const Quat& q0 : orientations) {
    if (!is_finite(q0) || norm(q0) < 0.5)
      return refuse<Quat>("non_finite", "an orientation is not a finite unit quaternion");
    const Quat q = normalized(q0);
    const Eigen::Vector4d v(q.w, q.x, q.y, q.z);
    acc += v * v.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(acc);
  const Eigen::Vector4d m = es.eigenvectors().col(3);  // largest eigenvalue last
  Quat mean = normalized(Quat{m(0), m(1), m(2), m(3)});
  if (mean.w < 0) mean = Quat{-mean.w, -mean.x, -mean.y, -mean.z};
  double sum_sq = 0.0, worst = 0.0;
  for (const Quat& q : orientations) {
    const double a = angle_of(conj(mean) * normalized(q)) * kRadToDeg;
    sum_sq += a * a;
    worst = std::max(worst, a);
  }
  const double quality = std::sqrt(sum_sq / static_cast<double>(orientations.size()));
  if (worst > p.max_spread_deg) {
    return refuse<Quat>("moving", fmt("orientation spread %.2f deg > %.2f", worst, p.max_spread_deg),
                        quality);
  }
  return {true, mean, quality, "", ""};
}

namespace {

/// Fraction of the 32 equal-area cells (4 bands in z, 8 sectors in azimuth) that directions visit.
double direction_coverage(const std::vector<Eigen::Vector3d>& dirs) {
  std::array<bool, 32> hit{};
  for (const auto& u : dirs) {
    const int band = std::clamp(static_cast<int>((u.z() + 1.0) * 2.0), 0, 3);
    const int sector =
        std::clamp(static_cast<int>((std::atan2(u.y(), u.x()) + kPi) / (2.0 * kPi) * 8.0), 0, 7);
    hit[static_cast<std::size_t>(band * 8 + sector)] = true;
  }
  int n = 0;
  for (bool h : hit) n += h ? 1 : 0;
  return n / 32.0;
}

/// Fits x^T A x + 2 b^T x + c = 0 to points (already centred and scaled) by the smallest
/// eigenvector of D^T D. Returns false when the quadric is not an ellipsoid.
bool fit_quadric(const std::vector<Eigen::Vector3d>& pts, Eigen::Matrix3d& A, Eigen::Vector3d& b, double& c) {
  Eigen::Matrix<double, 10, 10> dtd = Eigen::Matrix<double, 10, 10>::Zero();
  for (const auto& q : pts) {
    Eigen::Matrix<double, 10, 1> row;
    row << q.x() * q.x(), q.y() * q.y(), q.z() * q.z(), 2 * q.x() * q.y(), 2 * q.x() * q.z(),
        2 * q.y() * q.z(), 2 * q.x(), 2 * q.y(), 2 * q.z(), 1.0;
    dtd += row * row.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 10, 10>> es(dtd);
  const Eigen::Matrix<double, 10, 1> v = es.eigenvectors().col(0);  // smallest eigenvalue first
  A << v(0), v(3), v(4), v(3), v(1), v(5), v(4), v(5), v(2);
  b << v(6), v(7), v(8);
  c = v(9);
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A).eigenvalues();
  if (ev(0) < 0 && ev(2) < 0) {  // negative definite: the same quadric with the other sign
    A = -A, b = -b, c = -c;
  } else if (!(ev(0) > 0)) {
    return false;  // indefinite or degenerate: a hyperboloid, cylinder or plane
  }
  return true;
}

}  // namespace

SolveResult<MagCalibration> solve_mag_ellipsoid(std::span<const Vec3> mag_uT, const MagFitParams& p) {
  using R = SolveResult<MagCalibration>;
  const std::size_t n = mag_uT.size();
  if (n < p.min_samples || n < 10) {
    return refuse<MagCalibration>("too_few_samples", fmt("%.0f samples < %.0f", static_cast<double>(n),
                                                         static_cast<double>(p.min_samples)));
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Vec3& m : mag_uT) {
    if (!is_finite(m)) return refuse<MagCalibration>("non_finite", "a sample is not finite");
    mean += Eigen::Vector3d(m.x, m.y, m.z);
  }
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& m : mag_uT) {
    const Eigen::Vector3d d = Eigen::Vector3d(m.x, m.y, m.z) - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(n);
  const Eigen::Vector3d cev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues();
  if (!(cev(2) > 0) || cev(0) / cev(2) < p.min_eigen_ratio) {
    return refuse<MagCalibration>("insufficient_rotation",
                                  fmt("covariance eigenvalue ratio %.3f < %.3f",
                                      cev(2) > 0 ? cev(0) / cev(2) : 0.0, p.min_eigen_ratio));
  }
  // Centre and scale so the quadric fit is well conditioned whatever the units and offset.
  const double scale = std::sqrt(cov.trace());
  std::vector<Eigen::Vector3d> pts(n);
  for (std::size_t i = 0; i < n; ++i)
    pts[i] = (Eigen::Vector3d(mag_uT[i].x, mag_uT[i].y, mag_uT[i].z) - mean) / scale;
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  double c = 0.0;
  if (!fit_quadric(pts, A, b, c))
    return refuse<MagCalibration>("not_ellipsoid", "the best quadric is not an ellipsoid");
  const Eigen::Vector3d centre_s = -A.ldlt().solve(b);
  const double k = centre_s.dot(A * centre_s) - c;
  if (!(k > 0) || !centre_s.allFinite())
    return refuse<MagCalibration>("not_ellipsoid", "degenerate ellipsoid");
  // Back to uT: (x - o)^T M (x - o) = 1 with o = mean + scale * centre_s, M = A / (k scale^2).
  const Eigen::Vector3d o = mean + scale * centre_s;
  const Eigen::Matrix3d M = A / (k * scale * scale);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> ms(M);
  const double field = p.field_uT > 0 ? p.field_uT : std::pow(ms.eigenvalues().prod(), -1.0 / 6.0);
  const Eigen::Matrix3d W =
      field * ms.eigenvectors() * ms.eigenvalues().cwiseSqrt().asDiagonal() * ms.eigenvectors().transpose();
  if (!W.allFinite() || !(field > 0)) return refuse<MagCalibration>("not_ellipsoid", "non-finite soft iron");
  double sum_sq = 0.0;
  std::vector<Eigen::Vector3d> dirs(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d y = W * (Eigen::Vector3d(mag_uT[i].x, mag_uT[i].y, mag_uT[i].z) - o);
    const double r = y.norm();
    sum_sq += (r - field) * (r - field);
    dirs[i] = r > 0 ? Eigen::Vector3d(y / r) : Eigen::Vector3d(0, 0, 1);
  }
  R out;
  out.quality = std::sqrt(sum_sq / static_cast<double>(n));
  out.value.hard_iron_uT = {o.x(), o.y(), o.z()};
  for (int r = 0; r < 3; ++r) {
    for (int col = 0; col < 3; ++col) out.value.soft_iron[static_cast<std::size_t>(r * 3 + col)] = W(r, col);
  }
  out.value.field_uT = field;
  out.value.coverage = direction_coverage(dirs);
  if (out.value.coverage < p.min_coverage) {
    return refuse<MagCalibration>("insufficient_coverage",
                                  fmt("direction coverage %.2f < %.2f", out.value.coverage, p.min_coverage),
                                  out.quality);
  }
  if (out.quality > p.max_residual_fraction * field) {
    return refuse<MagCalibration>(
        "poor_fit", fmt("RMS residual %.2f uT > %.2f", out.quality, p.max_residual_fraction * field),
        out.quality);
  }
  out.ok = true;
  return out;
}

namespace {
struct Moments {
  double mean = 0.0;
  double var = 0.0;
  bool finite = true;
};
Moments moments_of(std::span<const double> xs) {
  Moments m;
  AxisStats s;
  for (double x : xs) {
    if (!std::isfinite(x)) m.finite = false;
    s.add({x, 0, 0});
  }
  m.mean = s.mean.x;
  m.var = s.n > 1 ? s.m2.x / static_cast<double>(s.n - 1) : 0.0;
  return m;
}
}  // namespace

SolveResult<FingerRange> solve_finger_range(std::span<const double> open_flex_deg,
                                            std::span<const double> closed_flex_deg,
                                            const FingerRangeParams& p) {
  if (open_flex_deg.size() < p.min_samples || closed_flex_deg.size() < p.min_samples) {
    return refuse<FingerRange>(
        "too_few_samples", fmt("%.0f open / %.0f closed samples", static_cast<double>(open_flex_deg.size()),
                               static_cast<double>(closed_flex_deg.size())));
  }
  const Moments open = moments_of(open_flex_deg);
  const Moments closed = moments_of(closed_flex_deg);
  if (!open.finite || !closed.finite) return refuse<FingerRange>("non_finite", "a flex angle is not finite");
  const double quality = std::sqrt(0.5 * (open.var + closed.var));
  const double worst = std::sqrt(std::max(open.var, closed.var));
  if (worst > p.max_noise_deg) {
    return refuse<FingerRange>("noisy", fmt("flex std-dev %.1f deg > %.1f", worst, p.max_noise_deg), quality);
  }
  const double range = closed.mean - open.mean;
  if (range < p.min_range_deg) {
    return refuse<FingerRange>("range_too_small",
                               fmt("closed - open = %.1f deg < %.1f", range, p.min_range_deg), quality);
  }
  return {true, FingerRange{open.mean, closed.mean, true}, quality, "", ""};
}

}  // namespace g2u
