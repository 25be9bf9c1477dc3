import { describe, expect, it } from 'vitest';
import { RingSeries } from './ring_buffer';

describe('RingSeries', () => {
  it('keeps at most capacity rows, oldest dropped, in time order', () => {
    const r = new RingSeries(5, 2);
    for (let i = 0; i < 8; i++) r.push(i, [i * 10, -i]);
    expect(r.length).toBe(5);
    const w = r.window(100);
    expect(w[0]).toEqual([3, 4, 5, 6, 7]);
    expect(w[1]).toEqual([30, 40, 50, 60, 70]);
    expect(w[2]).toEqual([-3, -4, -5, -6, -7]);
  });
  it('returns only the last window seconds', () => {
    const r = new RingSeries(100, 1);
    for (let i = 0; i <= 30; i++) r.push(i, [i]);
    expect(r.window(20)[0]).toEqual(Array.from({ length: 21 }, (_, i) => i + 10));
  });
  it('turns NaN and non-numbers into null gaps', () => {
    const r = new RingSeries(4, 2);
    r.push(1, [NaN, 2]);
    r.push(2, [1, undefined as unknown as number]);
    const w = r.window(10);
    expect(w[1]).toEqual([null, 1]);
    expect(w[2]).toEqual([2, null]);
  });
  it('ignores a duplicate time and restarts on a clock going back', () => {
    const r = new RingSeries(10, 1);
    r.push(1, [1]);
    r.push(2, [2]);
    r.push(2, [99]);
    expect(r.window(10)[1]).toEqual([1, 2]);
    r.push(0.5, [5]);
    expect(r.window(10)[0]).toEqual([0.5]);
  });
});
