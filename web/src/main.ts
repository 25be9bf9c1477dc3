// App shell: hash router, the shared WebSocket and state store, the render loop, the alarm banner.
import './styles/base.css';
import './styles/live.css';
import './styles/pages.css';
import 'uplot/dist/uPlot.min.css';
import { api, withToken, wsUrl } from './api';
import { setText, toggleClass } from './dom';
import type { Page } from './page';
import { StateStore } from './state_store';
import type { StateSnapshot } from './types';
import { ReconnectingSocket, type LinkStatus, type SocketLike } from './ws_client';
import { LivePage } from './pages/live';
import { CalibrationPage } from './pages/calibration';
import { SessionsPage } from './pages/sessions';
import { ReviewPage } from './pages/review';
import { SettingsPage } from './pages/settings';
import { alarmLines } from './alarms';

const store = new StateStore();
// The WebSocket is on its own port: GET /api/info names it (ws_url); same-origin /ws is the fallback.
let wsTarget = wsUrl();
const socket = new ReconnectingSocket(() => wsTarget, store, {
  create: (url) => new WebSocket(url) as unknown as SocketLike,
  now: () => performance.now(),
  setTimeout: (fn, ms) => setTimeout(fn, ms),
  clearTimeout: (h) => clearTimeout(h as ReturnType<typeof setTimeout>),
  rand: Math.random,
});
let link: LinkStatus = 'connecting';
socket.onStatus = (s) => (link = s);

const routes: Record<string, () => Page> = {
  live: () => new LivePage(store),
  calibration: () => new CalibrationPage(),
  sessions: () => new SessionsPage(),
  session: () => new ReviewPage(),
  settings: () => new SettingsPage(),
};

let current: Page | null = null;
const root = document.getElementById('page')!;

function route(): void {
  const hash = location.hash.replace(/^#\/?/, '').split('?')[0];
  const parts = hash.split('/').filter(Boolean);
  let name = parts[0] ?? 'live';
  let params = parts.slice(1);
  if (name === 'sessions' && params.length) {
    name = 'session';
  }
  if (!routes[name]) {
    name = 'live';
    params = [];
  }
  current?.unmount();
  root.replaceChildren();
  document.querySelectorAll('.topbar nav a').forEach((a) => {
    const r = (a as HTMLElement).dataset.route;
    a.classList.toggle('active', r === name || (r === 'sessions' && name === 'session'));
  });
  current = routes[name]();
  current.mount(root, params);
}

const banner = document.getElementById('alarm-banner')!;
const conn = document.getElementById('conn-status')!;
let bannerKey = '';

function updateShell(state: StateSnapshot | null, now: number, stale: boolean): void {
  const lines = alarmLines(state, link, stale, store.ageMs(now), socket.nextDelayMs());
  const key = lines.join('|');
  if (key !== bannerKey) {
    bannerKey = key;
    banner.replaceChildren(
      ...lines.map((l) =>
        Object.assign(document.createElement('span'), { className: 'alarm', textContent: l }),
      ),
    );
    banner.hidden = lines.length === 0;
  }
  const status = link !== 'open' ? 'down' : stale ? 'stale' : 'ok';
  setText(
    conn,
    link !== 'open'
      ? link === 'connecting'
        ? 'connecting…'
        : 'disconnected'
      : stale
        ? 'DATA STALE'
        : 'live',
  );
  for (const c of ['ok', 'stale', 'down']) toggleClass(conn, c, c === status);
  toggleClass(document.body, 'page-stale', stale);
}

function frame(): void {
  const now = performance.now();
  const stale = store.isStale(now);
  const fresh = store.takeNewState();
  const events = store.drainEvents();
  try {
    updateShell(store.state(), now, stale);
    if (events.length) current?.onEvents?.(events);
    current?.onFrame?.(fresh, now, stale);
  } catch (e) {
    console.warn('render failed', e);
  }
  requestAnimationFrame(frame);
}

window.addEventListener('hashchange', route);
route();
api<{ ws_url?: string }>('GET', '/api/info')
  .then((info) => {
    if (typeof info?.ws_url === 'string' && /^wss?:\/\//.test(info.ws_url)) wsTarget = withToken(info.ws_url);
  })
  .catch(() => {})
  .finally(() => socket.start());
requestAnimationFrame(frame);
