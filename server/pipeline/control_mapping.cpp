// Control mapping: attitude -> velocities and yaw rate with deadzone/expo/saturation; gestures -> steps.
#include "g2u/control_mapping.hpp"

#include <cmath>

namespace g2u {

ControlMapping::ControlMapping(const ControlMappingParams& params) : params_(params) {}

double ControlMapping::shape(double angle_deg, const AxisShape& axis) {
  if (!std::isfinite(angle_deg)) return 0.0;
  const double mag = std::fabs(angle_deg);
  if (mag <= axis.deadzone_deg) return 0.0;
  const double span = axis.full_scale_deg - axis.deadzone_deg;
  const double u = span > 0.0 ? clamp((mag - axis.deadzone_deg) / span, 0.0, 1.0) : 1.0;
  const double e = clamp(axis.expo, 0.0, 1.0);
  const double out = (1.0 - e) * u + e * u * u * u;
  return angle_deg < 0.0 ? -out : out;
}

FlightIntent ControlMapping::update(const HandPose& pose, const GestureEvents& events) {
  FlightIntent intent;
  for (const GestureEvent& e : events) {
    switch (e.kind) {
      case GestureKind::altitude_up:
        intent.altitude_step_m += params_.step_m;
        break;
      case GestureKind::altitude_down:
        intent.altitude_step_m -= params_.step_m;
        break;
      case GestureKind::gripper_close:
        intent.gripper = GripperAction::close;
        break;
      case GestureKind::gripper_open:
        intent.gripper = GripperAction::open;
        break;
    }
  }
  if (!std::isfinite(intent.altitude_step_m)) intent.altitude_step_m = 0.0;
  const bool finite = std::isfinite(pose.tilt_forward_deg) && std::isfinite(pose.tilt_right_deg) &&
                      std::isfinite(pose.yaw_left_deg);
  if (!finite) ++state_.rejected;
  if (!finite || !pose.reference_set) return intent;

  const double max_speed = std::fmax(0.0, params_.max_speed_m_s);
  intent.forward_m_s = shape(pose.tilt_forward_deg, params_.forward) * max_speed;
  intent.right_m_s = shape(pose.tilt_right_deg, params_.right) * max_speed;
  intent.yaw_rate_deg_s = -shape(pose.yaw_left_deg, params_.yaw) * std::fmax(0.0, params_.max_yaw_rate_deg_s);
  const double speed = std::hypot(intent.forward_m_s, intent.right_m_s);
  if (speed > max_speed && speed > 0.0) {
    intent.forward_m_s *= max_speed / speed;
    intent.right_m_s *= max_speed / speed;
  }
  intent.motion_requested = outside(pose.tilt_forward_deg, params_.forward) ||
                            outside(pose.tilt_right_deg, params_.right) ||
                            outside(pose.yaw_left_deg, params_.yaw);
  return intent;
}

}  // namespace g2u
