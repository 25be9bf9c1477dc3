import { describe, expect, it } from 'vitest';
import {
  checkField,
  defaultText,
  fieldForError,
  fieldHint,
  fieldText,
  fieldUnit,
  flattenConfig,
  isChanged,
  isDefault,
  parseField,
  setPath,
  withSchema,
} from './config_form';
import type { FieldSchema } from './config_schema';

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

describe('with the console schema', () => {
  const schema = new Map<string, FieldSchema>([
    ['wrist.filter', { type: 'string', choices: ['robust', 'madgwick'], default: 'robust' }],
    ['safety.stale_after_ms', { type: 'number', min: 50, max: 2000, step: 'any', unit: 'ms', default: 250 }],
    ['glove.median_half_width', { type: 'integer', min: 0, max: 7, step: 1, unit: 'samples', default: 0 }],
    [
      'haptics.speed_thresholds_m_s',
      {
        type: 'number_list',
        min: 0.1,
        max: 20,
        minItems: 3,
        maxItems: 3,
        unit: 'm/s',
        default: [1.5, 2.5, 3.5],
      },
    ],
    ['glove.id', { type: 'string', default: '' }],
  ]);
  const fields = withSchema(
    flattenConfig({
      glove: { id: 'G2U-01', median_half_width: 2 },
      wrist: { filter: 'madgwick', other: 'x' },
      safety: { stale_after_ms: 250 },
      haptics: { speed_thresholds_m_s: [1, 2, 3] },
    }),
    schema,
  );
  const f = (path: string) => fields.find((x) => x.path === path)!;
  it('makes strings with allowed values choices, leaves the others free text', () => {
    expect(f('wrist.filter').kind).toBe('choice');
    expect(f('glove.id').kind).toBe('text');
    expect(f('wrist.other').kind).toBe('text');
    expect(f('wrist.other').schema).toBeUndefined();
  });
  it('shows the unit, range and default', () => {
    expect(fieldUnit(f('safety.stale_after_ms'))).toBe('ms');
    expect(fieldUnit(f('wrist.other'))).toBe('');
    expect(fieldHint(f('safety.stale_after_ms'))).toBe('50 – 2000 ms · default 250');
    expect(fieldHint(f('haptics.speed_thresholds_m_s'))).toBe(
      '3 values, each 0.1 – 20 m/s · default 1.5, 2.5, 3.5',
    );
    expect(fieldHint(f('glove.id'))).toBe('default (empty)');
    expect(fieldHint(f('wrist.other'))).toBe('');
    expect(defaultText(f('wrist.filter'))).toBe('robust');
    expect(defaultText(f('wrist.other'))).toBeNull();
  });
  it('tells changed and default values', () => {
    expect(isChanged(f('safety.stale_after_ms'), 250)).toBe(false);
    expect(isChanged(f('safety.stale_after_ms'), 300)).toBe(true);
    expect(isChanged(f('haptics.speed_thresholds_m_s'), [1, 2, 3])).toBe(false);
    expect(isChanged(f('haptics.speed_thresholds_m_s'), [1, 2, 4])).toBe(true);
    expect(isDefault(f('wrist.filter'), 'robust')).toBe(true);
    expect(isDefault(f('wrist.filter'), 'madgwick')).toBe(false);
    expect(isDefault(f('wrist.other'), 'x')).toBe(false);
  });
  it.each([
    ['safety.stale_after_ms', 50, null],
    ['safety.stale_after_ms', 2000, null],
    ['safety.stale_after_ms', 49, 'out of range 50 .. 2000 ms'],
    ['glove.median_half_width', 2.5, 'a whole number is needed'],
    ['glove.median_half_width', 8, 'out of range 0 .. 7 samples'],
    ['wrist.filter', 'madgwick', null],
    ['wrist.filter', 'kalman', 'one of robust, madgwick'],
    ['haptics.speed_thresholds_m_s', [1, 2, 3], null],
    ['haptics.speed_thresholds_m_s', [1, 2], '3 values are needed'],
    ['haptics.speed_thresholds_m_s', [1, 2, 30], '30 is out of range 0.1 .. 20 m/s'],
    ['wrist.other', 'anything', null],
  ])('checkField %s %j', (path, value, message) => {
    expect(checkField(f(path), value)).toBe(message);
  });
});
