// Synthetic GY-91 IMUs (MPU-9250 accel/gyro + AK8963 magnetometer) on the back of the hand and
// the fingers: ideal readings from a hand motion, then datasheet-like errors (white noise, bias,
// bias random walk, scale error, quantisation, saturation, spikes, magnetic disturbances, a
// residual hard/soft-iron error, vibration).
// Pure and deterministic: readings depend only on the motion, the params, the seed and the
// sample times.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "g2u/math.hpp"
#include "g2u/types.hpp"
#include "glove/det_rng.hpp"
#include "glove/hand_motion.hpp"

namespace g2u::glove {

/// Earth magnetic field used by default, ENU, uT: Berlin-like (|B| = 48.8 uT, inclination 67 deg
/// down, declination taken as 0 so magnetic north = y = grid north).
inline constexpr Vec3 kDefaultEarthField_uT{0.0, 19.0, -45.0};

/// Sensor error model; defaults follow the MPU-9250 / AK8963 datasheets (typical values).
struct ImuErrorParams {
  double noise_scale = 1.0;  ///< multiplies every white-noise term (0 = noiseless)
  // Gyroscope
  double gyr_noise_density_dps_rthz = 0.01;  ///< rate noise spectral density, dps/sqrt(Hz) (datasheet 0.01)
  double gyr_bandwidth_hz = 92.0;            ///< DLPF bandwidth, Hz (DLPF_CFG = 2)
  double gyr_bias_sigma_dps = 1.0;           ///< per-axis initial bias sigma, dps (datasheet ZRO +-5 dps max)
  double gyr_bias_walk_dps_rts = 0.005;      ///< bias random walk, dps/sqrt(s)
  double gyr_scale_sigma = 0.01;             ///< per-axis scale-factor error sigma (datasheet +-3 %)
  double gyr_full_scale_dps = 1000.0;        ///< full scale (250/500/1000/2000), dps
  // Accelerometer
  double acc_noise_density_g_rthz = 300e-6;  ///< noise density, g/sqrt(Hz) (datasheet 300 ug/sqrt(Hz))
  double acc_bandwidth_hz = 99.0;            ///< A_DLPF bandwidth, Hz (A_DLPFCFG = 2)
  double acc_bias_sigma_g = 0.02;            ///< per-axis zero-g offset sigma, g (datasheet +-60/80 mg)
  double acc_bias_walk_g_rts = 0.0002;       ///< offset random walk, g/sqrt(s)
  double acc_scale_sigma = 0.01;             ///< per-axis scale error sigma (datasheet +-3 %)
  double acc_full_scale_g = 8.0;             ///< full scale (2/4/8/16), g
  // Magnetometer (AK8963, 16-bit)
  double mag_noise_uT = 0.4;            ///< white noise, uT rms per axis
  double mag_hard_iron_sigma_uT = 4.0;  ///< board hard-iron offset sigma per axis, uT
  double mag_scale_sigma = 0.02;        ///< soft-iron scale error sigma per axis
  /// Soft-iron cross-coupling sigma: the off-diagonal terms of a symmetric soft-iron matrix (what
  /// an imperfect ellipsoid calibration leaves), drawn only when > 0. Default 0.
  double mag_soft_iron_cross_sigma = 0.0;
  /// A fixed hard-iron offset added to the drawn one, sensor frame, uT (a known residual
  /// calibration error for tests). Default 0.
  Vec3 mag_hard_iron_uT{};
  double mag_lsb_uT = 0.15;      ///< resolution, uT/LSB (16-bit mode)
  double mag_range_uT = 4912.0;  ///< measurement range, uT
  double mag_rate_hz = 100.0;    ///< continuous mode 2: new data at 100 Hz (sample and hold)
  bool quantise = true;          ///< round to the LSB and saturate at full scale
  // Faults
  double spike_rate_hz = 0.2;            ///< single-sample spikes per IMU per second (I2C glitches)
  double mag_disturbance_per_min = 0.0;  ///< random magnetic disturbance episodes per minute
  double mag_disturbance_min_uT = 10.0;  ///< episode strength range, uT
  double mag_disturbance_max_uT = 40.0;
  double mag_disturbance_min_s = 1.0;  ///< episode duration range, s
  double mag_disturbance_max_s = 4.0;

  /// An ideal sensor: no noise, bias, scale error, quantisation or faults (full-scale clamp kept).
  static ImuErrorParams ideal();
};

/// A scripted magnetic disturbance (e.g. a steel table): a field added in ENU, raised-cosine
/// envelope over [t_s, t_s + duration_s].
struct MagDisturbance {
  double t_s = 0.0;
  double duration_s = 2.0;
  Vec3 field_uT{20.0, 0.0, 0.0};
  /// The field is fixed in the wrist sensor's frame (a magnet carried with the hand: a watch, a
  /// phone), not in ENU. Applies to the wrist IMU only. Default false.
  bool sensor_frame = false;
  /// Length of the raised-cosine approach and departure, s; 0 = 20 % of duration_s each.
  double ramp_s = 0.0;
};

/// A vibration of the wrist IMU (a phone's vibration motor, a tool): sinusoidal terms added to
/// its readings over [t_s, t_s + duration_s]. Amplitudes are as they reach the samples (after the
/// sensor's own low-pass). At 50-200 Hz the orientation change it implies is negligible
/// (gyr_amp / (2 pi f): 20 deg/s at 50 Hz is 0.06 deg), so the truth is unchanged.
struct Vibration {
  double t_s = 0.0;
  double duration_s = 1e9;
  double freq_hz = 100.0;
  Vec3 acc_amp_g{0.0, 0.0, 1.0};  ///< per axis, sensor frame
  Vec3 gyr_amp_deg_s{};           ///< per axis, sensor frame
  Vec3 mag_amp_uT{};              ///< per axis (the motor's own magnet), sensor frame
};

struct SyntheticImuParams {
  /// IMUs fitted (bit index_of(ImuId)); the wrist is always computed. Default wrist + thumb + index + middle.
  std::uint8_t layout_mask = 0x0F;
  std::uint8_t mag_mask = 0x01;  ///< IMUs whose magnetometer is read; default the wrist only
  Vec3 earth_field_uT = kDefaultEarthField_uT;
  ImuErrorParams errors{};
  std::vector<MagDisturbance> disturbances;  ///< scripted episodes (in addition to random ones)
  std::vector<Vibration> vibrations;         ///< wrist IMU vibrations (none by default)
};

/// One synthetic sample of every IMU (only layout slots are meaningful).
using ImuSet = std::array<ImuSample, kImuCount>;

/// Ideal readings of IMU `id` for the motion at t_s (gyro by central difference of the
/// orientation, acceleration by second difference of the position). mag holds the given field.
ImuSample ideal_sample(const HandMotion& m, double t_s, ImuId id, Vec3 earth_field_uT);

class SyntheticImu {
 public:
  /// Per-IMU error realisation drawn from the seed, plus what evolves (bias walk, held mag).
  struct ImuState {
    Vec3 gyr_bias_dps, acc_bias_g, mag_offset_uT;
    Vec3 gyr_scale{1, 1, 1}, acc_scale{1, 1, 1}, mag_scale{1, 1, 1};
    Vec3 mag_cross;  ///< soft-iron off-diagonals (xy, xz, yz) of the symmetric soft-iron matrix
    Vec3 mag_held_uT;
    double mag_next_t_s = 0.0;
  };
  struct Episode {
    double t_s, duration_s;
    Vec3 field_uT;
  };
  struct State {
    std::array<ImuState, kImuCount> imu{};
    double last_t_s = -1.0;
    std::vector<Episode> random_episodes;  ///< drawn so far
    double next_episode_t_s = 0.0;
    std::uint64_t spikes = 0;  ///< spikes injected so far
  };

  SyntheticImu(const SyntheticImuParams& p, std::uint64_t seed);

  /// Readings at t_s (call with increasing t_s; the first call sets the start). Advances the bias
  /// random walk by the time since the last call.
  ImuSet sample(const HandMotion& m, double t_s);

  /// Magnetic disturbance (ENU, uT) at t_s from the scripted and the random episodes drawn so far.
  Vec3 disturbance_at(double t_s) const;
  /// The scripted disturbances fixed in the wrist sensor's frame at t_s, sensor frame, uT.
  Vec3 sensor_disturbance_at(double t_s) const;

  const SyntheticImuParams& params() const { return params_; }
  const State& state() const { return state_; }

 private:
  void draw_realisation();
  void draw_episodes_until(double t_s);
  ImuSample corrupt(int slot, const ImuSample& ideal, double t_s, double dt_s);
  void add_vibration(ImuSample& s, double t_s) const;
  SyntheticImuParams params_;
  DetRng rng_;        ///< noise, walk, spikes
  DetRng fault_rng_;  ///< disturbance episodes (kept apart so they do not shift the noise)
  State state_{};
};

}  // namespace g2u::glove
