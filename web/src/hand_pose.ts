// The 3D hand's pose from a snapshot (pure; widgets/hand3d.ts draws it): how far each finger's
// joints bend, from its flexion (or its closure when the flexion is missing), and how far the hand
// is turned from the reference pose (the translucent ghost of the view).
import type { FingerSnapshot, QuatArr } from './types';

export const FINGER_ORDER = ['thumb', 'index', 'middle', 'ring', 'little'] as const;
/** Shares of a finger's flexion per joint, knuckle to tip (the thumb bends less at its base). */
export const JOINT_SHARE: Record<string, [number, number, number]> = {
  thumb: [0.25, 0.4, 0.35],
  index: [0.45, 0.35, 0.2],
  middle: [0.45, 0.35, 0.2],
  ring: [0.45, 0.35, 0.2],
  little: [0.45, 0.35, 0.2],
};
/** Flexion a fully closed fist reads (closure 1), deg: used when only the closure is known. */
export const CLOSED_FLEX_DEG = 90;
const MIN_FLEX_DEG = -20;
const MAX_FLEX_DEG = 110;

export interface FingerBend {
  present: boolean;
  /** per joint, knuckle to tip, rad (positive curls toward the palm) */
  joints: [number, number, number];
}

/** A finger's joint angles: an absent finger (or one without a reading) is drawn straight. */
export function fingerBend(name: string, f: FingerSnapshot | undefined): FingerBend {
  const share = JOINT_SHARE[name] ?? JOINT_SHARE.index;
  const present = !!f?.present;
  let flex = 0;
  if (present && Number.isFinite(f.flex_deg)) flex = f.flex_deg;
  else if (present && Number.isFinite(f.closure)) flex = f.closure * CLOSED_FLEX_DEG;
  flex = Math.max(MIN_FLEX_DEG, Math.min(MAX_FLEX_DEG, flex));
  const rad = (flex * Math.PI) / 180;
  return { present, joints: [rad * share[0], rad * share[1], rad * share[2]] };
}

/** The angle between the hand and the reference pose, deg, from q_rel (scalar first). */
export function angleFromReferenceDeg(q: QuatArr | undefined): number {
  if (!q || q.length < 4 || !q.every((x) => Number.isFinite(x))) return NaN;
  const n = Math.hypot(q[0], q[1], q[2], q[3]);
  if (n === 0) return NaN;
  const w = Math.min(1, Math.abs(q[0]) / n);
  return (2 * Math.acos(w) * 180) / Math.PI;
}
