// The settings form's model: flattens the config JSON into editable fields keyed by dotted path
// (the same path the API names in error.field), rebuilds the object from edited text, and maps
// an API error onto the field at fault. With the console's schema (config_schema.ts) a field also
// knows its choices, range, unit and default: choices become a `choice` field, values are checked
// against the range before Save, and the form can tell a changed field and reset one to default.
import type { FieldSchema } from './config_schema';
import { unitFromName } from './format';

export type FieldKind = 'number' | 'number_list' | 'boolean' | 'text' | 'choice';

export interface ConfigField {
  path: string; // "haptic.speed_thresholds_m_s"
  section: string; // "haptic"
  name: string; // "speed_thresholds_m_s"
  kind: FieldKind;
  value: unknown;
  schema?: FieldSchema;
}

type Json = null | boolean | number | string | Json[] | { [k: string]: Json };

export function flattenConfig(cfg: unknown, prefix = ''): ConfigField[] {
  const out: ConfigField[] = [];
  if (!cfg || typeof cfg !== 'object' || Array.isArray(cfg)) return out;
  for (const [k, v] of Object.entries(cfg as Record<string, unknown>)) {
    const path = prefix ? `${prefix}.${k}` : k;
    const section = path.includes('.') ? path.slice(0, path.lastIndexOf('.')) : '';
    if (v && typeof v === 'object' && !Array.isArray(v)) {
      out.push(...flattenConfig(v, path));
    } else if (Array.isArray(v) && v.every((x) => typeof x === 'number')) {
      out.push({ path, section, name: k, kind: 'number_list', value: v });
    } else if (typeof v === 'number') {
      out.push({ path, section, name: k, kind: 'number', value: v });
    } else if (typeof v === 'boolean') {
      out.push({ path, section, name: k, kind: 'boolean', value: v });
    } else if (typeof v === 'string') {
      out.push({ path, section, name: k, kind: 'text', value: v });
    }
    // other arrays (objects in lists) are not editable here and are sent back unchanged
  }
  return out;
}

/**
 * The fields with what the schema says of each (by path): a string with allowed values becomes a
 * `choice`. Fields the schema does not know keep their kind and have no schema.
 */
export function withSchema(fields: ConfigField[], schema: Map<string, FieldSchema>): ConfigField[] {
  return fields.map((f) => {
    const s = schema.get(f.path);
    if (!s) return f;
    return { ...f, schema: s, kind: f.kind === 'text' && s.choices?.length ? 'choice' : f.kind };
  });
}

/** Text shown in an input for a field value. */
export function fieldText(f: ConfigField): string {
  return valueText(f.kind, f.value);
}

function valueText(kind: FieldKind, value: unknown): string {
  if (kind === 'number_list' && Array.isArray(value)) return value.join(', ');
  return String(value);
}

/** The unit shown beside a field: the schema's, else the one its name ends with. */
export function fieldUnit(f: ConfigField): string {
  return f.schema?.unit || unitFromName(f.name);
}

/** The field's default as its input shows it, or null when the schema gives none. */
export function defaultText(f: ConfigField): string | null {
  const d = f.schema?.default;
  if (d === undefined) return null;
  return valueText(f.kind, d);
}

/** The hint under a field: its range (or choices) and default, e.g. "50 – 2000 ms · default 250". */
export function fieldHint(f: ConfigField): string {
  const s = f.schema;
  if (!s) return '';
  const parts: string[] = [];
  const unit = fieldUnit(f);
  if (s.min !== undefined || s.max !== undefined) {
    const range = `${s.min ?? '…'} – ${s.max ?? '…'}${unit ? ` ${unit}` : ''}`;
    parts.push(f.kind === 'number_list' ? `${s.maxItems ?? ''} values, each ${range}`.trim() : range);
  }
  const d = defaultText(f);
  if (d !== null) parts.push(`default ${d === '' ? '(empty)' : d}`);
  return parts.join(' · ');
}

/** Whether an input's parsed value differs from the loaded one. */
export function isChanged(f: ConfigField, value: unknown): boolean {
  return JSON.stringify(value) !== JSON.stringify(f.value);
}

/** Whether a parsed value is the schema's default (false when it gives none). */
export function isDefault(f: ConfigField, value: unknown): boolean {
  return f.schema?.default !== undefined && JSON.stringify(value) === JSON.stringify(f.schema.default);
}

/**
 * Checks a parsed value against the field's schema (range, integer, choices, list length): the
 * message for the operator, or null when it fits. The console checks again (and the cross-field
 * rules), so this only saves a round trip.
 */
export function checkField(f: ConfigField, value: unknown): string | null {
  const s = f.schema;
  if (!s) return null;
  const unit = fieldUnit(f);
  const inRange = (v: number) => (s.min === undefined || v >= s.min) && (s.max === undefined || v <= s.max);
  const range = `${s.min ?? '…'} .. ${s.max ?? '…'}${unit ? ` ${unit}` : ''}`;
  if (f.kind === 'choice') {
    return s.choices?.includes(String(value)) ? null : `one of ${s.choices?.join(', ')}`;
  }
  if (f.kind === 'number' && typeof value === 'number') {
    if (s.type === 'integer' && !Number.isInteger(value)) return 'a whole number is needed';
    return inRange(value) ? null : `out of range ${range}`;
  }
  if (f.kind === 'number_list' && Array.isArray(value)) {
    const n = value.length;
    if (s.minItems !== undefined && s.minItems === s.maxItems && n !== s.minItems)
      return `${s.minItems} values are needed`;
    if (s.minItems !== undefined && n < s.minItems) return `at least ${s.minItems} values are needed`;
    if (s.maxItems !== undefined && n > s.maxItems) return `at most ${s.maxItems} values`;
    const bad = (value as number[]).find((v) => !inRange(v));
    return bad === undefined ? null : `${bad} is out of range ${range}`;
  }
  return null;
}

export interface ParseResult {
  ok: boolean;
  value?: unknown;
  message?: string;
}

/** Parses an input's text for a field (client-side check only: the API validates for real). */
export function parseField(kind: FieldKind, text: string | boolean): ParseResult {
  if (kind === 'boolean') return { ok: true, value: Boolean(text) };
  const s = String(text).trim();
  if (kind === 'text' || kind === 'choice') return { ok: true, value: s };
  if (kind === 'number') {
    if (s === '' || !Number.isFinite(Number(s))) return { ok: false, message: 'a number is needed' };
    return { ok: true, value: Number(s) };
  }
  const parts = s === '' ? [] : s.split(/[\s,;]+/).filter((p) => p !== '');
  const nums = parts.map(Number);
  if (nums.some((n) => !Number.isFinite(n)))
    return { ok: false, message: 'a list of numbers separated by commas is needed' };
  return { ok: true, value: nums };
}

/** A deep copy of `base` with the value at dotted `path` replaced. */
export function setPath(base: unknown, path: string, value: unknown): unknown {
  const root = JSON.parse(JSON.stringify(base ?? {})) as { [k: string]: Json };
  const keys = path.split('.');
  let obj: { [k: string]: Json } = root;
  for (let i = 0; i < keys.length - 1; i++) {
    const next = obj[keys[i]];
    if (!next || typeof next !== 'object' || Array.isArray(next)) obj[keys[i]] = {};
    obj = obj[keys[i]] as { [k: string]: Json };
  }
  obj[keys[keys.length - 1]] = value as Json;
  return root;
}

/**
 * The form field an API error names: the exact path, else the path without an array index
 * ("a.b[1]" or "a.b.1" -> "a.b"), else the longest field path that is a prefix of it or the
 * shortest field under it. null when nothing fits (the message is then shown at the top).
 */
export function fieldForError(field: string | undefined, paths: string[]): string | null {
  if (!field) return null;
  const set = new Set(paths);
  if (set.has(field)) return field;
  const noIndex = field.replace(/\[\d+\]$/, '').replace(/\.\d+$/, '');
  if (set.has(noIndex)) return noIndex;
  const under = paths.filter((p) => p.startsWith(`${field}.`)).sort((a, b) => a.length - b.length);
  if (under.length) return under[0];
  let best: string | null = null;
  for (const p of paths) {
    if (field.startsWith(`${p}.`) || field.startsWith(`${p}[`)) {
      if (!best || p.length > best.length) best = p;
    }
  }
  return best;
}
