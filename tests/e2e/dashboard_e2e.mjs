// Browser end-to-end test of the dashboard: Debian's chromium driven by playwright-core against a
// real `g2u serve` with the virtual glove (scenarios `tilts` then `calibration`, one database).
// Checks: orientation changes as the hand tilts; Reset pose and Hold work; the calibration wizard
// completes; the recorded session opens in review with plots and trajectory; no console error.
// Screenshots of every page go to $G2U_ARTIFACTS (default <repo>/build/test-artifacts).
// Exit 0 pass, 1 fail, 77 skip (chromium absent).
// Usage: node dashboard_e2e.mjs --g2u PATH/TO/g2u
// Dev only: G2U_E2E_BASE_URL=http://127.0.0.1:18080 runs the page checks against an already running
// console (e.g. tests/e2e/dev/mock_console.mjs) instead of starting g2u; ctest never sets it.
import { spawn } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';

const CHROMIUM = process.env.G2U_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(CHROMIUM)) {
  console.log(`SKIP: ${CHROMIUM} not found (install Debian's chromium: scripts/setup with G2U_SETUP_BROWSER=1)`);
  process.exit(77);
}
const { chromium } = await import('playwright-core');

const arg = (name, def) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : def; };
const REPO = resolve(new URL('../..', import.meta.url).pathname);
const G2U = arg('--g2u', process.env.G2U_BINARY || join(REPO, 'build/g2u'));
const ART = process.env.G2U_ARTIFACTS || join(REPO, 'build/test-artifacts');
const DEV_URL = process.env.G2U_E2E_BASE_URL || '';
mkdirSync(ART, { recursive: true });

const failures = [];
const console_errors = [];
let expected_http_errors = 0; // responses the test provokes on purpose (a rejected config)
let passed = 0;
const check = (ok, what) => { if (ok) { passed++; console.log(`ok   ${what}`); } else { failures.push(what); console.log(`FAIL ${what}`); } };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function free_port() {
  return new Promise((res, rej) => {
    const s = createServer();
    s.once('error', rej);
    s.listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => res(p)); });
  });
}

async function start_console(scenario, db) {
  const port = await free_port();
  let ws_port = await free_port();
  while (ws_port === port) ws_port = await free_port();
  const args = ['serve', '--http', `127.0.0.1:${port}`, '--ws', String(ws_port), '--sim-glove', scenario, '--db', db];
  console.log(`# starting ${G2U} ${args.join(' ')}`);
  const proc = spawn(G2U, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  proc.stdout.on('data', (d) => (log += d));
  proc.stderr.on('data', (d) => (log += d));
  const base = `http://127.0.0.1:${port}`;
  for (let i = 0; i < 100; i++) {
    if (proc.exitCode !== null) throw new Error(`g2u serve exited with ${proc.exitCode}:\n${log}`);
    try { const r = await fetch(`${base}/api/state`); if (r.ok) return { base, proc, log: () => log }; } catch { /* not up yet */ }
    await sleep(100);
  }
  proc.kill('SIGKILL');
  throw new Error(`g2u serve did not answer /api/state within 10 s:\n${log}`);
}

async function stop_console(c) {
  if (!c?.proc || c.proc.exitCode !== null) return;
  c.proc.kill('SIGINT');
  for (let i = 0; i < 50 && c.proc.exitCode === null; i++) await sleep(100);
  if (c.proc.exitCode === null) { console.log('# g2u did not stop on SIGINT within 5 s: killing'); c.proc.kill('SIGKILL'); }
}

const get = async (base, path) => (await fetch(base + path)).json();

function watch_console(page, label) {
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    // chromium logs every 4xx response as a console error: only the one the test provokes is allowed
    if (expected_http_errors > 0 && /Failed to load resource: the server responded with a status of 400/.test(m.text())) { expected_http_errors--; return; }
    console_errors.push(`${label}: ${m.text()}`);
  });
  page.on('pageerror', (e) => console_errors.push(`${label}: uncaught ${e.message}`));
}

const num = (t) => Number(String(t).replace(/[^0-9+\-.]/g, ''));

async function live_checks(page, base) {
  await page.goto(`${base}/#/live`);
  await page.waitForFunction(() => document.querySelector('[data-testid=tilt-forward]')?.textContent !== '–', null, { timeout: 10000 });
  // relative angles exist once a reference pose is set: press R (the shortcut) first
  await page.keyboard.press('r');
  await sleep(300);
  const samples = [];
  for (let i = 0; i < 20; i++) {
    samples.push([num(await page.textContent('[data-testid=tilt-forward]')), num(await page.textContent('[data-testid=tilt-right]'))]);
    await sleep(200);
  }
  const span = (k) => Math.max(...samples.map((s) => s[k])) - Math.min(...samples.map((s) => s[k]));
  check(Math.max(span(0), span(1)) > 5, `live: orientation changes as the hand tilts (span fwd ${span(0).toFixed(1)}°, right ${span(1).toFixed(1)}°)`);
  const gl = await page.evaluate(() => !!document.querySelector('[data-testid=hand3d] canvas'));
  check(gl, 'live: the 3D hand is drawn (WebGL canvas)');
  await page.screenshot({ path: join(ART, 'live.png') });

  // Reset pose (button): the angles right after are small, relative to the new reference
  const t_click = Date.now();
  await page.click('[data-testid=btn-reset-pose]');
  await page.waitForSelector('[data-testid=toast]', { timeout: 3000 });
  const toast = await page.textContent('[data-testid=toast]');
  check(/Reset pose: sent/.test(toast ?? ''), `live: Reset pose accepted (${toast})`);
  const s = await get(base, '/api/state');
  // the hand keeps moving: right after the reset q_rel may differ from identity by at most what it
  // turned since the click (its angular rate times the elapsed time), plus a margin
  const elapsed_s = (Date.now() - t_click) / 1000;
  const w = Math.min(1, Math.abs(s.hand.q_rel[0]) / Math.hypot(...s.hand.q_rel));
  const angle_deg = (2 * Math.acos(w) * 180) / Math.PI;
  const bound_deg = Math.hypot(...s.hand.rate_deg_s) * elapsed_s * 1.5 + 3;
  check(s.hand.reference_set && angle_deg < bound_deg,
    `live: after Reset pose q_rel is near identity (${angle_deg.toFixed(1)}° < ${bound_deg.toFixed(1)}° after ${elapsed_s.toFixed(2)} s)`);

  // Arm and Takeoff through their confirmation dialogs, then Hold with the space key
  await page.click('[data-testid=btn-arm]');
  await page.waitForSelector('[data-testid=confirm-dialog]');
  await page.screenshot({ path: join(ART, 'live_confirm_arm.png') });
  await page.click('[data-testid=confirm-ok]');
  await page.fill('[data-testid=takeoff-alt]', '2');
  await page.click('[data-testid=btn-takeoff]');
  await page.waitForSelector('[data-testid=confirm-dialog]');
  await page.click('[data-testid=confirm-ok]');
  let armed = false;
  for (let i = 0; i < 30 && !armed; i++) { armed = (await get(base, '/api/state')).uav.armed; await sleep(100); }
  check(armed, 'live: Arm through the confirmation dialog arms the UAV');
  await sleep(1500);
  await page.click('body', { position: { x: 5, y: 700 } });
  await page.keyboard.press('Space');
  let held = false;
  for (let i = 0; i < 20 && !held; i++) {
    await sleep(100);
    const c = (await get(base, '/api/state')).command;
    held = c.motion_enabled === false || Math.hypot(c.forward_m_s, c.right_m_s) < 0.01;
  }
  check(held, 'live: space (Hold) zeroes the commanded velocity');
  await page.screenshot({ path: join(ART, 'live_after_hold.png') });
  return s.session_id;
}

async function settings_checks(page, base) {
  await page.goto(`${base}/#/settings`);
  await page.waitForSelector('[data-testid=settings-form]', { timeout: 5000 });
  const path = await page.evaluate(() => [...document.querySelectorAll('[data-field]')].map((e) => e.getAttribute('data-field')).find((p) => p.endsWith('speed_thresholds_m_s')));
  const field = `[data-field="${path}"]`;
  const has = path ? await page.$(field) : null;
  check(!!has, 'settings: the haptic speed thresholds are in the form');
  if (has) {
    const before = await page.inputValue(field);
    await page.fill(field, '3, 2, 1');
    expected_http_errors = 1;
    await page.click('[data-testid=settings-save]');
    await page.waitForFunction((p) => (document.querySelector(`[data-error-for="${p}"]`)?.textContent ?? '') !== '', path, { timeout: 3000 }).catch(() => {});
    const msg = await page.textContent(`[data-error-for="${path}"]`);
    check(!!msg, `settings: the API's validation message shows beside the field (${msg})`);
    await page.screenshot({ path: join(ART, 'settings_error.png') });
    expected_http_errors = 0;
    await page.fill(field, before);
  }
  await page.screenshot({ path: join(ART, 'settings.png'), fullPage: true });
}

async function calibration_checks(page, base) {
  await page.goto(`${base}/#/calibration`);
  await page.waitForSelector('[data-testid=cal-step]', { timeout: 5000 });
  const n = (await page.$$('[data-testid=cal-steps] li')).length;
  check(n > 0, `calibration: the wizard lists ${n} steps`);
  await page.click('[data-testid=cal-steps] li:nth-child(1)'); // start from the first step
  let saw_progress = false;
  for (let i = 0; i < n; i++) {
    for (let attempt = 0; attempt < 3; attempt++) {
      await page.click('[data-testid=cal-start]');
      await page.waitForSelector('[data-testid=cal-step][data-status=running]', { timeout: 5000 }).catch(() => {});
      const status = await page.waitForFunction(() => {
        const s = document.querySelector('[data-testid=cal-step]')?.getAttribute('data-status');
        return s === 'done' || s === 'refused' ? s : null;
      }, null, { timeout: 30000, polling: 100 }).then((h) => h.jsonValue()).catch(() => 'timeout');
      const pct = await page.textContent('[data-testid=cal-progress-text]');
      if (num(pct) > 0) saw_progress = true;
      if (status === 'refused') {
        const reason = await page.textContent('[data-testid=cal-reason]');
        console.log(`# step ${i + 1} refused (${reason}): retrying`);
        await page.screenshot({ path: join(ART, 'calibration_refused.png') });
        continue;
      }
      if (status === 'timeout') { check(false, `calibration: step ${i + 1} finishes within 30 s`); return; }
      break;
    }
    if (i === 0) await page.screenshot({ path: join(ART, 'calibration_step1_done.png') });
    if (i + 1 < n) {
      const next = await page.$('[data-testid=cal-next]:not([disabled])');
      if (!next) { check(false, `calibration: step ${i + 1} done and Next enabled`); return; }
      await next.click();
    }
  }
  check(saw_progress, 'calibration: the progress bar moved');
  await page.waitForSelector('[data-testid=cal-save]:not([disabled])', { timeout: 3000 }).catch(() => {});
  const can_save = await page.$('[data-testid=cal-save]:not([disabled])');
  check(!!can_save, 'calibration: every step done, Save enabled');
  if (can_save) {
    await can_save.click();
    await page.waitForSelector('[data-testid=toast]');
    const t = await page.textContent('[data-testid=toast]');
    check(/saved/i.test(t ?? ''), `calibration: saved (${t})`);
  }
  await page.screenshot({ path: join(ART, 'calibration.png') });
}

async function review_checks(page, base, session_id) {
  await page.goto(`${base}/#/sessions`);
  await page.waitForSelector('[data-testid=sessions-table] tbody tr', { timeout: 5000 });
  await page.screenshot({ path: join(ART, 'sessions.png') });
  const row = session_id ? `[data-session="${session_id}"]` : '[data-testid=sessions-table] tbody tr';
  check(!!(await page.$(row)), `sessions: the recorded session ${session_id ?? ''} is listed`);
  await page.click(row);
  await page.waitForSelector('[data-testid=review-plot] canvas', { timeout: 10000 });
  await page.waitForSelector('[data-testid=topdown]');
  const plots = (await page.$$('[data-testid=review-plot] .uplot')).length;
  check(plots >= 2, `review: ${plots} synchronised plots`);
  const id = session_id ?? num(await page.textContent('[data-testid=review-title]'));
  const ser = await get(base, `/api/sessions/${id}/series?names=hand.tilt_forward_deg,uav.pos_n_m&max_points=200`);
  check(Array.isArray(ser.t_s) && ser.t_s.length > 10, `review: the session has series data (${ser.t_s?.length ?? 0} rows)`);
  const track_px = await page.evaluate(() => {
    const c = document.querySelector('[data-testid=topdown]');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if ((d[i] === 0x90 && d[i + 1] === 0xca && d[i + 2] === 0xf9) || (d[i] === 0x0b && d[i + 1] === 0x4f && d[i + 2] === 0x9c)) n++;
    return n;
  });
  check(track_px > 20, `review: the top-down trajectory is drawn (${track_px} px)`);
  check(!!(await page.$('[data-testid=traj3d] canvas')), 'review: the 3D trajectory is drawn');
  const t0 = await page.textContent('[data-testid=replay-time]');
  await page.click('[data-testid=replay-play]');
  await sleep(1200);
  const t1 = await page.textContent('[data-testid=replay-time]');
  check(num(t1.split('/')[0]) > num(t0.split('/')[0]), `review: play advances the replay (${t0} -> ${t1})`);
  await page.click('[data-testid=replay-play]');
  await page.screenshot({ path: join(ART, 'review.png'), fullPage: true });
}

const browser = await chromium.launch({
  executablePath: CHROMIUM,
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--enable-unsafe-swiftshader', '--use-angle=swiftshader'],
});
const ctx = await browser.newContext({ viewport: { width: 1280, height: 720 } });
const page = await ctx.newPage();
watch_console(page, 'page');
const tmp = mkdtempSync(join(tmpdir(), 'g2u-e2e-'));
const db = join(tmp, 'e2e.db');
let c = null;
try {
  let session_id;
  if (DEV_URL) {
    console.log(`# DEV RUN against ${DEV_URL} (not the real e2e test)`);
    session_id = null;
    await live_checks(page, DEV_URL);
    await settings_checks(page, DEV_URL);
    await calibration_checks(page, DEV_URL);
    await review_checks(page, DEV_URL, null);
  } else {
    if (!existsSync(G2U)) throw new Error(`g2u binary not found at ${G2U} (pass --g2u)`);
    c = await start_console('tilts', db);
    session_id = await live_checks(page, c.base);
    await settings_checks(page, c.base);
    await page.goto('about:blank');
    await stop_console(c);
    c = await start_console('calibration', db);
    await calibration_checks(page, c.base);
    await review_checks(page, c.base, session_id);
  }
} catch (e) {
  failures.push(`exception: ${e.message}`);
  console.log(`FAIL ${e.stack}`);
  await page.screenshot({ path: join(ART, 'failure.png') }).catch(() => {});
  if (c) console.log(`# g2u log:\n${c.log()}`);
} finally {
  await browser.close();
  await stop_console(c);
  rmSync(tmp, { recursive: true, force: true });
}
check(console_errors.length === 0, `no browser console error${console_errors.length ? `:\n  ${console_errors.join('\n  ')}` : ''}`);
console.log(`# screenshots in ${ART}`);
console.log(`${passed} passed, ${failures.length} failed`);
process.exit(failures.length ? 1 : 0);
