import { describe, expect, it } from 'vitest';
import { backoff_delay_ms, DEFAULT_BACKOFF } from './backoff';

describe('backoff_delay_ms', () => {
  const p = { ...DEFAULT_BACKOFF, jitter: 0 };
  it.each([
    [0, 250],
    [1, 500],
    [2, 1000],
    [3, 2000],
    [4, 4000],
    [5, 5000],
    [50, 5000],
    [-3, 250],
  ])('attempt %i -> %i ms', (attempt, ms) => {
    expect(backoff_delay_ms(attempt, p)).toBe(ms);
  });
  it('jitter only shortens, by at most the jitter fraction', () => {
    expect(backoff_delay_ms(3, DEFAULT_BACKOFF, 0)).toBe(2000);
    expect(backoff_delay_ms(3, DEFAULT_BACKOFF, 1)).toBe(1600);
    expect(backoff_delay_ms(3, DEFAULT_BACKOFF, 0.5)).toBe(1800);
  });
});
