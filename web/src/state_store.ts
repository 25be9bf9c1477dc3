// Coalesces the WebSocket stream: keeps only the latest state, queues events (bounded), and
// says when the data is stale. Time is passed in (ms, monotonic), so it is testable.
import type { EventMessage, ServerMessage, StateSnapshot } from './types';

export const STALE_AFTER_MS = 1000;
export const MAX_PENDING_EVENTS = 200;

export class StateStore {
  private latest: StateSnapshot | null = null;
  private latestRxMs = -Infinity;
  private version = 0;
  private renderedVersion = 0;
  private events: EventMessage[] = [];
  droppedEvents = 0;
  messages = 0;
  badMessages = 0;

  /** Feeds one raw WebSocket text message received at `nowMs`. Returns false if it was rejected. */
  ingestText(text: string, nowMs: number): boolean {
    let msg: unknown;
    try {
      msg = JSON.parse(text);
    } catch {
      this.badMessages++;
      return false;
    }
    return this.ingest(msg as ServerMessage, nowMs);
  }

  ingest(msg: ServerMessage, nowMs: number): boolean {
    if (!msg || typeof msg !== 'object') {
      this.badMessages++;
      return false;
    }
    this.messages++;
    if (msg.type === 'state') {
      this.latest = msg;
      this.latestRxMs = nowMs;
      this.version++;
      return true;
    }
    if (msg.type === 'event') {
      this.events.push(msg);
      if (this.events.length > MAX_PENDING_EVENTS) {
        const extra = this.events.length - MAX_PENDING_EVENTS;
        this.events.splice(0, extra);
        this.droppedEvents += extra;
      }
      return true;
    }
    this.badMessages++;
    return false;
  }

  /** The newest state, or null before the first one. */
  state(): StateSnapshot | null {
    return this.latest;
  }

  /** The state once per new version (for a render loop); null when nothing new arrived. */
  takeNewState(): StateSnapshot | null {
    if (this.version === this.renderedVersion) return null;
    this.renderedVersion = this.version;
    return this.latest;
  }

  /** All events queued since the last call, oldest first. */
  drainEvents(): EventMessage[] {
    const out = this.events;
    this.events = [];
    return out;
  }

  /** ms since the last state message (Infinity before the first). */
  ageMs(nowMs: number): number {
    return nowMs - this.latestRxMs;
  }

  isStale(nowMs: number): boolean {
    return this.ageMs(nowMs) > STALE_AFTER_MS;
  }
}
