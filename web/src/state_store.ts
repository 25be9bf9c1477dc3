// Coalesces the WebSocket stream: keeps only the latest state, queues events (bounded), and
// says when the data is stale. Time is passed in (ms, monotonic), so it is testable.
import type { EventMessage, ServerMessage, StateSnapshot } from './types';

export const STALE_AFTER_MS = 1000;
export const MAX_PENDING_EVENTS = 200;

export class StateStore {
  private latest: StateSnapshot | null = null;
  private latest_rx_ms = -Infinity;
  private version = 0;
  private rendered_version = 0;
  private events: EventMessage[] = [];
  dropped_events = 0;
  messages = 0;
  bad_messages = 0;

  /** Feeds one raw WebSocket text message received at `now_ms`. Returns false if it was rejected. */
  ingest_text(text: string, now_ms: number): boolean {
    let msg: unknown;
    try {
      msg = JSON.parse(text);
    } catch {
      this.bad_messages++;
      return false;
    }
    return this.ingest(msg as ServerMessage, now_ms);
  }

  ingest(msg: ServerMessage, now_ms: number): boolean {
    if (!msg || typeof msg !== 'object') {
      this.bad_messages++;
      return false;
    }
    this.messages++;
    if (msg.type === 'state') {
      this.latest = msg;
      this.latest_rx_ms = now_ms;
      this.version++;
      return true;
    }
    if (msg.type === 'event') {
      this.events.push(msg);
      if (this.events.length > MAX_PENDING_EVENTS) {
        const extra = this.events.length - MAX_PENDING_EVENTS;
        this.events.splice(0, extra);
        this.dropped_events += extra;
      }
      return true;
    }
    this.bad_messages++;
    return false;
  }

  /** The newest state, or null before the first one. */
  state(): StateSnapshot | null {
    return this.latest;
  }

  /** The state once per new version (for a render loop); null when nothing new arrived. */
  take_new_state(): StateSnapshot | null {
    if (this.version === this.rendered_version) return null;
    this.rendered_version = this.version;
    return this.latest;
  }

  /** All events queued since the last call, oldest first. */
  drain_events(): EventMessage[] {
    const out = this.events;
    this.events = [];
    return out;
  }

  /** ms since the last state message (Infinity before the first). */
  age_ms(now_ms: number): number {
    return now_ms - this.latest_rx_ms;
  }

  is_stale(now_ms: number): boolean {
    return this.age_ms(now_ms) > STALE_AFTER_MS;
  }
}
