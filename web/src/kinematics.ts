// UAV velocity in its body frame (forward, right) from NED velocity and heading, to compare with
// the command (which is in the body frame).
import type { Vec3 } from './types';

export function nedToBodyVelocity(
  velNedMps: Vec3 | undefined,
  yawDeg: number,
): { forward_m_s: number; right_m_s: number } {
  const v = velNedMps ?? [0, 0, 0];
  const psi = ((Number.isFinite(yawDeg) ? yawDeg : 0) * Math.PI) / 180;
  const c = Math.cos(psi);
  const s = Math.sin(psi);
  return { forward_m_s: v[0] * c + v[1] * s, right_m_s: -v[0] * s + v[1] * c };
}
