// A hand motion: the ground truth the synthetic IMUs are computed from (wrist orientation, finger
// flex and hand position as functions of time).
#pragma once

#include <array>
#include <functional>
#include <utility>

#include "g2u/math.hpp"
#include "g2u/types.hpp"

namespace g2u::glove {

/// The hand at one instant.
///
/// Conventions (docs/virtual-glove.md): hand frame x toward the fingertips, y toward the thumb
/// side (left), z out of the back of the hand. wrist_q maps hand-frame vectors to ENU. Finger i
/// (thumb..little) is the hand rotated by +flex_deg[i] about the hand y axis: closing the finger
/// (fingertip curling down toward the palm, -z) is positive flex.
struct HandState {
  Quat wrist_q;                                 ///< hand -> ENU
  std::array<double, kFingerCount> flex_deg{};  ///< thumb..little, deg, + = closing
  Vec3 pos_m;                                   ///< hand position, ENU, m
  bool button = false;                          ///< Reset-pose button held (raw level)
};

/// Orientation of finger i's IMU (hand -> finger rotation composed on the wrist), sensor -> ENU.
inline Quat finger_orientation(const HandState& h, int finger) {
  return h.wrist_q * from_axis_angle({0, 1, 0}, h.flex_deg[static_cast<std::size_t>(finger)] * kDegToRad);
}

/// Any hand motion: a pure function of time (same t -> same state).
class HandMotion {
 public:
  virtual ~HandMotion() = default;
  virtual HandState at(double t_s) const = 0;
  /// Natural length of the motion, s (0 = unbounded).
  virtual double duration_s() const { return 0.0; }
};

/// A motion from a callable (handy in tests and experiments).
class FunctionMotion final : public HandMotion {
 public:
  explicit FunctionMotion(std::function<HandState(double)> f, double duration_s = 0.0)
      : f_(std::move(f)), duration_s_(duration_s) {}
  HandState at(double t_s) const override { return f_(t_s); }
  double duration_s() const override { return duration_s_; }

 private:
  std::function<HandState(double)> f_;
  double duration_s_;
};

}  // namespace g2u::glove
