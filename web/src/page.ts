// The contract between the app shell and a page.
import type { EventMessage, StateSnapshot } from './types';
import type { StateStore } from './state_store';

export interface AppContext {
  store: StateStore;
}

export interface Page {
  /** Builds the page into root. params are the hash route's parts after the page name. */
  mount(root: HTMLElement, params: string[]): void;
  unmount(): void;
  /** Called once per animation frame with the newest state (null when nothing new). */
  onFrame?(state: StateSnapshot | null, nowMs: number, stale: boolean): void;
  onEvents?(events: EventMessage[]): void;
}
