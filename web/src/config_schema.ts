// What the settings form knows of each setting beyond its value: read from the OpenAPI document
// the console serves (GET /api/openapi.json, components.schemas.Config and the groups it refers
// to). Allowed values (enum), range (minimum/maximum, items' for a list) and the type come from the
// schema's keywords; the default and the unit are only in each leaf's description prose ("Range 0
// .. 2000, ms. Default 60."), so they are parsed from there. The schema has no step: integers step
// by 1, other numbers take any value.

export interface FieldSchema {
  type: 'number' | 'integer' | 'string' | 'boolean' | 'number_list' | 'other';
  /** allowed values of a choice */
  choices?: string[];
  min?: number;
  max?: number;
  /** 1 for integers, 'any' for other numbers (the schema gives none) */
  step?: number | 'any';
  /** list length (minItems = maxItems for the haptic thresholds) */
  minItems?: number;
  maxItems?: number;
  /** from "Default X." in the description; undefined when it says none */
  default?: unknown;
  /** from "Range a .. b, UNIT." in the description */
  unit?: string;
  description?: string;
}

type Obj = Record<string, unknown>;
const isObj = (v: unknown): v is Obj => !!v && typeof v === 'object' && !Array.isArray(v);

/** The default a description states ("... Default 0.1." / 'Default "robust".' / "Default [1,2]."). */
export function defaultFromDescription(desc: string | undefined): unknown {
  const d = desc ?? '';
  // the last sentence that starts with "Default " ("Default takeoff altitude. ... Default 1.5.")
  const at = d.lastIndexOf('Default ');
  if (at < 0 || (at > 0 && !/\.\s$/.test(d.slice(0, at)))) return undefined;
  try {
    return JSON.parse(d.slice(at + 8).replace(/\.\s*$/, '')) as unknown;
  } catch {
    return undefined;
  }
}

/** The unit a description states after its range ("Range 0 .. 2000, ms."); '' when none. */
export function unitFromDescription(desc: string | undefined): string {
  const m = /Range \S+ \.\. \S+?, ([^.]+)\./.exec(desc ?? '');
  return m ? m[1].trim() : '';
}

function resolve(doc: Obj, node: unknown, depth = 0): Obj | null {
  if (!isObj(node) || depth > 8) return null;
  const ref = node.$ref;
  if (typeof ref === 'string' && ref.startsWith('#/')) {
    let cur: unknown = doc;
    for (const k of ref.slice(2).split('/')) cur = isObj(cur) ? cur[k] : undefined;
    return resolve(doc, cur, depth + 1);
  }
  return node;
}

const num = (v: unknown): number | undefined => (typeof v === 'number' && Number.isFinite(v) ? v : undefined);

function leaf(node: Obj): FieldSchema {
  const description = typeof node.description === 'string' ? node.description : undefined;
  const base = {
    description,
    default: defaultFromDescription(description),
    unit: unitFromDescription(description),
  };
  const t = node.type;
  if (t === 'string') {
    const choices = Array.isArray(node.enum)
      ? node.enum.filter((x): x is string => typeof x === 'string')
      : [];
    return { ...base, type: 'string', ...(choices.length ? { choices } : {}) };
  }
  if (t === 'boolean') return { ...base, type: 'boolean' };
  if (t === 'number' || t === 'integer')
    return {
      ...base,
      type: t,
      min: num(node.minimum),
      max: num(node.maximum),
      step: t === 'integer' ? 1 : 'any',
    };
  if (t === 'array' && isObj(node.items) && (node.items.type === 'number' || node.items.type === 'integer'))
    return {
      ...base,
      type: 'number_list',
      min: num(node.items.minimum),
      max: num(node.items.maximum),
      step: node.items.type === 'integer' ? 1 : 'any',
      minItems: num(node.minItems),
      maxItems: num(node.maxItems),
    };
  return { ...base, type: 'other' };
}

/**
 * Every leaf of the Config schema by dotted path ("safety.stale_action"); empty when the document
 * has no Config schema (an older console: the form then edits free text as before).
 */
export function configSchema(openapi: unknown): Map<string, FieldSchema> {
  const out = new Map<string, FieldSchema>();
  if (!isObj(openapi)) return out;
  const schemas = isObj(openapi.components) ? openapi.components.schemas : undefined;
  const root = resolve(openapi, isObj(schemas) ? schemas.Config : undefined);
  const walk = (node: Obj | null, prefix: string) => {
    if (!node || !isObj(node.properties)) return;
    for (const [k, v] of Object.entries(node.properties)) {
      const path = prefix ? `${prefix}.${k}` : k;
      const r = resolve(openapi, v);
      if (!r) continue;
      if (r.type === 'object' || isObj(r.properties)) walk(r, path);
      else out.set(path, leaf(r));
    }
  };
  walk(root, '');
  return out;
}
