// Session series from the review API in uPlot's layout, and event marks on the same time axis.
import type { SeriesResponse, SessionEvent } from './types';

/**
 * Aligns a series response into uPlot columns [t, names[0], names[1], ...]. Missing series give
 * nulls; columns shorter than t_s are padded with null, longer ones cut; rows whose t is not
 * finite or not increasing are dropped (uPlot requires sorted x).
 */
export function align_series(resp: SeriesResponse, names: string[]): (number | null)[][] {
  const t = Array.isArray(resp.t_s) ? resp.t_s : [];
  const out: (number | null)[][] = [[], ...names.map(() => [])];
  let last = -Infinity;
  for (let i = 0; i < t.length; i++) {
    const ti = t[i];
    if (typeof ti !== 'number' || !Number.isFinite(ti) || ti < last) continue;
    last = ti;
    out[0].push(ti);
    names.forEach((name, j) => {
      const col = resp.series?.[name];
      const v = col && i < col.length ? col[i] : null;
      out[j + 1].push(typeof v === 'number' && Number.isFinite(v) ? v : null);
    });
  }
  return out;
}

/** Index of the last row with t <= t_s (binary search), or 0. */
export function index_at(t: ArrayLike<number | null>, t_s: number): number {
  let lo = 0;
  let hi = t.length - 1;
  if (hi < 0) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if ((t[mid] as number) <= t_s) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

export interface EventMark {
  t_s: number;
  label: string;
  color: string;
}

/** Marks drawn on the review plots for gesture and haptic events. */
export function event_marks(events: SessionEvent[] | undefined): EventMark[] {
  const out: EventMark[] = [];
  for (const e of events ?? []) {
    if (typeof e.t_s !== 'number' || !Number.isFinite(e.t_s)) continue;
    if (e.kind === 'gesture') {
      out.push({ t_s: e.t_s, label: String(e.gesture ?? 'gesture'), color: '#6a1b9a' });
    } else if (e.kind === 'haptic') {
      const level = Number(e.level ?? 0);
      out.push({ t_s: e.t_s, label: level > 0 ? `haptic ${level}` : 'haptic off', color: level > 0 ? '#c62828' : '#9e9e9e' });
    } else if (e.kind === 'alarm') {
      out.push({ t_s: e.t_s, label: String(e.code ?? 'alarm'), color: '#e65100' });
    }
  }
  return out.sort((a, b) => a.t_s - b.t_s);
}
