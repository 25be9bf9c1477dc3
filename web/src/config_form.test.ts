import { describe, expect, it } from 'vitest';
import { fieldForError, fieldText, flattenConfig, parseField, setPath } from './config_form';

const cfg = {
  haptic: { speed_thresholds_m_s: [1.5, 2.5, 3.5], enabled: true },
  mapping: { forward: { gain_m_s_per_deg: 0.05, deadzone_deg: 5 }, mode: 'linear' },
  limits: { max_speed_m_s: 3 },
  list_of_objects: [{ a: 1 }],
};

describe('flattenConfig', () => {
  it('lists editable leaves by dotted path with their kinds', () => {
    const f = flattenConfig(cfg);
    expect(f.map((x) => [x.path, x.kind])).toEqual([
      ['haptic.speed_thresholds_m_s', 'number_list'],
      ['haptic.enabled', 'boolean'],
      ['mapping.forward.gain_m_s_per_deg', 'number'],
      ['mapping.forward.deadzone_deg', 'number'],
      ['mapping.mode', 'text'],
      ['limits.max_speed_m_s', 'number'],
    ]);
    expect(f[2].section).toBe('mapping.forward');
    expect(fieldText(f[0])).toBe('1.5, 2.5, 3.5');
  });
});

describe('parseField', () => {
  it.each([
    ['number', '2.5', true, 2.5],
    ['number', '', false, undefined],
    ['number', 'abc', false, undefined],
    ['number_list', '1, 2 3', true, [1, 2, 3]],
    ['number_list', '1, x', false, undefined],
    ['text', ' a ', true, 'a'],
  ] as const)('%s %j', (kind, text, ok, value) => {
    const r = parseField(kind, text);
    expect(r.ok).toBe(ok);
    if (ok) expect(r.value).toEqual(value);
    else expect(r.message).toBeTruthy();
  });
});

describe('setPath', () => {
  it('replaces a nested value without touching the original', () => {
    const out = setPath(cfg, 'mapping.forward.deadzone_deg', 7) as typeof cfg;
    expect(out.mapping.forward.deadzone_deg).toBe(7);
    expect(cfg.mapping.forward.deadzone_deg).toBe(5);
    expect(out.list_of_objects).toEqual([{ a: 1 }]);
  });
});

describe('fieldForError', () => {
  const paths = flattenConfig(cfg).map((f) => f.path);
  it.each([
    ['haptic.speed_thresholds_m_s', 'haptic.speed_thresholds_m_s'],
    ['haptic.speed_thresholds_m_s[1]', 'haptic.speed_thresholds_m_s'],
    ['haptic.speed_thresholds_m_s.2', 'haptic.speed_thresholds_m_s'],
    ['mapping.forward', 'mapping.forward.deadzone_deg'],
    ['limits.max_speed_m_s.value', 'limits.max_speed_m_s'],
    ['nothing.here', null],
    [undefined, null],
  ])('%s -> %s', (field, expected) => {
    expect(fieldForError(field, paths)).toBe(expected);
  });
});
