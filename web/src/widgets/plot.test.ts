import { describe, expect, it } from 'vitest';
import { paddedRange } from './plot';

describe('paddedRange', () => {
  it.each([
    // min, max, minSpan -> lo, hi
    [0, 0, 1, -0.5, 0.5], // a flat zero line: ±0.5 m/s, not 0..100
    [2, 2, 1, 1.5, 2.5],
    [0, 100, 1, -5, 105], // wide data: 5 % headroom
    [-1, 1, 4, -2, 2],
  ])('[%d, %d] span >= %d -> [%d, %d]', (min, max, span, lo, hi) => {
    const [a, b] = paddedRange(min, max, span);
    expect(a).toBeCloseTo(lo, 9);
    expect(b).toBeCloseTo(hi, 9);
  });
  it('gives a centred default for an empty scale', () => {
    expect(paddedRange(null, null, 2)).toEqual([-1, 1]);
    expect(paddedRange(NaN, 3, 2)).toEqual([-1, 1]);
  });
});
