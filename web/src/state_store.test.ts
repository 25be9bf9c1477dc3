import { describe, expect, it } from 'vitest';
import { MAX_PENDING_EVENTS, StateStore } from './state_store';
import { ReconnectingSocket, type SocketLike } from './ws_client';

const state = (tMs: number) => JSON.stringify({ type: 'state', t_ms: tMs });

describe('StateStore', () => {
  it('is stale before any state and more than 1 s after the last one', () => {
    const s = new StateStore();
    expect(s.isStale(0)).toBe(true);
    s.ingestText(state(1), 100);
    expect(s.isStale(100)).toBe(false);
    expect(s.isStale(1100)).toBe(false);
    expect(s.isStale(1101)).toBe(true);
    s.ingestText(state(2), 1500);
    expect(s.isStale(1600)).toBe(false);
  });

  it('coalesces a burst of states into one render of the newest', () => {
    const s = new StateStore();
    for (let i = 0; i < 500; i++) s.ingestText(state(i), i);
    expect(s.takeNewState()?.t_ms).toBe(499);
    expect(s.takeNewState()).toBeNull();
    s.ingestText(state(500), 500);
    expect(s.takeNewState()?.t_ms).toBe(500);
  });

  it('rejects malformed and unknown messages without touching the state', () => {
    const s = new StateStore();
    s.ingestText(state(7), 0);
    expect(s.ingestText('{not json', 1)).toBe(false);
    expect(s.ingestText('{"type":"other"}', 2)).toBe(false);
    expect(s.ingestText('null', 3)).toBe(false);
    expect(s.badMessages).toBe(3);
    expect(s.state()?.t_ms).toBe(7);
  });

  it('bounds the event queue, dropping the oldest', () => {
    const s = new StateStore();
    const n = MAX_PENDING_EVENTS + 50;
    for (let i = 0; i < n; i++) s.ingestText(JSON.stringify({ type: 'event', kind: 'haptic', t_ms: i }), i);
    const ev = s.drainEvents();
    expect(ev.length).toBe(MAX_PENDING_EVENTS);
    expect(ev[0].t_ms).toBe(50);
    expect(s.droppedEvents).toBe(50);
    expect(s.drainEvents().length).toBe(0);
  });
});

class FakeSocket implements SocketLike {
  onopen: ((ev: unknown) => void) | null = null;
  onclose: ((ev: unknown) => void) | null = null;
  onerror: ((ev: unknown) => void) | null = null;
  onmessage: ((ev: { data: unknown }) => void) | null = null;
  closed = false;
  close() {
    this.closed = true;
  }
}

describe('ReconnectingSocket', () => {
  function harness() {
    const sockets: FakeSocket[] = [];
    const timers: { fn: () => void; ms: number }[] = [];
    let now = 0;
    const store = new StateStore();
    const rs = new ReconnectingSocket('ws://x/ws', store, {
      create: () => {
        const f = new FakeSocket();
        sockets.push(f);
        return f;
      },
      now: () => now,
      setTimeout: (fn, ms) => timers.push({ fn, ms }),
      clearTimeout: () => {},
      rand: () => 0,
    });
    return { sockets, timers, store, rs, setNow: (t: number) => (now = t) };
  }

  it('reconnects with growing delays and resets them after a successful open', () => {
    const h = harness();
    h.rs.start();
    expect(h.sockets.length).toBe(1);
    h.sockets[0].onclose!({});
    expect(h.timers.map((t) => t.ms)).toEqual([250]);
    h.timers[0].fn();
    h.sockets[1].onclose!({});
    h.timers[1].fn();
    h.sockets[2].onclose!({});
    expect(h.timers.map((t) => t.ms)).toEqual([250, 500, 1000]);
    h.timers[2].fn();
    h.sockets[3].onopen!({});
    expect(h.rs.status).toBe('open');
    h.sockets[3].onclose!({});
    expect(h.timers[3].ms).toBe(250);
  });

  it('feeds messages into the store with the receive time', () => {
    const h = harness();
    h.rs.start();
    h.sockets[0].onopen!({});
    h.setNow(42);
    h.sockets[0].onmessage!({ data: state(9) });
    expect(h.store.state()?.t_ms).toBe(9);
    expect(h.store.ageMs(42)).toBe(0);
  });

  it('stops reconnecting after stop()', () => {
    const h = harness();
    h.rs.start();
    h.rs.stop();
    expect(h.sockets[0].closed).toBe(true);
    expect(h.timers.length).toBe(0);
  });
});
