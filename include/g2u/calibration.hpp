// Per-IMU calibration (mounting, gyro bias, acc offset/scale, magnetometer hard/soft iron) and its
// application.
#pragma once

#include <array>
#include <string>

#include "g2u/math.hpp"
#include "g2u/types.hpp"

namespace g2u {

/// Calibration of one IMU. Plain data: the app layer maps it to and from JSON.
struct ImuCalibration {
  /// Sensor frame -> hand frame rotation (docs/gestures.md, "Frames and signs"). Default identity.
  Quat mounting;
  /// Gyro zero-rate offset, sensor frame, deg/s; subtracted. Default 0.
  Vec3 gyro_bias_deg_s;
  /// Accelerometer offset, sensor frame, g; subtracted before scaling. Default 0.
  Vec3 acc_offset_g;
  /// Accelerometer per-axis scale, applied after the offset. Default (1, 1, 1).
  Vec3 acc_scale{1.0, 1.0, 1.0};
  /// Magnetometer hard-iron offset, sensor frame, uT; subtracted. Default 0.
  Vec3 mag_hard_iron_uT;
  /// Magnetometer soft-iron matrix, row-major, applied after the hard iron. Default identity.
  std::array<double, 9> mag_soft_iron{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

/// Calibrated open/closed flex of one finger (the closure range), deg.
struct FingerRange {
  double flex_open_deg = 0.0;     ///< flex of the open finger (closure 0). Default 0 deg.
  double flex_closed_deg = 70.0;  ///< flex of the closed finger (closure 1). Default 70 deg.
  bool calibrated = false;        ///< set by a successful range calibration
};

/// The neutral reference pose of the wrist (what Reset pose would capture).
struct NeutralPose {
  Quat wrist_q;          ///< wrist orientation at neutral, hand -> earth (ENU). Default identity.
  bool present = false;  ///< a neutral pose was calibrated
};

/// Everything the calibration wizard produces for one glove.
struct GloveCalibration {
  std::array<ImuCalibration, kImuCount> imu{};      ///< indexed by index_of(ImuId)
  std::array<FingerRange, kFingerCount> fingers{};  ///< thumb..little
  NeutralPose neutral;
};

/// Calibrated sample: acc = (raw - offset) * scale; gyr = raw - bias; mag = soft * (raw - hard);
/// then all three rotated by the mounting into the hand frame. mag is left as it is (and has_mag
/// kept) when the sample has no magnetometer.
ImuSample apply(const ImuCalibration& cal, const ImuSample& raw);

/// Applies each present IMU's calibration to a decoded frame (absent IMUs untouched).
GloveFrame apply(const GloveCalibration& cal, const GloveFrame& frame);

/// Checks a calibration before use (e.g. loaded from a file): every number finite, mounting a unit
/// quaternion (|q| within 1e-3 of 1), acc_scale in [0.5, 2], soft iron invertible and well
/// conditioned enough (|det| > 1e-6). Returns true when valid; otherwise writes why.
bool validate(const ImuCalibration& cal, std::string* why = nullptr);
bool validate(const GloveCalibration& cal, std::string* why = nullptr);

}  // namespace g2u
