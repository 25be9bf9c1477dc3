// Frame conversions between the console (hand frame / ENU, scalar-first quaternions) and three.js.
//
// `hand.q_rel` rotates vectors from the current hand frame into the reference hand frame, the
// hand's frame at Reset pose: x toward the fingertips (forward), y toward the thumb of a right
// hand (left), z out of the back of the hand (up) -- FLU when the hand is flat, palm down.
//
// three.js is y-up. The dashboard looks at the hand from behind the wrist, so
//   three.x = -left (right of the screen),  three.y = up,  three.z = -forward (toward the viewer
//   is backward): fingertips point into the screen.
// i.e. v3 = M v_flu with M = [[0,-1,0],[0,0,1],[-1,0,0]] (det +1, a proper rotation). A rotation
// R in FLU is M R M^T in three.js, which for a quaternion (w, x, y, z) keeps w and maps the axis
// by M: (w, -y, z, -x). The hand model is built in three.js coordinates at rest (fingers along
// -z, thumb on -x, back of the hand +y).
import type { QuatArr, Vec3 } from './types';

/** three.js quaternion components {x, y, z, w} of a console scalar-first FLU quaternion. */
export function fluQuatToThree(q: QuatArr): { x: number; y: number; z: number; w: number } {
  const n = normalizeQuat(q);
  return { x: -n[2], y: n[3], z: -n[1], w: n[0] };
}

/** FLU (hand/reference frame) vector to three.js coordinates. */
export function fluVecToThree(v: Vec3): Vec3 {
  return [-v[1], v[2], -v[0]];
}

/** NED (UAV local frame) vector to three.js, for the trajectory: north into the screen, east right. */
export function nedToThree(v: Vec3): Vec3 {
  return [v[1], -v[2], -v[0]];
}

function isQuat(q: unknown): q is QuatArr {
  return Array.isArray(q) && q.length === 4 && q.every((c) => typeof c === 'number' && Number.isFinite(c));
}

/** Unit quaternion; identity for a zero, non-finite or malformed input. */
export function normalizeQuat(q: unknown): QuatArr {
  if (!isQuat(q)) return [1, 0, 0, 0];
  const [w, x, y, z] = q;
  const n = Math.hypot(w, x, y, z);
  if (n < 1e-9) return [1, 0, 0, 0];
  return [w / n, x / n, y / n, z / n];
}

/** Rotates v by the unit quaternion {x,y,z,w} (same convention as three.js applyQuaternion). */
export function rotate(q: { x: number; y: number; z: number; w: number }, v: Vec3): Vec3 {
  const { x, y, z, w } = q;
  // t = 2 * cross(q.xyz, v); v' = v + w t + cross(q.xyz, t)
  const tx = 2 * (y * v[2] - z * v[1]);
  const ty = 2 * (z * v[0] - x * v[2]);
  const tz = 2 * (x * v[1] - y * v[0]);
  return [
    v[0] + w * tx + (y * tz - z * ty),
    v[1] + w * ty + (z * tx - x * tz),
    v[2] + w * tz + (x * ty - y * tx),
  ];
}

/** Scalar-first quaternion of a rotation by angleDeg about a unit axis. */
export function quatAxisAngle(axis: Vec3, angleDeg: number): QuatArr {
  const h = (angleDeg * Math.PI) / 360;
  const s = Math.sin(h);
  return [Math.cos(h), axis[0] * s, axis[1] * s, axis[2] * s];
}
