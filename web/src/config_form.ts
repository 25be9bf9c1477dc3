// The settings form's model: flattens the config JSON into editable fields keyed by dotted path
// (the same path the API names in error.field), rebuilds the object from edited text, and maps
// an API error onto the field at fault.

export type FieldKind = 'number' | 'number_list' | 'boolean' | 'text';

export interface ConfigField {
  path: string; // "haptic.speed_thresholds_m_s"
  section: string; // "haptic"
  name: string; // "speed_thresholds_m_s"
  kind: FieldKind;
  value: unknown;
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

/** Text shown in an input for a field value. */
export function fieldText(f: ConfigField): string {
  if (f.kind === 'number_list') return (f.value as number[]).join(', ');
  return String(f.value);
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
  if (kind === 'text') return { ok: true, value: s };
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
