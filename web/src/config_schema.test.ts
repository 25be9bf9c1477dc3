import { describe, expect, it } from 'vitest';
// the document the console serves at GET /api/openapi.json (embedded from docs/openapi.json), and
// the defaults (data/config.json, docs/config.md)
import doc from '../../docs/openapi.json';
import defaults from '../../data/config.json';
import { configSchema, defaultFromDescription, unitFromDescription } from './config_schema';

describe('description prose', () => {
  it.each([
    ['Madgwick gradient-descent gain. Range 0 .. 2. Default 0.1.', 0.1, ''],
    ['Glove gap up to this. Range 0 .. 2000, ms. Default 60.', 60, 'ms'],
    ['Horizontal speed at full tilt. Range 0.1 .. 15, m/s. Default 4.', 4, 'm/s'],
    ['Wrist estimator: robust or madgwick. Default "robust".', 'robust', ''],
    [
      'Speeds of levels 1, 2, 3 (increasing). Range 0.1 .. 20, m/s. Default [1.5,2.5,3.5].',
      [1.5, 2.5, 3.5],
      'm/s',
    ],
    ['Delete older ones (0 off; read at start). Range 0 .. 1e+07, MB. Default 0.', 0, 'MB'],
    ['Use the magnetometer. Default true.', true, ''],
    ['No default here.', undefined, ''],
  ])('%s', (desc, def, unit) => {
    expect(defaultFromDescription(desc)).toEqual(def);
    expect(unitFromDescription(desc)).toBe(unit);
  });
});

describe("configSchema from the console's OpenAPI document", () => {
  const s = configSchema(doc);
  it('gives the choices of the settings that are choices', () => {
    expect(s.get('wrist.filter')).toMatchObject({
      type: 'string',
      choices: ['robust', 'madgwick'],
      default: 'robust',
    });
    expect(s.get('safety.stale_action')).toMatchObject({
      type: 'string',
      choices: ['hold', 'land'],
      default: 'hold',
    });
    expect(s.get('glove.id')).toMatchObject({ type: 'string', default: '' });
    expect(s.get('glove.id')?.choices).toBeUndefined();
  });
  it('gives numbers their range, step, unit and default', () => {
    expect(s.get('safety.stale_after_ms')).toMatchObject({
      type: 'number',
      min: 50,
      max: 2000,
      step: 'any',
      unit: 'ms',
      default: 250,
    });
    expect(s.get('glove.median_half_width')).toMatchObject({
      type: 'integer',
      min: 0,
      max: 7,
      step: 1,
      default: 0,
    });
    expect(s.get('mapping.forward.deadzone_deg')).toMatchObject({ min: 0, max: 30, unit: 'deg', default: 5 });
    expect(s.get('haptics.speed_thresholds_m_s')).toMatchObject({
      type: 'number_list',
      min: 0.1,
      max: 20,
      minItems: 3,
      maxItems: 3,
      default: [1.5, 2.5, 3.5],
    });
    expect(s.get('wrist.use_mag')).toMatchObject({ type: 'boolean', default: true });
  });
  it('covers every leaf GET /api/config returns, each with a default', () => {
    const leaves: [string, unknown][] = [];
    const walk = (o: Record<string, unknown>, p: string) => {
      for (const [k, v] of Object.entries(o)) {
        if (v && typeof v === 'object' && !Array.isArray(v)) walk(v as Record<string, unknown>, `${p}${k}.`);
        else leaves.push([`${p}${k}`, v]);
      }
    };
    walk(defaults, '');
    expect(leaves.length).toBeGreaterThan(30);
    for (const [path, value] of leaves) {
      expect(s.has(path), path).toBe(true);
      expect(s.get(path)?.default, path).toEqual(value);
    }
  });
  it('is empty for a document without a Config schema', () => {
    expect(configSchema({}).size).toBe(0);
    expect(configSchema(null).size).toBe(0);
  });
});
