// A WebSocket that reconnects by itself with backoff and feeds a StateStore.
import { backoff_delay_ms, DEFAULT_BACKOFF, type BackoffParams } from './backoff';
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
  set_timeout: (fn: () => void, ms: number) => unknown;
  clear_timeout: (h: unknown) => void;
  rand: () => number;
}

export class ReconnectingSocket {
  status: LinkStatus = 'closed';
  attempt = 0;
  connects = 0;
  private sock: SocketLike | null = null;
  private timer: unknown = null;
  private stopped = false;
  on_status: (s: LinkStatus) => void = () => {};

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
    if (this.timer !== null) this.deps.clear_timeout(this.timer);
    this.timer = null;
    const s = this.sock;
    this.sock = null;
    if (s) {
      s.onclose = null;
      s.close();
    }
    this.set_status('closed');
  }

  /** Delay of the next reconnect attempt, ms (for display). */
  next_delay_ms(): number {
    return backoff_delay_ms(this.attempt, this.params, 0);
  }

  private set_status(s: LinkStatus): void {
    this.status = s;
    this.on_status(s);
  }

  private open(): void {
    this.set_status('connecting');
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
      this.set_status('open');
    };
    s.onmessage = (ev) => {
      if (typeof ev.data === 'string') this.store.ingest_text(ev.data, this.deps.now());
    };
    s.onerror = () => {};
    s.onclose = () => {
      if (this.sock !== s) return;
      this.sock = null;
      this.set_status('closed');
      this.schedule();
    };
  }

  private schedule(): void {
    if (this.stopped) return;
    const delay = backoff_delay_ms(this.attempt, this.params, this.deps.rand());
    this.attempt++;
    this.timer = this.deps.set_timeout(() => {
      this.timer = null;
      if (!this.stopped) this.open();
    }, delay);
  }
}
