// Session series from the review API in uPlot's layout, and event marks on the same time axis.
import { asText } from './format';
import type { SeriesResponse, SessionEvent } from './types';

/**
 * Aligns a series response into uPlot columns [t, names[0], names[1], ...]. Missing series give
 * nulls; columns shorter than t_s are padded with null, longer ones cut; rows whose t is not
 * finite or not increasing are dropped (uPlot requires sorted x).
 */
export function alignSeries(resp: SeriesResponse, names: string[]): (number | null)[][] {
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

/** Index of the last row with t <= tS (binary search), or 0. */
export function indexAt(t: ArrayLike<number | null>, tS: number): number {
  let lo = 0;
  let hi = t.length - 1;
  if (hi < 0) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if ((t[mid] as number) <= tS) lo = mid;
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
export function eventMarks(events: SessionEvent[] | undefined): EventMark[] {
  const out: EventMark[] = [];
  for (const e of events ?? []) {
    if (typeof e.t_s !== 'number' || !Number.isFinite(e.t_s)) continue;
    if (e.kind === 'gesture') {
      out.push({ t_s: e.t_s, label: asText(e.gesture, 'gesture'), color: '#6a1b9a' });
    } else if (e.kind === 'haptic') {
      const level = Number(e.level ?? 0);
      out.push({
        t_s: e.t_s,
        label: level > 0 ? `haptic ${level}` : 'haptic off',
        color: level > 0 ? '#c62828' : '#9e9e9e',
      });
    } else if (e.kind === 'alarm') {
      out.push({ t_s: e.t_s, label: asText(e.code, 'alarm'), color: '#e65100' });
    }
  }
  return out.sort((a, b) => a.t_s - b.t_s);
}

/**
 * Bridges the nulls of one column where its own samples are at most `maxGapS` apart: series of
 * different streams share one time axis, so each has nulls at the other streams' rows; a real
 * outage (a longer gap) stays a gap. `linear` interpolates, `hold` repeats the previous value (for
 * step signals such as the haptic level). Leading and trailing nulls stay, unless `initial` gives
 * the value before the first sample (then the leading ones take it, and in `hold` mode the
 * trailing ones keep the last sample: a step signal known over the whole axis).
 */
export function fillGaps(
  t: (number | null)[],
  col: (number | null)[],
  maxGapS: number,
  mode: 'linear' | 'hold' = 'linear',
  initial: number | null = null,
): (number | null)[] {
  const out = col.slice();
  let prev = -1;
  // a step signal with a known value before its first sample (the haptic level starts off)
  if (initial !== null) {
    for (let i = 0; i < out.length && (out[i] === null || out[i] === undefined); i++) out[i] = initial;
  }
  for (let i = 0; i < col.length; i++) {
    if (col[i] === null || col[i] === undefined) continue;
    if (prev >= 0 && i - prev > 1) {
      const t0 = t[prev] as number,
        t1 = t[i] as number;
      if (t1 - t0 <= maxGapS) {
        const v0 = col[prev] as number,
          v1 = col[i] as number;
        for (let k = prev + 1; k < i; k++) {
          const f = t1 > t0 ? ((t[k] as number) - t0) / (t1 - t0) : 0;
          out[k] = mode === 'hold' ? v0 : v0 + (v1 - v0) * f;
        }
      }
    }
    prev = i;
  }
  if (initial !== null && mode === 'hold' && prev >= 0) {
    for (let k = prev + 1; k < out.length; k++) out[k] = col[prev];
  }
  return out;
}

/**
 * UAV velocity in its body frame (forward, right), row by row, from the recorded NED velocity
 * (north, east) and heading (deg clockwise from north); null where one of them is missing.
 */
export function bodyVelocityColumns(
  vn: (number | null)[],
  ve: (number | null)[],
  yawDeg: (number | null)[],
): { forward: (number | null)[]; right: (number | null)[] } {
  const forward: (number | null)[] = [];
  const right: (number | null)[] = [];
  for (let i = 0; i < vn.length; i++) {
    const n = vn[i],
      e = ve[i],
      y = yawDeg[i];
    if (n === null || e === null || y === null || n === undefined || e === undefined || y === undefined) {
      forward.push(null);
      right.push(null);
      continue;
    }
    const psi = (y * Math.PI) / 180;
    forward.push(n * Math.cos(psi) + e * Math.sin(psi));
    right.push(-n * Math.sin(psi) + e * Math.cos(psi));
  }
  return { forward, right };
}

/** Nulls of a column between its first and last sample (breaks in the drawn line). */
export function interiorNulls(col: (number | null)[]): number {
  let first = -1,
    last = -1;
  col.forEach((v, i) => {
    if (v === null || v === undefined) return;
    if (first < 0) first = i;
    last = i;
  });
  let n = 0;
  for (let i = first + 1; first >= 0 && i < last; i++) if (col[i] === null || col[i] === undefined) n++;
  return n;
}
