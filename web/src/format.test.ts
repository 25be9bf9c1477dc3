import { describe, expect, it } from 'vitest';
import {
  asText,
  DASH,
  fmt,
  fmtClockMs,
  fmtDeg,
  fmtDuration,
  fmtSigned,
  labelFromName,
  unitFromName,
} from './format';

describe('format', () => {
  it.each([
    [1.234, 1, '', '1.2'],
    [1.25, 2, 'm/s', '1.25 m/s'],
    [-0.04, 1, '', '0.0'],
    [NaN, 1, 'm', DASH],
    [null, 1, '', DASH],
    [undefined, 0, '', DASH],
    [Infinity, 1, '', DASH],
  ])('fmt(%s, %i, %s) = %s', (v, d, u, out) => {
    expect(fmt(v, d, u)).toBe(out);
  });
  it('signs', () => {
    expect(fmtSigned(2.5)).toBe('+2.5');
    expect(fmtSigned(-2.5)).toBe('-2.5');
    expect(fmtSigned(0.01)).toBe('0.0');
    expect(fmtDeg(12.34)).toBe('+12.3°');
    expect(fmtDeg(NaN)).toBe(DASH);
  });
  it.each([
    [0, '0:00'],
    [59.6, '1:00'],
    [125, '2:05'],
    [3725, '1:02:05'],
    [-1, DASH],
  ])('duration %s = %s', (s, out) => {
    expect(fmtDuration(s)).toBe(out);
  });
  it.each([
    [0, '00:00'],
    [12345, '00:12'],
    [59999, '00:59'],
    [60000, '01:00'],
    [4503000, '75:03'],
    [-5, DASH],
    [NaN, DASH],
  ])('console clock %s ms = %s', (t, out) => {
    expect(fmtClockMs(t)).toBe(out);
  });
  it.each([
    ['speed_thresholds_m_s', 'm/s', 'speed thresholds'],
    ['max_yaw_rate_deg_s', '°/s', 'max yaw rate'],
    ['deadzone_deg', '°', 'deadzone'],
    ['stale_ms', 'ms', 'stale'],
    ['gain', '', 'gain'],
    ['altitude_step_m', 'm', 'altitude step'],
    ['gain_m_s_per_deg', 'm/s per °', 'gain'],
    ['gain_deg_s_per_deg', '°/s per °', 'gain'],
  ])('%s: unit %s, label %s', (name, unit, label) => {
    expect(unitFromName(name)).toBe(unit);
    expect(labelFromName(name)).toBe(label);
  });
});

describe('asText', () => {
  it.each([
    ['hold', '?', 'hold'],
    [3, '?', '3'],
    [false, '?', 'false'],
    [null, '?', '?'],
    [undefined, '', ''],
    [{ a: 1 }, '?', '{"a":1}'],
    [[1, 'x'], '?', '[1,"x"]'],
  ])('%j (fallback %j) -> %j', (v, fallback, out) => {
    expect(asText(v, fallback)).toBe(out);
  });
  it('a value JSON cannot print gives the fallback', () => {
    const cyclic: { self?: unknown } = {};
    cyclic.self = cyclic;
    expect(asText(cyclic, '?')).toBe('?');
    expect(asText(() => 1, '?')).toBe('?');
  });
});
