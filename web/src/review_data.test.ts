import { describe, expect, it } from 'vitest';
import {
  available,
  bucketWidthS,
  PLOT_SERIES,
  reviewColumns,
  seriesGapS,
  seriesUrl,
  trackFrom,
  TRACK_SERIES,
} from './review_data';
import { alignSeries, interiorNulls } from './series';
import type { SeriesResponse } from './types';

// The names the console's store offers (storage::SessionStore::series_names()), as of this commit.
const STORE_NAMES = [
  'hand.tilt_forward_deg',
  'hand.tilt_right_deg',
  'hand.yaw_left_deg',
  'hand.rate_x_deg_s',
  'hand.rate_y_deg_s',
  'hand.rate_z_deg_s',
  'finger.index.flex_deg',
  'finger.index.closure',
  'cmd.forward_m_s',
  'cmd.right_m_s',
  'cmd.down_m_s',
  'cmd.yaw_rate_deg_s',
  'cmd.altitude_target_m',
  'uav.north_m',
  'uav.east_m',
  'uav.altitude_m',
  'uav.vn_m_s',
  'uav.ve_m_s',
  'uav.vd_m_s',
  'uav.ground_speed_m_s',
  'uav.roll_deg',
  'uav.pitch_deg',
  'uav.yaw_deg',
  'uav.battery_v',
  'haptic.level',
  'haptic.intensity',
];

describe('series names', () => {
  it('asks only for names the store has', () => {
    expect(available(PLOT_SERIES, STORE_NAMES)).toEqual([...PLOT_SERIES]);
    expect(available(TRACK_SERIES, STORE_NAMES)).toEqual([...TRACK_SERIES]);
  });
  it('drops names the session lacks, keeps all when it lists none', () => {
    expect(available(['a', 'b', 'c'], ['c', 'a'])).toEqual(['a', 'c']);
    expect(available(['a', 'b'], undefined)).toEqual(['a', 'b']);
    expect(available(['a', 'b'], [])).toEqual(['a', 'b']);
  });
  it('builds the series URL, none for no names', () => {
    expect(seriesUrl(7, ['uav.north_m', 'uav.east_m'], 200)).toBe(
      '/api/sessions/7/series?names=uav.north_m%2Cuav.east_m&max_points=200',
    );
    expect(seriesUrl(7, [], 200)).toBeNull();
  });
});

describe('reviewColumns', () => {
  it("joins streams on one axis: bridges the other streams' rows, turns NED velocity into body frame", () => {
    // rows 0 and 2 from the estimate stream, rows 1 and 3 from telemetry (heading 90°: east is forward)
    const cols = reviewColumns({
      t_s: [0, 0.01, 0.02, 0.03],
      series: {
        'hand.tilt_forward_deg': [1, null, 3, null],
        'uav.vn_m_s': [null, 0, null, 0],
        'uav.ve_m_s': [null, 2, null, 4],
        'uav.yaw_deg': [null, 90, null, 90],
        'haptic.level': [1, null, null, 2],
      },
    });
    expect(cols.t).toEqual([0, 0.01, 0.02, 0.03]);
    expect(cols.tilt_forward).toEqual([1, 2, 3, null]);
    expect(cols.uav_forward[0]).toBeNull();
    expect(cols.uav_forward[1]).toBeCloseTo(2, 12);
    expect(cols.uav_forward[2]).toBeCloseTo(3, 12);
    expect(cols.uav_forward[3]).toBeCloseTo(4, 12);
    expect(cols.uav_right[2]).toBeCloseTo(0, 12);
    expect(cols.haptic_level).toEqual([1, 1, 1, 2]);
    expect(cols.cmd_forward).toEqual([null, null, null, null]);
  });
  it('shows the haptic level 0 before the first cue and when the session had none', () => {
    expect(
      reviewColumns({ t_s: [0, 1, 2], series: { 'haptic.level': [null, 2, null] } }).haptic_level,
    ).toEqual([0, 2, 2]);
    expect(reviewColumns({ t_s: [0, 1], series: {} }).haptic_level).toEqual([0, 0]);
  });
  it('bridges over two downsampling buckets and over its own spacing, not the shared axis', () => {
    // 13 names, 1600 points: 61 buckets
    const t = [0, 61];
    expect(bucketWidthS({ t_s: t, series: {}, downsampled: false }, t, 1600)).toBe(0);
    const names = Object.fromEntries(PLOT_SERIES.map((n) => [n, []]));
    expect(bucketWidthS({ t_s: t, series: names, downsampled: true }, t, 1600)).toBeCloseTo(1, 12);
    const t10 = [0, 0.1, 0.2, 0.3, 0.4];
    expect(seriesGapS(t10, [1, 2, null, 3, 4], 0)).toBeCloseTo(0.5, 9);
    expect(seriesGapS(t10, [1, 2, null, 3, 4], 1)).toBe(2.5);
    // a 1 Hz series is bridged over 5 s
    expect(seriesGapS([0, 0.5, 1, 2, 3], [1, null, 2, 3, 4], 0)).toBe(5);
  });
});

// The console's downsampling (storage::SessionStore::series, storage::minmax_rows): each stream's
// span cut into max_points / (2 x names) buckets, each bucket's min and max row of every column
// kept, the streams' kept rows merged on one time axis (null where a row has no value of a series).
function consoleSeries(
  streams: { t: number[]; cols: Record<string, number[]> }[],
  maxPoints: number,
): SeriesResponse {
  const nNames = streams.reduce((n, st) => n + Object.keys(st.cols).length, 0);
  const total = streams.reduce((n, st) => n + st.t.length, 0);
  const down = total > maxPoints;
  const buckets = Math.max(1, Math.floor(maxPoints / (2 * nNames)));
  const rows = new Map<number, Record<string, number>>();
  for (const st of streams) {
    const keep = new Set<number>();
    if (!down) st.t.forEach((_, i) => keep.add(i));
    else {
      const t0 = st.t[0],
        span = st.t[st.t.length - 1] - t0 || 1;
      for (const col of Object.values(st.cols)) {
        const lo = new Map<number, number>(),
          hi = new Map<number, number>();
        col.forEach((v, i) => {
          const b = Math.min(buckets - 1, Math.floor(((st.t[i] - t0) / span) * buckets));
          if (!lo.has(b) || v < col[lo.get(b)!]) lo.set(b, i);
          if (!hi.has(b) || v > col[hi.get(b)!]) hi.set(b, i);
        });
        [...lo.values(), ...hi.values()].forEach((i) => keep.add(i));
      }
    }
    for (const i of keep) {
      const row = rows.get(st.t[i]) ?? {};
      for (const [name, col] of Object.entries(st.cols)) row[name] = col[i];
      rows.set(st.t[i], row);
    }
  }
  const ts = [...rows.keys()].sort((a, b) => a - b);
  const series: Record<string, (number | null)[]> = {};
  for (const st of streams)
    for (const name of Object.keys(st.cols)) series[name] = ts.map((t) => rows.get(t)![name] ?? null);
  return { t_s: ts, series, downsampled: down };
}

// A 5 min flight: the estimate stream at 100 Hz, telemetry at 20 Hz, commands at 50 Hz, haptic
// cues now and then; the telemetry silent over [from, to) s (a link outage) when given.
function flight(outage?: [number, number]): SeriesResponse {
  const times = (hz: number, offset: number) =>
    Array.from({ length: 300 * hz }, (_, i) => offset + i / hz).filter(
      (t) => !outage || hz !== 20 || t < outage[0] || t >= outage[1],
    );
  const wave = (t: number[], f: number, a: number) => t.map((x) => a * Math.sin(2 * Math.PI * f * x));
  const est = times(100, 0.001),
    tel = times(20, 0.004),
    cmd = times(50, 0.007);
  return consoleSeries(
    [
      {
        t: est,
        cols: {
          'hand.rate_x_deg_s': wave(est, 0.3, 40),
          'hand.rate_y_deg_s': wave(est, 0.2, 30),
          'hand.rate_z_deg_s': wave(est, 0.1, 10),
          'hand.tilt_forward_deg': wave(est, 0.05, 25),
          'hand.tilt_right_deg': wave(est, 0.07, 20),
          'hand.yaw_left_deg': wave(est, 0.02, 15),
        },
      },
      {
        t: tel,
        cols: {
          'uav.vn_m_s': wave(tel, 0.05, 3),
          'uav.ve_m_s': wave(tel, 0.07, 2),
          'uav.yaw_deg': wave(tel, 0.01, 90),
          'uav.ground_speed_m_s': wave(tel, 0.05, 3).map(Math.abs),
        },
      },
      { t: cmd, cols: { 'cmd.forward_m_s': wave(cmd, 0.05, 3), 'cmd.right_m_s': wave(cmd, 0.07, 2) } },
      { t: [20, 40, 41, 200], cols: { 'haptic.level': [1, 2, 0, 1] } },
    ],
    1600,
  );
}

describe('reviewColumns on a downsampled flight', () => {
  const plotted = (d: ReturnType<typeof reviewColumns>) =>
    Object.entries(d).filter(([k]) => k !== 't') as [string, (number | null)[]][];
  it('draws every series as one line: no null between its first and last sample', () => {
    const resp = flight();
    expect(resp.downsampled).toBe(true);
    // the streams interleave on the shared axis: telemetry has nulls at most rows, and rows of
    // its own farther apart than any fixed 0.5 s (what drew the UAV velocity as dots)
    const raw = alignSeries(resp, ['uav.vn_m_s']);
    expect(interiorNulls(raw[1])).toBeGreaterThan(raw[1].length / 2);
    const d = reviewColumns(resp);
    for (const [name, col] of plotted(d)) {
      expect(
        col.some((v) => v !== null),
        name,
      ).toBe(true);
      expect(interiorNulls(col), name).toBe(0);
    }
  });
  it('keeps a real outage a gap, and only the outage', () => {
    const d = reviewColumns(flight([100, 160]));
    const inOutage = d.t.map((t) => t > 101 && t < 159);
    for (const name of ['uav_forward', 'uav_right', 'ground_speed'] as const) {
      const col = d[name];
      expect(interiorNulls(col), name).toBeGreaterThan(0);
      col.forEach((v, i) => {
        if (inOutage[i]) expect(v, `${name} at ${d.t[i]}`).toBeNull();
        // known from 2 buckets (~10 s) away from the outage: the kept rows nearest to it
        else if ((d.t[i] > 1 && d.t[i] < 90) || (d.t[i] > 170 && d.t[i] < 299))
          expect(v, `${name} at ${d.t[i]}`).not.toBeNull();
      });
    }
    expect(interiorNulls(d.tilt_forward)).toBe(0);
  });
});

describe('trackFrom', () => {
  it('gives NED with down = -altitude and drops rows without a position', () => {
    const tr = trackFrom({
      t_s: [0, 1, 2],
      series: { 'uav.north_m': [0, null, 2], 'uav.east_m': [1, null, 3], 'uav.altitude_m': [1.5, null, 2] },
    });
    expect(tr).toEqual({ t_s: [0, 2], n: [0, 2], e: [1, 3], d: [-1.5, -2] });
  });
});
