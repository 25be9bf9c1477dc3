// The review page's data: which recorded series it asks for (names as GET /api/sessions/{id}
// lists them in series_names), and how the responses become plot columns and a trajectory.
import { alignSeries, bodyVelocityColumns, fillGaps } from './series';
import type { SeriesResponse } from './types';

/** Series of the synchronised plots (storage names, docs/api.md "Sessions"). */
export const PLOT_SERIES = [
  'hand.rate_x_deg_s',
  'hand.rate_y_deg_s',
  'hand.rate_z_deg_s',
  'hand.tilt_forward_deg',
  'hand.tilt_right_deg',
  'hand.yaw_left_deg',
  'uav.vn_m_s',
  'uav.ve_m_s',
  'uav.yaw_deg',
  'uav.ground_speed_m_s',
  'cmd.forward_m_s',
  'cmd.right_m_s',
  'haptic.level',
] as const;
/** Series of the trajectory: north, east, altitude (up). */
export const TRACK_SERIES = ['uav.north_m', 'uav.east_m', 'uav.altitude_m'] as const;
export const PLOT_MAX_POINTS = 1600;
export const TRACK_MAX_POINTS = 2000;

export type Column = (number | null)[];

/** Plot columns on one time axis; UAV velocity already in the body frame (as the command). */
export interface ReviewColumns {
  t: number[];
  rate_x: Column;
  rate_y: Column;
  rate_z: Column;
  tilt_forward: Column;
  tilt_right: Column;
  yaw_left: Column;
  uav_forward: Column;
  uav_right: Column;
  ground_speed: Column;
  cmd_forward: Column;
  cmd_right: Column;
  haptic_level: Column;
}

export interface Track {
  t_s: number[];
  n: number[];
  e: number[];
  d: number[];
}

/** The names of `wanted` the session has (all of them when it does not say what it has). */
export function available(wanted: readonly string[], seriesNames: string[] | undefined): string[] {
  if (!Array.isArray(seriesNames) || seriesNames.length === 0) return [...wanted];
  const have = new Set(seriesNames);
  return wanted.filter((n) => have.has(n));
}

/** The series URL of a session for some names (empty names: null, nothing to ask). */
export function seriesUrl(id: number, names: string[], maxPoints: number): string | null {
  if (!names.length) return null;
  return `/api/sessions/${id}/series?names=${encodeURIComponent(names.join(','))}&max_points=${maxPoints}`;
}

/**
 * Width (s) of one downsampling bucket of a series response, 0 when it was not downsampled. The
 * console cuts the span into max_points / (2 x names asked) buckets per stream and keeps each
 * bucket's extreme rows (storage::SessionStore::series), so two successive samples of one series
 * can be up to two buckets apart however fast it was recorded.
 */
export function bucketWidthS(resp: SeriesResponse, t: number[], maxPoints: number): number {
  if (!resp.downsampled || t.length < 2 || maxPoints <= 0) return 0;
  const names = Math.max(1, Object.keys(resp.series ?? {}).length);
  const buckets = Math.max(1, Math.floor(maxPoints / (2 * names)));
  return (t[t.length - 1] - t[0]) / buckets;
}

/**
 * The longest gap between two of a column's own samples that is bridged: at least 0.5 s, 2.5
 * downsampling buckets, and 5 times the median spacing of its own samples (series of different
 * streams interleave on the shared axis, each at its own rate). A longer gap is a real outage and
 * stays a gap.
 */
export function seriesGapS(t: number[], col: Column, bucketS: number): number {
  const own: number[] = [];
  let prev: number | null = null;
  for (let i = 0; i < col.length; i++) {
    if (col[i] === null || col[i] === undefined) continue;
    if (prev !== null) own.push(t[i] - prev);
    prev = t[i];
  }
  own.sort((a, b) => a - b);
  const median = own.length ? own[own.length >> 1] : 0;
  return Math.max(0.5, 2.5 * bucketS, 5 * median);
}

export function reviewColumns(resp: SeriesResponse, maxPoints = PLOT_MAX_POINTS): ReviewColumns {
  const cols = alignSeries(resp, [...PLOT_SERIES]);
  const t = cols[0] as number[];
  const bucket = bucketWidthS(resp, t, maxPoints);
  // each series is bridged over its own samples' spacing (not the shared axis's)
  const bridge = (col: Column) => fillGaps(t, col, seriesGapS(t, col, bucket));
  const c = (name: (typeof PLOT_SERIES)[number]) => bridge(cols[1 + PLOT_SERIES.indexOf(name)]);
  // the haptic stream records cues only: level 0 before the first one, held between cues
  const level = fillGaps(
    t,
    cols[1 + PLOT_SERIES.indexOf('haptic.level')],
    Infinity,
    'hold',
    t.length ? 0 : null,
  );
  const vel = bodyVelocityColumns(
    cols[1 + PLOT_SERIES.indexOf('uav.vn_m_s')],
    cols[1 + PLOT_SERIES.indexOf('uav.ve_m_s')],
    cols[1 + PLOT_SERIES.indexOf('uav.yaw_deg')],
  );
  return {
    t,
    rate_x: c('hand.rate_x_deg_s'),
    rate_y: c('hand.rate_y_deg_s'),
    rate_z: c('hand.rate_z_deg_s'),
    tilt_forward: c('hand.tilt_forward_deg'),
    tilt_right: c('hand.tilt_right_deg'),
    yaw_left: c('hand.yaw_left_deg'),
    uav_forward: bridge(vel.forward),
    uav_right: bridge(vel.right),
    ground_speed: c('uav.ground_speed_m_s'),
    cmd_forward: c('cmd.forward_m_s'),
    cmd_right: c('cmd.right_m_s'),
    haptic_level: level,
  };
}

/** The trajectory in NED (down = -altitude); rows without a position are dropped. */
export function trackFrom(resp: SeriesResponse): Track {
  const cols = alignSeries(resp, [...TRACK_SERIES]);
  const out: Track = { t_s: [], n: [], e: [], d: [] };
  cols[0].forEach((t, i) => {
    const n = cols[1][i],
      e = cols[2][i],
      alt = cols[3][i];
    if (t === null || n === null || e === null) return;
    out.t_s.push(t);
    out.n.push(n);
    out.e.push(e);
    out.d.push(alt === null ? 0 : -alt);
  });
  return out;
}
