// A WebSocket that reconnects by itself with backoff and feeds a StateStore.
import { backoffDelayMs, DEFAULT_BACKOFF, type BackoffParams } from './backoff';
import type { StateStore } from './state_store';

export type LinkStatus = 'connecting' | 'open' | 'closed';

export interface SocketLike {
  onopen: ((ev: unknown) => void) | null;
  onclose: ((ev: unknown) => void) | null;
  onerror: ((ev: unknown) => void) | null;
  onmessage: ((ev: { data: unknown }) => void) | null;
  close(): void;
}

export interface WsDeps {
  create: (url: string) => SocketLike;
  now: () => number;
  setTimeout: (fn: () => void, ms: number) => unknown;
  clearTimeout: (h: unknown) => void;
  rand: () => number;
}

export class ReconnectingSocket {
  status: LinkStatus = 'closed';
  attempt = 0;
  connects = 0;
  private sock: SocketLike | null = null;
  private timer: unknown = null;
  private stopped = false;
  onStatus: (s: LinkStatus) => void = () => {};

  constructor(
    private url: string | (() => string),
    private store: StateStore,
    private deps: WsDeps,
    private params: BackoffParams = DEFAULT_BACKOFF,
  ) {}

  start(): void {
    this.stopped = false;
    this.open();
  }

  stop(): void {
    this.stopped = true;
    if (this.timer !== null) this.deps.clearTimeout(this.timer);
    this.timer = null;
    const s = this.sock;
    this.sock = null;
    if (s) {
      s.onclose = null;
      s.close();
    }
    this.setStatus('closed');
  }

  /** Delay of the next reconnect attempt, ms (for display). */
  nextDelayMs(): number {
    return backoffDelayMs(this.attempt, this.params, 0);
  }

  private setStatus(s: LinkStatus): void {
    this.status = s;
    this.onStatus(s);
  }

  private open(): void {
    this.setStatus('connecting');
    let s: SocketLike;
    try {
      s = this.deps.create(typeof this.url === 'function' ? this.url() : this.url);
    } catch {
      this.schedule();
      return;
    }
    this.sock = s;
    s.onopen = () => {
      this.attempt = 0;
      this.connects++;
      this.setStatus('open');
    };
    s.onmessage = (ev) => {
      if (typeof ev.data === 'string') this.store.ingestText(ev.data, this.deps.now());
    };
    s.onerror = () => {};
    s.onclose = () => {
      if (this.sock !== s) return;
      this.sock = null;
      this.setStatus('closed');
      this.schedule();
    };
  }

  private schedule(): void {
    if (this.stopped) return;
    const delay = backoffDelayMs(this.attempt, this.params, this.deps.rand());
    this.attempt++;
    this.timer = this.deps.setTimeout(() => {
      this.timer = null;
      if (!this.stopped) this.open();
    }, delay);
  }
}
