// UAV velocity in its body frame (forward, right) from NED velocity and heading, to compare with
// the command (which is in the body frame).
import type { Vec3 } from './types';

export function ned_to_body_velocity(
  vel_ned_m_s: Vec3 | undefined,
  yaw_deg: number,
): { forward_m_s: number; right_m_s: number } {
  const v = vel_ned_m_s ?? [0, 0, 0];
  const psi = ((Number.isFinite(yaw_deg) ? yaw_deg : 0) * Math.PI) / 180;
  const c = Math.cos(psi);
  const s = Math.sin(psi);
  return { forward_m_s: v[0] * c + v[1] * s, right_m_s: -v[0] * s + v[1] * c };
}
