import { describe, expect, it } from 'vitest';
import { fluQuatToThree, fluVecToThree, nedToThree, normalizeQuat, quatAxisAngle, rotate } from './frames';
import type { Vec3 } from './types';

const close = (a: Vec3, b: Vec3) => a.forEach((v, i) => expect(v).toBeCloseTo(b[i], 9));
const FINGERTIPS_3: Vec3 = [0, 0, -1]; // the model's fingertips at rest
const RIGHT_SIDE_3: Vec3 = [1, 0, 0];

describe('fluQuatToThree', () => {
  it('identity stays identity', () => {
    expect(fluQuatToThree([1, 0, 0, 0])).toEqual({ x: -0, y: 0, z: -0, w: 1 });
  });
  it('fingertips down (tilt_forward +, rotation about +y_hand) points the model fingertips down', () => {
    const q3 = fluQuatToThree(quatAxisAngle([0, 1, 0], 30));
    const tip = rotate(q3, FINGERTIPS_3);
    expect(tip[1]).toBeCloseTo(-Math.sin(Math.PI / 6), 9);
    expect(tip[2]).toBeCloseTo(-Math.cos(Math.PI / 6), 9);
  });
  it('right side down (about +x_hand, the forward axis) lowers the right side of the model', () => {
    // right side down = rotation about the forward axis (x_hand), positive by the right-hand rule
    const q3 = fluQuatToThree(quatAxisAngle([1, 0, 0], 20));
    expect(rotate(q3, RIGHT_SIDE_3)[1]).toBeCloseTo(-Math.sin((20 * Math.PI) / 180), 9);
  });
  it('counter-clockwise from above (about +z_hand) turns fingertips to the left of the screen', () => {
    const q3 = fluQuatToThree(quatAxisAngle([0, 0, 1], 90));
    close(rotate(q3, FINGERTIPS_3), [-1, 0, 0]);
  });
  it('agrees with rotating in FLU and mapping the result (M R v = (M R M^T) M v)', () => {
    const q = normalizeQuat([0.8, 0.1, -0.3, 0.5]);
    const v: Vec3 = [0.3, -0.7, 0.2];
    const fluQ = { w: q[0], x: q[1], y: q[2], z: q[3] };
    close(rotate(fluQuatToThree(q), fluVecToThree(v)), fluVecToThree(rotate(fluQ, v)));
  });
  it('normalises and rejects malformed quaternions', () => {
    expect(normalizeQuat([2, 0, 0, 0])).toEqual([1, 0, 0, 0]);
    expect(normalizeQuat([0, 0, 0, 0])).toEqual([1, 0, 0, 0]);
    expect(normalizeQuat([1, NaN, 0, 0])).toEqual([1, 0, 0, 0]);
    expect(normalizeQuat([1, 0, 0])).toEqual([1, 0, 0, 0]);
    expect(normalizeQuat('x')).toEqual([1, 0, 0, 0]);
  });
});

describe('nedToThree', () => {
  it('north into the screen, east right, down is -y', () => {
    expect(nedToThree([1, 0, 0])).toEqual([0, -0, -1]);
    expect(nedToThree([0, 1, 0])).toEqual([1, -0, -0]);
    expect(nedToThree([0, 0, 1])).toEqual([0, -1, -0]);
  });
});
