import { describe, expect, it } from 'vitest';
import { backoffDelayMs, DEFAULT_BACKOFF } from './backoff';

describe('backoffDelayMs', () => {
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
    expect(backoffDelayMs(attempt, p)).toBe(ms);
  });
  it('jitter only shortens, by at most the jitter fraction', () => {
    expect(backoffDelayMs(3, DEFAULT_BACKOFF, 0)).toBe(2000);
    expect(backoffDelayMs(3, DEFAULT_BACKOFF, 1)).toBe(1600);
    expect(backoffDelayMs(3, DEFAULT_BACKOFF, 0.5)).toBe(1800);
  });
});
