import { describe, expect, it } from 'vitest';
import { AutopilotLog, normaliseMessage, severityClass, severityLabel } from './autopilot_log';

// Entries as the snapshot's autopilot_messages and "autopilot" events carry them (docs/api.md).
const msg = (tMs: number, text: string, severity = 6) => ({
  t_ms: tMs,
  severity,
  severity_name: ['emergency', 'alert', 'critical', 'error', 'warning', 'notice', 'info', 'debug'][severity],
  text,
});
const ev = (tMs: number, text: string, severity = 4) => ({
  type: 'event',
  kind: 'autopilot',
  ...msg(tMs, text, severity),
});

describe('normaliseMessage', () => {
  it('takes snapshot entries and events', () => {
    expect(normaliseMessage(msg(1200, 'PreArm: Need Position Estimate', 2))).toEqual({
      t_ms: 1200,
      severity: 2,
      severity_name: 'critical',
      text: 'PreArm: Need Position Estimate',
    });
    expect(normaliseMessage(ev(5, 'x'))).toMatchObject({ t_ms: 5, severity: 4, text: 'x' });
  });
  it('names a severity the entry does not name, and reads an odd one as info', () => {
    expect(normaliseMessage({ t_ms: 1, severity: 3, text: 'a' })?.severity_name).toBe('error');
    expect(normaliseMessage({ t_ms: 1, severity: 9, text: 'a' })).toMatchObject({
      severity: 6,
      severity_name: 'info',
    });
    expect(normaliseMessage({ t_ms: 1, text: 'a' })?.severity).toBe(6);
  });
  it('drops entries without a time or a text', () => {
    expect(normaliseMessage({ severity: 4, text: 'a' })).toBeNull();
    expect(normaliseMessage({ t_ms: NaN, text: 'a' })).toBeNull();
    expect(normaliseMessage({ t_ms: 1 })).toBeNull();
    expect(normaliseMessage(null)).toBeNull();
  });
});

describe('severityClass and severityLabel', () => {
  it.each([
    [0, 'bad'],
    [1, 'bad'],
    [2, 'bad'],
    [3, 'bad'],
    [4, 'warn'],
    [5, ''],
    [6, ''],
    [7, ''],
    [NaN, ''],
  ])('severity %s -> %s', (sev, cls) => {
    expect(severityClass(sev)).toBe(cls);
  });
  it('labels the line', () => {
    expect(severityLabel({ t_ms: 0, severity: 2, text: '' })).toBe('CRIT');
    expect(severityLabel({ t_ms: 0, severity: 4, text: '' })).toBe('WARN');
  });
});

describe('AutopilotLog', () => {
  it('seeds from the snapshot, then appends events, each t_ms + text once', () => {
    const log = new AutopilotLog();
    expect(log.add([msg(100, 'boot'), msg(900, 'PreArm: Need Position Estimate', 4)])).toBe(true);
    // the next snapshots repeat the same list: nothing changes
    const v = log.version;
    expect(log.add([msg(100, 'boot'), msg(900, 'PreArm: Need Position Estimate', 4)])).toBe(false);
    expect(log.version).toBe(v);
    // the event of a message the snapshot already had, and a new one
    expect(log.add([ev(900, 'PreArm: Need Position Estimate')])).toBe(false);
    expect(log.add([ev(1500, 'Arming denied', 2)])).toBe(true);
    expect(log.items().map((m) => m.text)).toEqual([
      'boot',
      'PreArm: Need Position Estimate',
      'Arming denied',
    ]);
  });
  it('keeps the same text at another time, and another text at the same time', () => {
    const log = new AutopilotLog();
    log.add([msg(100, 'a'), msg(200, 'a'), msg(200, 'b')]);
    expect(log.items().length).toBe(3);
  });
  it('keeps time order when the snapshot brings older lines after events', () => {
    const log = new AutopilotLog();
    log.add([ev(3000, 'c')]);
    log.add([msg(1000, 'a'), msg(2000, 'b'), msg(3000, 'c')]);
    expect(log.items().map((m) => m.t_ms)).toEqual([1000, 2000, 3000]);
  });
  it('is bounded: the oldest lines go, and do not come back', () => {
    const log = new AutopilotLog(5);
    for (let i = 0; i < 8; i++) log.add([msg(i * 100, `m${i}`)]);
    expect(log.items().map((m) => m.text)).toEqual(['m3', 'm4', 'm5', 'm6', 'm7']);
    expect(log.add([msg(0, 'm0'), msg(700, 'm7')])).toBe(false);
    expect(log.items().length).toBe(5);
    const big = new AutopilotLog();
    big.add(Array.from({ length: 250 }, (_, i) => msg(i, `x${i}`)));
    expect(big.items().length).toBe(100);
    expect(big.items()[0].text).toBe('x150');
  });
  it('starts over when the console clock goes back (a restarted console)', () => {
    const log = new AutopilotLog();
    log.syncClock(5000);
    log.add([msg(4000, 'old run')]);
    expect(log.syncClock(6000)).toBe(false);
    expect(log.syncClock(300)).toBe(true);
    expect(log.items()).toEqual([]);
    log.add([msg(200, 'new run')]);
    expect(log.items().map((m) => m.text)).toEqual(['new run']);
  });
  it('ignores junk in the list', () => {
    const log = new AutopilotLog();
    expect(log.add([null, 3, { text: 'no time' }] as unknown[])).toBe(false);
    expect(log.add(undefined)).toBe(false);
  });
});
