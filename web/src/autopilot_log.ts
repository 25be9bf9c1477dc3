// The autopilot message log of the live page (pure): the snapshot's autopilot_messages (the last
// 20) merged with "autopilot" events, de-duplicated by t_ms + text, in time order, bounded.
import type { AutopilotMessage } from './types';

export const LOG_CAPACITY = 100;
export const SEVERITY_NAMES = [
  'emergency',
  'alert',
  'critical',
  'error',
  'warning',
  'notice',
  'info',
  'debug',
];
const SEVERITY_INFO = 6;

/** The short severity label of a log line ("CRIT", "WARN", ...). */
const SEVERITY_SHORT = ['EMERG', 'ALERT', 'CRIT', 'ERROR', 'WARN', 'NOTE', 'INFO', 'DEBUG'];

/** A message from a snapshot entry or an "autopilot" event, or null when it has no time or text. */
export function normaliseMessage(raw: unknown): AutopilotMessage | null {
  if (!raw || typeof raw !== 'object') return null;
  const r = raw as Record<string, unknown>;
  if (typeof r.t_ms !== 'number' || !Number.isFinite(r.t_ms) || typeof r.text !== 'string') return null;
  const sev =
    typeof r.severity === 'number' && Number.isInteger(r.severity) && r.severity >= 0 && r.severity <= 7
      ? r.severity
      : SEVERITY_INFO;
  const name = typeof r.severity_name === 'string' && r.severity_name ? r.severity_name : SEVERITY_NAMES[sev];
  return { t_ms: r.t_ms, severity: sev, severity_name: name, text: r.text };
}

export function messageKey(m: AutopilotMessage): string {
  return `${m.t_ms}|${m.text}`;
}

/** 'bad' for error and worse (severity <= 3), 'warn' for warning (4), '' otherwise. */
export function severityClass(severity: number): 'bad' | 'warn' | '' {
  if (!Number.isFinite(severity)) return '';
  if (severity <= 3) return 'bad';
  if (severity === 4) return 'warn';
  return '';
}

export function severityLabel(m: AutopilotMessage): string {
  return SEVERITY_SHORT[m.severity] ?? String(m.severity_name ?? '?').toUpperCase();
}

/** The log: oldest first, at most `capacity` lines, each t_ms + text once. */
export class AutopilotLog {
  private lines: AutopilotMessage[] = [];
  private keys = new Set<string>();
  private clockMs = -Infinity;
  /** Bumped on every change (the page redraws when it moves). */
  version = 0;

  constructor(readonly capacity = LOG_CAPACITY) {}

  /** The lines, oldest first. */
  items(): readonly AutopilotMessage[] {
    return this.lines;
  }

  /** Adds raw messages (snapshot list or events); returns true when the log changed. */
  add(raw: unknown[] | null | undefined): boolean {
    let changed = false;
    for (const r of raw ?? []) {
      const m = normaliseMessage(r);
      if (!m) continue;
      const key = messageKey(m);
      if (this.keys.has(key)) continue;
      // full: a line older than every kept one was dropped already (or would be at once)
      if (this.lines.length >= this.capacity && m.t_ms < this.lines[0].t_ms) continue;
      let i = this.lines.length;
      while (i > 0 && this.lines[i - 1].t_ms > m.t_ms) i--;
      this.lines.splice(i, 0, m);
      this.keys.add(key);
      changed = true;
    }
    while (this.lines.length > this.capacity) this.keys.delete(messageKey(this.lines.shift()!));
    if (changed) this.version++;
    return changed;
  }

  /** Follows the console clock (snapshot t_ms): when it goes back, the console restarted and the
   * old lines are of another run, so the log starts over. Returns true when it cleared. */
  syncClock(tMs: number): boolean {
    if (!Number.isFinite(tMs)) return false;
    const restarted = tMs < this.clockMs;
    this.clockMs = tMs;
    if (restarted && this.lines.length) {
      this.clear();
      return true;
    }
    return false;
  }

  clear(): void {
    this.lines = [];
    this.keys.clear();
    this.version++;
  }
}
