import { describe, expect, it } from 'vitest';
import { gateHalfSpan, planBounds } from './trajectory';

describe('gateHalfSpan', () => {
  it.each([
    // heading (deg clockwise from north), width -> north, east offset of one end
    [0, 2, 0, 1],
    [90, 2, -1, 0],
    [180, 4, 0, -2],
  ])('heading %d°, width %d m -> (%d, %d)', (h, w, dn, de) => {
    const [n, e] = gateHalfSpan(h, w);
    expect(n).toBeCloseTo(dn, 12);
    expect(e).toBeCloseTo(de, 12);
  });
});

describe('planBounds', () => {
  it('covers the track, the obstacles, the gates and the objects, square', () => {
    const b = planBounds(
      { t_s: [0], n: [0], e: [0], d: [0] },
      {
        obstacles: [{ kind: 'cylinder', center_ned_m: [25, 0, -3], radius_m: 0.4, height_m: 6 }],
        gates: [{ center_ned_m: [10, 0, -1.3], heading_deg: 0, width_m: 2.8, height_m: 2.6 }],
        objects: [{ pos_ned_m: [3, -6, -0.2] }],
      },
    );
    expect(b.n0).toBeLessThanOrEqual(0);
    expect(b.n1).toBeGreaterThanOrEqual(25.4);
    expect(b.e0).toBeLessThanOrEqual(-6);
    expect(b.n1 - b.n0).toBeCloseTo(b.e1 - b.e0, 9);
  });
});

describe('planBounds and the geofence', () => {
  const track = { t_s: [0], n: [0], e: [0], d: [0] };
  it('shows a room-size fence whole', () => {
    const b = planBounds(track, { obstacles: [], bounds_ned_m: { min: [-2, -10, -6], max: [28, 10, 0] } });
    expect(b.n0).toBeLessThanOrEqual(-2);
    expect(b.n1).toBeGreaterThanOrEqual(28);
  });
  it('ignores the default ±100 m fence', () => {
    const b = planBounds(track, {
      obstacles: [],
      bounds_ned_m: { min: [-100, -100, -50], max: [100, 100, 0] },
    });
    expect(b.n1 - b.n0).toBeLessThan(10);
  });
});
