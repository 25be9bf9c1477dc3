// App shell: hash router, the shared WebSocket and state store, the render loop, the alarm banner.
import './styles/base.css';
import './styles/live.css';
import './styles/pages.css';
import 'uplot/dist/uPlot.min.css';
import { api, with_token, ws_url } from './api';
import { set_text, toggle_class } from './dom';
import type { Page } from './page';
import { StateStore } from './state_store';
import type { StateSnapshot } from './types';
import { ReconnectingSocket, type LinkStatus, type SocketLike } from './ws_client';
import { LivePage } from './pages/live';
import { CalibrationPage } from './pages/calibration';
import { SessionsPage } from './pages/sessions';
import { ReviewPage } from './pages/review';
import { SettingsPage } from './pages/settings';
import { alarm_lines } from './alarms';

const store = new StateStore();
// The WebSocket is on its own port: GET /api/info names it (ws_url); same-origin /ws is the fallback.
let ws_target = ws_url();
const socket = new ReconnectingSocket(() => ws_target, store, {
  create: (url) => new WebSocket(url) as unknown as SocketLike,
  now: () => performance.now(),
  set_timeout: (fn, ms) => setTimeout(fn, ms),
  clear_timeout: (h) => clearTimeout(h as ReturnType<typeof setTimeout>),
  rand: Math.random,
});
let link: LinkStatus = 'connecting';
socket.on_status = (s) => (link = s);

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
let banner_key = '';

function update_shell(state: StateSnapshot | null, now: number, stale: boolean): void {
  const lines = alarm_lines(state, link, stale, store.age_ms(now), socket.next_delay_ms());
  const key = lines.join('|');
  if (key !== banner_key) {
    banner_key = key;
    banner.replaceChildren(
      ...lines.map((l) =>
        Object.assign(document.createElement('span'), { className: 'alarm', textContent: l }),
      ),
    );
    banner.hidden = lines.length === 0;
  }
  const status = link !== 'open' ? 'down' : stale ? 'stale' : 'ok';
  set_text(
    conn,
    link !== 'open'
      ? link === 'connecting'
        ? 'connecting…'
        : 'disconnected'
      : stale
        ? 'DATA STALE'
        : 'live',
  );
  for (const c of ['ok', 'stale', 'down']) toggle_class(conn, c, c === status);
  toggle_class(document.body, 'page-stale', stale);
}

function frame(): void {
  const now = performance.now();
  const stale = store.is_stale(now);
  const fresh = store.take_new_state();
  const events = store.drain_events();
  try {
    update_shell(store.state(), now, stale);
    if (events.length) current?.on_events?.(events);
    current?.on_frame?.(fresh, now, stale);
  } catch (e) {
    console.warn('render failed', e);
  }
  requestAnimationFrame(frame);
}

window.addEventListener('hashchange', route);
route();
api<{ ws_url?: string }>('GET', '/api/info')
  .then((info) => {
    if (typeof info?.ws_url === 'string' && /^wss?:\/\//.test(info.ws_url))
      ws_target = with_token(info.ws_url);
  })
  .catch(() => {})
  .finally(() => socket.start());
requestAnimationFrame(frame);
