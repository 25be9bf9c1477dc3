import { describe, expect, it } from 'vitest';
import { alignSeries, bodyVelocityColumns, eventMarks, fillGaps, indexAt } from './series';

describe('alignSeries', () => {
  it('puts the requested series in order after t, null for missing or short columns', () => {
    const data = alignSeries({ t_s: [0, 0.5, 1], series: { a: [1, 2, 3], b: [4, null, 6], c: [7] } }, [
      'b',
      'a',
      'c',
      'missing',
    ]);
    expect(data).toEqual([
      [0, 0.5, 1],
      [4, null, 6],
      [1, 2, 3],
      [7, null, null],
      [null, null, null],
    ]);
  });
  it('drops rows with a non-finite or decreasing time, keeps equal times (min/max pairs)', () => {
    const data = alignSeries({ t_s: [0, 1, 1, 0.5, NaN, 2], series: { a: [0, 1, 2, 3, 4, 5] } }, ['a']);
    expect(data[0]).toEqual([0, 1, 1, 2]);
    expect(data[1]).toEqual([0, 1, 2, 5]);
  });
  it('survives an empty or malformed response', () => {
    expect(alignSeries({} as never, ['a'])).toEqual([[], []]);
  });
});

describe('indexAt', () => {
  it.each([
    [-1, 0],
    [0, 0],
    [0.4, 0],
    [0.5, 1],
    [1.7, 2],
    [99, 3],
  ])('t=%s -> row %i', (t, i) => {
    expect(indexAt([0, 0.5, 1, 2], t)).toBe(i);
  });
});

describe('eventMarks', () => {
  it('marks gestures and haptic levels, sorted by time, skipping bad times', () => {
    const m = eventMarks([
      { t_s: 5, kind: 'haptic', level: 2 },
      { t_s: 1, kind: 'gesture', gesture: 'gripper_close' },
      { t_s: NaN, kind: 'gesture', gesture: 'x' },
      { t_s: 6, kind: 'haptic', level: 0 },
      { t_s: 7, kind: 'command' },
    ]);
    expect(m.map((x) => [x.t_s, x.label])).toEqual([
      [1, 'gripper_close'],
      [5, 'haptic 2'],
      [6, 'haptic off'],
    ]);
  });
});

describe('fillGaps', () => {
  const t = [0, 0.1, 0.2, 0.3, 0.4, 2.0, 2.1];
  it('interpolates nulls between samples closer than the limit, keeps a longer gap', () => {
    expect(fillGaps(t, [0, null, 2, null, 4, null, 6], 0.5)).toEqual([0, 1, 2, 3, 4, null, 6]);
  });
  it('holds the previous value for a step signal', () => {
    expect(fillGaps(t, [1, null, null, 3, null, null, null], 0.5, 'hold')).toEqual([
      1,
      1,
      1,
      3,
      null,
      null,
      null,
    ]);
  });
  it('leaves leading and trailing nulls and does not modify its input', () => {
    const col = [null, 1, null, 3, null, null, null];
    expect(fillGaps(t, col, 10)).toEqual([null, 1, 2, 3, null, null, null]);
    expect(col).toEqual([null, 1, null, 3, null, null, null]);
  });
  it('with an initial value, a step signal is known everywhere: leading initial, trailing last', () => {
    expect(fillGaps(t, [null, null, 2, null, null, 3, null], Infinity, 'hold', 0)).toEqual([
      0, 0, 2, 2, 2, 3, 3,
    ]);
    expect(fillGaps(t, [null, null, null, null, null, null, null], Infinity, 'hold', 0)).toEqual([
      0, 0, 0, 0, 0, 0, 0,
    ]);
  });
  it('bridges a gap of exactly the limit (in s) but not one beyond it', () => {
    expect(fillGaps([0, 1, 2], [0, null, 4], 2)).toEqual([0, 2, 4]);
    expect(fillGaps([0, 1, 2], [0, null, 4], 1.99)).toEqual([0, null, 4]);
  });
});

describe('bodyVelocityColumns', () => {
  it.each([
    // vn, ve, yaw_deg -> forward, right
    [1, 0, 0, 1, 0],
    [0, 1, 0, 0, 1],
    [0, 1, 90, 1, 0],
    [1, 0, 90, 0, -1],
    [-2, 0, 180, 2, 0],
  ])('vn %d ve %d heading %d° -> forward %d right %d', (vn, ve, yaw, f, r) => {
    const out = bodyVelocityColumns([vn], [ve], [yaw]);
    expect(out.forward[0]).toBeCloseTo(f, 12);
    expect(out.right[0]).toBeCloseTo(r, 12);
  });
  it('gives null where a component or the heading is missing', () => {
    const out = bodyVelocityColumns([1, null, 1], [0, 0, 0], [0, 0, null]);
    expect(out.forward).toEqual([1, null, null]);
    expect(out.right).toEqual([0, null, null]);
  });
});
