// Reconnection backoff: exponential from base_ms, capped, with optional jitter (pure).

export interface BackoffParams {
  base_ms: number; // first delay. Default 250 ms.
  max_ms: number; // cap. Default 5000 ms.
  factor: number; // growth per failed attempt. Default 2.
  jitter: number; // 0..1 fraction of the delay randomised downward. Default 0.2.
}

export const DEFAULT_BACKOFF: BackoffParams = { base_ms: 250, max_ms: 5000, factor: 2, jitter: 0.2 };

/** Delay before reconnect attempt `attempt` (0 = first retry). `rand` in [0,1). */
export function backoffDelayMs(attempt: number, p: BackoffParams = DEFAULT_BACKOFF, rand = 0): number {
  const n = Math.max(0, Math.floor(attempt));
  const raw = Math.min(p.max_ms, p.base_ms * Math.pow(p.factor, Math.min(n, 30)));
  const r = Math.min(Math.max(rand, 0), 1);
  return Math.round(raw * (1 - p.jitter * r));
}
