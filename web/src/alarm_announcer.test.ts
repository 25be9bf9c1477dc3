import { describe, expect, it } from 'vitest';
import {
  activeAnnouncements,
  AlarmAnnouncer,
  alarmCount,
  alarmTitle,
  REARM_MS,
  REPEAT_MS,
  type Announcement,
} from './alarm_announcer';
import type { EventMessage, StateSnapshot } from './types';

const snap = (...alarms: [string, string][]) =>
  ({ alarms: alarms.map(([code, message]) => ({ code, message, since_ms: 0 })) }) as unknown as StateSnapshot;
const items = (...codes: string[]) =>
  activeAnnouncements(snap(...codes.map((c) => [c, ''] as [string, string])), 'open', true);
const keys = (a: Announcement[]) => a.map((x) => x.key);

describe('activeAnnouncements', () => {
  it('speaks each console alarm with its message', () => {
    const a = activeAnnouncements(
      snap(['glove_lost', 'holding position'], ['uav_link_lost', '']),
      'open',
      true,
    );
    expect(a).toEqual([
      { key: 'glove_lost', speech: 'Alarm. glove lost. holding position.', level: 'alarm' },
      { key: 'uav_link_lost', speech: 'Alarm. uav link lost.', level: 'alarm' },
    ]);
  });
  it('names a lost console connection only once it had been open, without the old alarms', () => {
    expect(activeAnnouncements(snap(['glove_lost', '']), 'connecting', false)).toEqual([]);
    expect(keys(activeAnnouncements(snap(['glove_lost', '']), 'closed', true))).toEqual(['link']);
  });
});

describe('AlarmAnnouncer', () => {
  it('announces a new alarm once, not at every snapshot', () => {
    const an = new AlarmAnnouncer();
    expect(keys(an.update(items('glove_stale'), 0, true))).toEqual(['glove_stale']);
    for (let t = 33; t < 3000; t += 33) expect(an.update(items('glove_stale'), t, true)).toEqual([]);
    // a second alarm joins: only it is announced
    expect(keys(an.update(items('glove_stale', 'glove_lost'), 3000, true))).toEqual(['glove_lost']);
    expect(an.update(items('glove_lost', 'glove_stale'), 3033, true)).toEqual([]);
  });
  it('does not repeat an alarm that flaps within REARM_MS, does after', () => {
    const an = new AlarmAnnouncer();
    an.update(items('uav_link_lost'), 0, true);
    an.update(items(), 1000, true);
    expect(an.update(items('uav_link_lost'), 1000 + REARM_MS - 1, true)).toEqual([]);
    an.update(items(), 20_000, true);
    expect(keys(an.update(items('uav_link_lost'), 20_000 + REARM_MS, true))).toEqual(['uav_link_lost']);
  });
  it('holds alarms back until sound may play, then announces those still active', () => {
    const an = new AlarmAnnouncer();
    expect(an.update(items('glove_stale', 'recorder'), 0, false)).toEqual([]);
    expect(an.update(items('glove_stale', 'recorder'), 100, false)).toEqual([]);
    // the recorder alarm cleared before the first click: not announced
    an.update(items('glove_stale'), 200, false);
    expect(keys(an.update(items('glove_stale'), 300, true))).toEqual(['glove_stale']);
    expect(an.update(items('glove_stale'), 400, true)).toEqual([]);
    // sound turned off by the operator: new alarms wait, and come when it is on again
    expect(an.update(items('glove_stale', 'glove_lost'), 500, false)).toEqual([]);
    expect(keys(an.update(items('glove_stale', 'glove_lost'), 600, true))).toEqual(['glove_lost']);
  });
  it('announces an autopilot warning once per text per REPEAT_MS, not info', () => {
    const an = new AlarmAnnouncer();
    const ev = (severity: number, text: string) =>
      ({ type: 'event', kind: 'autopilot', t_ms: 1, severity, text }) as unknown as EventMessage;
    const a = an.autopilotEvents(
      [ev(4, 'PreArm: Need Position Estimate'), ev(6, 'Takeoff detected')],
      0,
      true,
    );
    expect(a).toEqual([
      {
        key: 'autopilot:PreArm: Need Position Estimate',
        speech: 'Autopilot warning. PreArm: Need Position Estimate',
        level: 'warning',
      },
    ]);
    expect(an.autopilotEvents([ev(4, 'PreArm: Need Position Estimate')], REPEAT_MS - 1, true)).toEqual([]);
    expect(an.autopilotEvents([ev(2, 'Battery critical')], 10, true)[0].speech).toBe(
      'Autopilot error. Battery critical',
    );
    expect(an.autopilotEvents([ev(4, 'PreArm: Need Position Estimate')], REPEAT_MS + 1, true)).toHaveLength(
      1,
    );
  });
});

describe('title and count', () => {
  it('counts console alarms and a lost or stale connection', () => {
    expect(alarmCount(snap(), 'open', false)).toBe(0);
    expect(alarmCount(snap(['glove_lost', ''], ['recorder', '']), 'open', false)).toBe(2);
    expect(alarmCount(snap(['glove_lost', '']), 'open', true)).toBe(2);
    expect(alarmCount(snap(['glove_lost', '']), 'closed', false)).toBe(1);
  });
  it('says the alarm state in the title', () => {
    expect(alarmTitle(0)).toBe('Glove2UAV console');
    expect(alarmTitle(1)).toBe('⚠ 1 alarm · Glove2UAV');
    expect(alarmTitle(2)).toBe('⚠ 2 alarms · Glove2UAV');
  });
});
