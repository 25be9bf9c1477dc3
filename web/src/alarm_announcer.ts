// Which alarms are announced aloud, and when (pure; alarm_sound.ts plays them). An alarm is
// announced once when it is raised, not at every snapshot; one that clears and comes back within
// REARM_MS (a flapping link) is not announced again. Alarms raised while the page may not play
// sound yet (no click so far, as browsers require) are announced when it may, if still active.
// Autopilot warnings (STATUSTEXT severity <= 4) are announced once per text per REPEAT_MS.
import { normaliseMessage } from './autopilot_log';
import type { EventMessage, StateSnapshot } from './types';
import type { LinkStatus } from './ws_client';

export const REARM_MS = 10_000;
export const REPEAT_MS = 30_000;

export interface Announcement {
  /** what identifies the alarm: its code, or "link" for the console connection */
  key: string;
  /** what is spoken */
  speech: string;
  /** the tone: 'alarm' (a fault), 'warning' (an autopilot warning) */
  level: 'alarm' | 'warning';
}

/** "glove_lost" -> "glove lost". */
export function words(code: string): string {
  return code.replace(/_/g, ' ').trim();
}

/**
 * The active alarms as announcements: the console's (snapshot `alarms`) and a lost connection
 * to the console (only once it had been open: not while the page first connects).
 */
export function activeAnnouncements(
  state: StateSnapshot | null,
  link: LinkStatus,
  wasOpen: boolean,
): Announcement[] {
  const out: Announcement[] = [];
  if (link !== 'open' && wasOpen)
    out.push({ key: 'link', speech: 'Alarm. No connection to the console.', level: 'alarm' });
  // while the connection is down the last snapshot's alarms are old news: not announced
  if (link !== 'open') return out;
  const seen = new Set<string>();
  for (const a of state?.alarms ?? []) {
    const code = String(a.code ?? 'alarm');
    if (seen.has(code)) continue;
    seen.add(code);
    const msg = typeof a.message === 'string' ? a.message.trim() : '';
    out.push({ key: code, speech: `Alarm. ${words(code)}${msg ? `. ${msg}` : ''}.`, level: 'alarm' });
  }
  return out;
}

/** Number of alarms the title and favicon show: the console's and a lost or stale connection. */
export function alarmCount(state: StateSnapshot | null, link: LinkStatus, stale: boolean): number {
  const own = link !== 'open' || stale ? 1 : 0;
  return own + (link === 'open' ? (state?.alarms ?? []).length : 0);
}

/** The page title: "⚠ 2 alarms · Glove2UAV" with alarms, "Glove2UAV console" without. */
export function alarmTitle(count: number): string {
  if (count <= 0) return 'Glove2UAV console';
  return `⚠ ${count} alarm${count === 1 ? '' : 's'} · Glove2UAV`;
}

export class AlarmAnnouncer {
  /** keys active at the last update */
  private active = new Set<string>();
  /** when each key last cleared */
  private clearedAt = new Map<string, number>();
  /** raised while sound could not play: announced once it can, if still active */
  private unheard = new Set<string>();
  /** autopilot texts announced, and when */
  private spokenText = new Map<string, number>();

  /**
   * The announcements due now, given the active alarms. `canPlay` false (no click yet, or the
   * operator turned sound off) holds new ones back; they are announced once it is true again, if
   * still active.
   */
  update(items: Announcement[], nowMs: number, canPlay: boolean): Announcement[] {
    const out: Announcement[] = [];
    const now = new Set(items.map((i) => i.key));
    for (const key of this.active) {
      if (!now.has(key)) {
        this.clearedAt.set(key, nowMs);
        this.unheard.delete(key);
      }
    }
    for (const it of items) {
      const isNew = !this.active.has(it.key);
      const cleared = this.clearedAt.get(it.key);
      const flapping = cleared !== undefined && nowMs - cleared < REARM_MS;
      if (isNew && !flapping) {
        if (canPlay) out.push(it);
        else this.unheard.add(it.key);
      } else if (canPlay && this.unheard.has(it.key)) {
        out.push(it);
      }
      if (canPlay) this.unheard.delete(it.key);
    }
    this.active = now;
    return out;
  }

  /** Announcements for new autopilot warnings among WebSocket events (severity <= 4). */
  autopilotEvents(events: EventMessage[], nowMs: number, canPlay: boolean): Announcement[] {
    const out: Announcement[] = [];
    for (const e of events) {
      if (e.kind !== 'autopilot') continue;
      const m = normaliseMessage(e);
      if (!m || m.severity > 4) continue;
      const last = this.spokenText.get(m.text);
      if (last !== undefined && nowMs - last < REPEAT_MS) continue;
      this.spokenText.set(m.text, nowMs);
      if (this.spokenText.size > 200) this.spokenText.delete(this.spokenText.keys().next().value as string);
      if (canPlay)
        out.push({
          key: `autopilot:${m.text}`,
          speech: `Autopilot ${m.severity <= 3 ? 'error' : 'warning'}. ${m.text}`,
          level: m.severity <= 3 ? 'alarm' : 'warning',
        });
    }
    return out;
  }
}
