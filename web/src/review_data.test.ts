import { describe, expect, it } from 'vitest';
import {
  available,
  maxGapS,
  PLOT_SERIES,
  reviewColumns,
  seriesUrl,
  trackFrom,
  TRACK_SERIES,
} from './review_data';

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
  it('widens the bridged gap with the downsampling of a long session', () => {
    expect(maxGapS([0, 10], 1600)).toBe(0.5);
    expect(maxGapS([0, 3600], 1600)).toBeCloseTo(6.75, 9);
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
