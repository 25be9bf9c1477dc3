import { describe, expect, it } from 'vitest';
import { padded_range } from './plot';

describe('padded_range', () => {
  it.each([
    // min, max, min_span -> lo, hi
    [0, 0, 1, -0.5, 0.5], // a flat zero line: ±0.5 m/s, not 0..100
    [2, 2, 1, 1.5, 2.5],
    [0, 100, 1, -5, 105], // wide data: 5 % headroom
    [-1, 1, 4, -2, 2],
  ])('[%d, %d] span >= %d -> [%d, %d]', (min, max, span, lo, hi) => {
    const [a, b] = padded_range(min, max, span);
    expect(a).toBeCloseTo(lo, 9);
    expect(b).toBeCloseTo(hi, 9);
  });
  it('gives a centred default for an empty scale', () => {
    expect(padded_range(null, null, 2)).toEqual([-1, 1]);
    expect(padded_range(NaN, 3, 2)).toEqual([-1, 1]);
  });
});
