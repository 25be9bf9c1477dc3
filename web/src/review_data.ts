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
 * Nulls shorter than this are bridged: a few times the spacing of a downsampled series, at
 * least 0.5 s (series of different streams interleave on the shared axis).
 */
export function maxGapS(t: number[], maxPoints: number): number {
  if (t.length < 2) return 0.5;
  return Math.max(0.5, (3 * (t[t.length - 1] - t[0])) / Math.max(1, maxPoints));
}

export function reviewColumns(resp: SeriesResponse, maxPoints = PLOT_MAX_POINTS): ReviewColumns {
  const cols = alignSeries(resp, [...PLOT_SERIES]);
  const t = cols[0] as number[];
  const gap = maxGapS(t, maxPoints);
  const c = (name: (typeof PLOT_SERIES)[number]) => fillGaps(t, cols[1 + PLOT_SERIES.indexOf(name)], gap);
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
    uav_forward: fillGaps(t, vel.forward, gap),
    uav_right: fillGaps(t, vel.right, gap),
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
