import { describe, expect, it } from 'vitest';
import { align_series, event_marks, index_at } from './series';

describe('align_series', () => {
  it('puts the requested series in order after t, null for missing or short columns', () => {
    const data = align_series(
      { t_s: [0, 0.5, 1], series: { a: [1, 2, 3], b: [4, null, 6], c: [7] } },
      ['b', 'a', 'c', 'missing'],
    );
    expect(data).toEqual([
      [0, 0.5, 1],
      [4, null, 6],
      [1, 2, 3],
      [7, null, null],
      [null, null, null],
    ]);
  });
  it('drops rows with a non-finite or decreasing time, keeps equal times (min/max pairs)', () => {
    const data = align_series({ t_s: [0, 1, 1, 0.5, NaN, 2], series: { a: [0, 1, 2, 3, 4, 5] } }, ['a']);
    expect(data[0]).toEqual([0, 1, 1, 2]);
    expect(data[1]).toEqual([0, 1, 2, 5]);
  });
  it('survives an empty or malformed response', () => {
    expect(align_series({} as never, ['a'])).toEqual([[], []]);
  });
});

describe('index_at', () => {
  it.each([
    [-1, 0],
    [0, 0],
    [0.4, 0],
    [0.5, 1],
    [1.7, 2],
    [99, 3],
  ])('t=%s -> row %i', (t, i) => {
    expect(index_at([0, 0.5, 1, 2], t)).toBe(i);
  });
});

describe('event_marks', () => {
  it('marks gestures and haptic levels, sorted by time, skipping bad times', () => {
    const m = event_marks([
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
