import { describe, expect, it } from 'vitest';
import { boundsLine, commandNed, FOLLOW_SPAN_M, mapView, Trail } from './live_map_model';

describe('Trail', () => {
  it('keeps the last 30 s, one point per 5 cm of travel, and fades with age', () => {
    const t = new Trail(30_000, 0.05, 100);
    t.push(0, 0, 0);
    t.push(0.01, 0, 100); // under 5 cm: the same point, newer
    expect(t.points()).toHaveLength(1);
    expect(t.points()[0].tMs).toBe(100);
    for (let k = 1; k <= 400; k++) t.push(k * 0.1, 0, 100 + k * 100); // 40 s north at 1 m/s
    const pts = t.points();
    expect(pts[pts.length - 1].tMs).toBe(40_100);
    expect(pts[0].tMs).toBeGreaterThanOrEqual(40_100 - 30_000 - 100);
    expect(pts.length).toBeLessThanOrEqual(100); // the capacity bounds it
    expect(t.opacity(pts[pts.length - 1], 40_100)).toBe(1);
    expect(t.opacity({ n: 0, e: 0, tMs: 10_100 }, 40_100)).toBe(0);
  });

  it('starts over when the console time goes back, and ignores non-finite positions', () => {
    const t = new Trail();
    t.push(1, 1, 5000);
    t.push(NaN, 1, 5100);
    expect(t.points()).toHaveLength(1);
    t.push(2, 2, 100);
    expect(t.points()).toEqual([{ n: 2, e: 2, tMs: 100 }]);
  });
});

describe('commandNed', () => {
  it('turns the body command into north/east by the heading', () => {
    const close = (a: [number, number], b: [number, number]) => {
      expect(a[0]).toBeCloseTo(b[0], 9);
      expect(a[1]).toBeCloseTo(b[1], 9);
    };
    close(commandNed(2, 0, 0), [2, 0]); // forward, facing north
    close(commandNed(2, 0, 90), [0, 2]); // forward, facing east
    close(commandNed(0, 1, 0), [0, 1]); // right, facing north: east
    close(commandNed(0, 1, 90), [-1, 0]); // right, facing east: south
    close(commandNed(NaN, NaN, NaN), [0, 0]);
  });
});

describe('mapView', () => {
  it('shows a room-sized fence whole, square, with the UAV in it even outside', () => {
    const v = mapView(null, { min: [-10, -20, -8], max: [30, 20, 0] }, 35, 0);
    expect(v.n1 - v.n0).toBeCloseTo(v.e1 - v.e0, 9);
    expect(v.n0).toBeLessThanOrEqual(-10);
    expect(v.n1).toBeGreaterThanOrEqual(35);
    expect(v.e0).toBeLessThanOrEqual(-20);
  });
  it('follows the UAV in a large world', () => {
    const v = mapView(null, { min: [-100, -100, -50], max: [100, 100, 0] }, 40, -7);
    expect(v).toEqual({
      n0: 40 - FOLLOW_SPAN_M / 2,
      n1: 40 + FOLLOW_SPAN_M / 2,
      e0: -7 - FOLLOW_SPAN_M / 2,
      e1: -7 + FOLLOW_SPAN_M / 2,
    });
  });
});

describe('boundsLine', () => {
  const b = (state: 'off' | 'inside' | 'near' | 'outside', d: number | null, side: string | null) => ({
    state,
    distance_m: d,
    side,
    margin_m: 3,
    min_ned_m: [0, 0, 0] as [number, number, number],
    max_ned_m: [1, 1, 0] as [number, number, number],
  });
  it('says how far the nearest bound is, louder when near and outside', () => {
    expect(boundsLine(null)).toEqual({ text: 'no geofence (the vehicle keeps its own)', cls: '' });
    expect(boundsLine(b('inside', 12.34, 'north') as never)).toEqual({
      text: '12.3 m to the north bound',
      cls: 'ok',
    });
    expect(boundsLine(b('near', 1.5, 'ceiling') as never)).toEqual({
      text: '1.5 m to the ceiling bound',
      cls: 'warn',
    });
    expect(boundsLine(b('outside', -2, 'west') as never)).toEqual({
      text: 'OUTSIDE the bounds: 2.0 m beyond west',
      cls: 'bad',
    });
    expect(boundsLine(b('outside', 0, 'north') as never)).toEqual({ text: 'AT the north bound', cls: 'bad' });
    expect(boundsLine(b('off', null, null) as never).text).toBe('geofence: no position');
  });
});
