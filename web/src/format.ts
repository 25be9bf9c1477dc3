// Unit formatting for the dashboard: fixed decimals, units, and a dash for missing values.

export const DASH = '–';

function finite(v: unknown): v is number {
  return typeof v === 'number' && Number.isFinite(v);
}

/**
 * A loosely typed JSON value (an event's `action`, `gesture`, `reason`) as text: a string as it is,
 * a number or boolean printed, null or undefined as `fallback`, anything else as its JSON (never
 * "[object Object]").
 */
export function asText(v: unknown, fallback = ''): string {
  if (v === null || v === undefined) return fallback;
  if (typeof v === 'string') return v;
  if (typeof v === 'number' || typeof v === 'boolean' || typeof v === 'bigint') return String(v);
  try {
    return JSON.stringify(v) ?? fallback;
  } catch {
    return fallback;
  }
}

/** `v` with `digits` decimals and a unit, or a dash when missing/NaN. "-0.0" prints as "0.0". */
export function fmt(v: unknown, digits = 1, unit = ''): string {
  if (!finite(v)) return DASH;
  let s = v.toFixed(digits);
  if (/^-0(\.0+)?$/.test(s)) s = s.slice(1);
  return unit ? `${s} ${unit}` : s;
}

/** Signed value: "+1.2" / "-1.2" / "0.0". */
export function fmtSigned(v: unknown, digits = 1, unit = ''): string {
  if (!finite(v)) return DASH;
  const s = fmt(v, digits);
  const out = s !== (0).toFixed(digits) && v > 0 ? `+${s}` : s;
  return unit ? `${out} ${unit}` : out;
}

/** Signed degrees, the sign glued to the number: "+12.3°". */
export function fmtDeg(v: unknown, digits = 1): string {
  const s = fmtSigned(v, digits);
  return s === DASH ? s : `${s}°`;
}

/** Duration in s as "m:ss" or "h:mm:ss". */
export function fmtDuration(s: unknown): string {
  if (!finite(s) || s < 0) return DASH;
  const total = Math.round(s);
  const h = Math.floor(total / 3600);
  const m = Math.floor((total % 3600) / 60);
  const sec = total % 60;
  const ss = String(sec).padStart(2, '0');
  return h > 0 ? `${h}:${String(m).padStart(2, '0')}:${ss}` : `${m}:${ss}`;
}

/** Console time (ms since the console started) as "mm:ss"; minutes go on past 59 ("75:03"). */
export function fmtClockMs(tMs: unknown): string {
  if (!finite(tMs) || tMs < 0) return DASH;
  const total = Math.floor(tMs / 1000);
  return `${String(Math.floor(total / 60)).padStart(2, '0')}:${String(total % 60).padStart(2, '0')}`;
}

/** Unix ms as local "YYYY-MM-DD HH:MM:SS". */
export function fmtDatetime(ms: unknown): string {
  if (!finite(ms)) return DASH;
  const d = new Date(ms);
  const p = (n: number) => String(n).padStart(2, '0');
  return `${d.getFullYear()}-${p(d.getMonth() + 1)}-${p(d.getDate())} ${p(d.getHours())}:${p(d.getMinutes())}:${p(d.getSeconds())}`;
}

export function fmtPct(v: unknown, digits = 0): string {
  return fmt(v, digits, '%');
}

/** The unit a field's name ends in (STYLE: units in names), for form labels. */
export function unitFromName(name: string): string {
  const table: [RegExp, string][] = [
    [/_m_s_per_deg$/, 'm/s per °'],
    [/_deg_s_per_deg$/, '°/s per °'],
    [/_m_s2$/, 'm/s²'],
    [/_m_s$/, 'm/s'],
    [/_deg_s$/, '°/s'],
    [/_deg$/, '°'],
    [/_rad_s$/, 'rad/s'],
    [/_rad$/, 'rad'],
    [/_ms$/, 'ms'],
    [/_us$/, 'µs'],
    [/_s$/, 's'],
    [/_hz$/, 'Hz'],
    [/_m$/, 'm'],
    [/_v$/, 'V'],
    [/_pct$/, '%'],
    [/_g$/, 'g'],
    [/_uT$/i, 'µT'],
  ];
  for (const [re, u] of table) if (re.test(name)) return u;
  return '';
}

/** "speed_thresholds_m_s" -> "speed thresholds" (unit dropped: it is shown apart). */
export function labelFromName(name: string): string {
  const unitSuffix = /_(m_s_per_deg|deg_s_per_deg|m_s2|m_s|deg_s|rad_s|deg|rad|ms|us|s|hz|m|v|pct|g|uT)$/i;
  return name.replace(unitSuffix, '').replace(/_/g, ' ');
}
