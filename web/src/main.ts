// App shell: hash router, the shared WebSocket and state store, the render loop, the alarm banner,
// alarms announced aloud and shown in the tab's title and favicon, the sound and theme toggles.
import './styles/base.css';
import './styles/live.css';
import './styles/pages.css';
import './styles/tablet.css';
import './styles/contrast.css';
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
import { activeAnnouncements, AlarmAnnouncer, alarmCount } from './alarm_announcer';
import { AlarmSound, AlarmTabState } from './alarm_sound';
import { browserStore, loadSound, loadTheme, saveSound, saveTheme, type Theme } from './prefs';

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
let wasOpen = false;
socket.onStatus = (s) => {
  link = s;
  if (s === 'open') wasOpen = true;
};

const prefs = browserStore();
const sound = new AlarmSound(loadSound(prefs));
const announcer = new AlarmAnnouncer();
const tabState = new AlarmTabState();
const soundButton = document.getElementById('sound-toggle') as HTMLButtonElement | null;
let unlockedAtMs = -Infinity;

function showSound(): void {
  if (!soundButton) return;
  const state = !sound.enabled ? 'off' : sound.isUnlocked() ? 'on' : 'locked';
  soundButton.dataset.state = state;
  soundButton.setAttribute('aria-pressed', String(sound.enabled));
  soundButton.textContent =
    state === 'off' ? '♪ Sound off' : state === 'on' ? '♪ Sound on' : '♪ Click to enable sound';
  soundButton.title =
    state === 'off'
      ? 'Alarms are silent: click to speak them aloud'
      : 'Alarms are spoken aloud: click to silence them';
}
sound.onUnlock = () => {
  unlockedAtMs = performance.now();
  showSound();
};
soundButton?.addEventListener('click', () => {
  // the click that unlocked sound (browsers need one) keeps it on rather than turning it off
  if (sound.enabled && performance.now() - unlockedAtMs < 1000) {
    unlockedAtMs = -Infinity;
    return;
  }
  sound.enabled = !sound.enabled;
  saveSound(prefs, sound.enabled);
  showSound();
});
showSound();

const themeButton = document.getElementById('theme-toggle') as HTMLButtonElement | null;
function applyTheme(theme: Theme): void {
  document.documentElement.dataset.theme = theme;
  themeButton?.setAttribute('aria-pressed', String(theme === 'contrast'));
}
themeButton?.addEventListener('click', () => {
  const next: Theme = document.documentElement.dataset.theme === 'contrast' ? 'normal' : 'contrast';
  saveTheme(prefs, next);
  applyTheme(next);
});
applyTheme(loadTheme(prefs));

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

/** Speaks what is newly raised (once), and puts the alarm count in the title and favicon. */
function announce(now: number, stale: boolean, events: ReturnType<StateStore['drainEvents']>): void {
  const state = store.state();
  const canPlay = sound.canPlay();
  const due = [
    ...announcer.update(activeAnnouncements(state, link, wasOpen), now, canPlay),
    ...announcer.autopilotEvents(events, now, canPlay),
  ];
  sound.play(due);
  tabState.update(alarmCount(state, link, stale));
}

function frame(): void {
  const now = performance.now();
  const stale = store.isStale(now);
  const fresh = store.takeNewState();
  const events = store.drainEvents();
  try {
    updateShell(store.state(), now, stale);
    announce(now, stale, events);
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
