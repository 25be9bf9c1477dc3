import { describe, expect, it } from 'vitest';
import { angleFromReferenceDeg, CLOSED_FLEX_DEG, fingerBend } from './hand_pose';
import type { FingerSnapshot } from './types';

const finger = (flexDeg: number, closure = 0, present = true): FingerSnapshot => ({
  present,
  flex_deg: flexDeg,
  closure,
});
const deg = (r: number) => (r * 180) / Math.PI;

describe('fingerBend', () => {
  it('spreads the flexion over the three joints, knuckle to tip', () => {
    const b = fingerBend('index', finger(60));
    expect(b.present).toBe(true);
    expect(b.joints.map(deg).map((x) => Math.round(x * 10) / 10)).toEqual([27, 21, 12]);
    expect(deg(b.joints[0] + b.joints[1] + b.joints[2])).toBeCloseTo(60, 9);
  });
  it('bends the thumb less at its base', () => {
    const b = fingerBend('thumb', finger(40));
    expect(b.joints[0]).toBeLessThan(b.joints[1]);
  });
  it('uses the closure when the flexion is missing, clamps, and draws absent fingers straight', () => {
    const c = fingerBend('ring', finger(NaN, 1));
    expect(deg(c.joints[0] + c.joints[1] + c.joints[2])).toBeCloseTo(CLOSED_FLEX_DEG, 9);
    expect(deg(fingerBend('ring', finger(500)).joints.reduce((a, b) => a + b))).toBeCloseTo(110, 9);
    expect(deg(fingerBend('ring', finger(-90)).joints.reduce((a, b) => a + b))).toBeCloseTo(-20, 9);
    expect(fingerBend('little', finger(70, 0.8, false))).toEqual({ present: false, joints: [0, 0, 0] });
    expect(fingerBend('little', undefined).present).toBe(false);
  });
});

describe('angleFromReferenceDeg', () => {
  it('is 0 at the reference pose and the rotation angle otherwise', () => {
    expect(angleFromReferenceDeg([1, 0, 0, 0])).toBe(0);
    const h = Math.PI / 8; // 45 deg about x
    expect(angleFromReferenceDeg([Math.cos(h), Math.sin(h), 0, 0])).toBeCloseTo(45, 9);
    expect(angleFromReferenceDeg([-Math.cos(h), -Math.sin(h), 0, 0])).toBeCloseTo(45, 9);
    expect(angleFromReferenceDeg(undefined)).toBeNaN();
  });
});
