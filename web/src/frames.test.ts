import { describe, expect, it } from 'vitest';
import {
  flu_quat_to_three,
  flu_vec_to_three,
  ned_to_three,
  normalize_quat,
  quat_axis_angle,
  rotate,
} from './frames';
import type { Vec3 } from './types';

const close = (a: Vec3, b: Vec3) => a.forEach((v, i) => expect(v).toBeCloseTo(b[i], 9));
const FINGERTIPS_3: Vec3 = [0, 0, -1]; // the model's fingertips at rest
const RIGHT_SIDE_3: Vec3 = [1, 0, 0];

describe('flu_quat_to_three', () => {
  it('identity stays identity', () => {
    expect(flu_quat_to_three([1, 0, 0, 0])).toEqual({ x: -0, y: 0, z: -0, w: 1 });
  });
  it('fingertips down (tilt_forward +, rotation about +y_hand) points the model fingertips down', () => {
    const q3 = flu_quat_to_three(quat_axis_angle([0, 1, 0], 30));
    const tip = rotate(q3, FINGERTIPS_3);
    expect(tip[1]).toBeCloseTo(-Math.sin(Math.PI / 6), 9);
    expect(tip[2]).toBeCloseTo(-Math.cos(Math.PI / 6), 9);
  });
  it('right side down (about +x_hand, the forward axis) lowers the right side of the model', () => {
    // right side down = rotation about the forward axis (x_hand), positive by the right-hand rule
    const q3 = flu_quat_to_three(quat_axis_angle([1, 0, 0], 20));
    expect(rotate(q3, RIGHT_SIDE_3)[1]).toBeCloseTo(-Math.sin((20 * Math.PI) / 180), 9);
  });
  it('counter-clockwise from above (about +z_hand) turns fingertips to the left of the screen', () => {
    const q3 = flu_quat_to_three(quat_axis_angle([0, 0, 1], 90));
    close(rotate(q3, FINGERTIPS_3), [-1, 0, 0]);
  });
  it('agrees with rotating in FLU and mapping the result (M R v = (M R M^T) M v)', () => {
    const q = normalize_quat([0.8, 0.1, -0.3, 0.5]);
    const v: Vec3 = [0.3, -0.7, 0.2];
    const flu_q = { w: q[0], x: q[1], y: q[2], z: q[3] };
    close(rotate(flu_quat_to_three(q), flu_vec_to_three(v)), flu_vec_to_three(rotate(flu_q, v)));
  });
  it('normalises and rejects malformed quaternions', () => {
    expect(normalize_quat([2, 0, 0, 0])).toEqual([1, 0, 0, 0]);
    expect(normalize_quat([0, 0, 0, 0])).toEqual([1, 0, 0, 0]);
    expect(normalize_quat([1, NaN, 0, 0])).toEqual([1, 0, 0, 0]);
    expect(normalize_quat([1, 0, 0])).toEqual([1, 0, 0, 0]);
    expect(normalize_quat('x')).toEqual([1, 0, 0, 0]);
  });
});

describe('ned_to_three', () => {
  it('north into the screen, east right, down is -y', () => {
    expect(ned_to_three([1, 0, 0])).toEqual([0, -0, -1]);
    expect(ned_to_three([0, 1, 0])).toEqual([1, -0, -0]);
    expect(ned_to_three([0, 0, 1])).toEqual([0, -1, -0]);
  });
});
