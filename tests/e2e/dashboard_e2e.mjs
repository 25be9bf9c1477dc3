// Browser end-to-end test of the dashboard: Debian's chromium driven by playwright-core against a
// real `g2u serve` with the virtual glove, one database: first `--sim-glove tilts` (live view,
// settings), then a console without a glove of its own fed by a separate `g2u glove-sim --scenario
// calibration` started at a known instant, so every wizard step runs while the scenario holds its
// pose. Checks: orientation changes as the hand tilts; Reset pose and Hold work; the calibration
// wizard shows a refusal with its reason, retries, completes and saves; the recorded session opens
// in review with plots, trajectory and the world; no console error. With a console that sends
// them (and always against the dev mock): the go/no-go checklist says NO-GO (Takeoff disabled,
// its tooltip naming the first failing item) before Reset pose and arming, then GO; the
// autopilot message log highlights warnings; a refused Arm shows the autopilot's reason; the
// takeoff's progress shows beside the buttons.
// Screenshots of every page go to $G2U_ARTIFACTS (default <repo>/build/test-artifacts).
// Exit 0 pass, 1 fail, 77 skip (chromium absent).
// Usage: node dashboard_e2e.mjs --g2u PATH/TO/g2u
// Dev only: G2U_E2E_BASE_URL=http://127.0.0.1:18080 runs the page checks against an already running
// console (e.g. tests/e2e/dev/mock_console.mjs) instead of starting g2u; G2U_E2E_WEB_ROOT=DIR serves
// a fresh `vite build` instead of the embedded copy. ctest sets neither. Start a fresh mock for each
// dev run (its autopilot refuses only the first Arm); MOCK_OLD_CONSOLE=1 on the mock plays a console
// without checklist, flight phase and autopilot messages (those checks are then skipped).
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
const DEV_WEB_ROOT = process.env.G2U_E2E_WEB_ROOT || ''; // dev only: serve a fresh vite build (--web-root)
mkdirSync(ART, { recursive: true });

const failures = [];
const console_errors = [];
let expected_http_errors = 0; // responses the test provokes on purpose (a rejected config, a refused arm)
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

// scenario: the built-in virtual glove's scenario, or null for none (glove frames from outside).
async function start_console(scenario, db, data_dir) {
  const port = await free_port();
  let ws_port = await free_port();
  while (ws_port === port) ws_port = await free_port();
  const args = ['serve', '--http', `127.0.0.1:${port}`, '--ws', String(ws_port), '--glove', 'udp://127.0.0.1:0',
    '--db', db, '--data-dir', data_dir, '--world', 'warehouse', ...(scenario ? ['--sim-glove', scenario] : []),
    ...(DEV_WEB_ROOT ? ['--web-root', DEV_WEB_ROOT] : [])];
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

// A separate virtual glove sending the scenario to the console's glove port; t0_ms when it started.
function start_glove_sim(glove_port, scenario) {
  const args = ['glove-sim', '--to', `127.0.0.1:${glove_port}`, '--scenario', scenario];
  console.log(`# starting ${G2U} ${args.join(' ')}`);
  const proc = spawn(G2U, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  proc.stdout.on('data', (d) => (log += d));
  proc.stderr.on('data', (d) => (log += d));
  return { proc, t0_ms: Date.now(), log: () => log };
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
    if (expected_http_errors > 0 && /Failed to load resource: the server responded with a status of 4(00|09|22)/.test(m.text())) { expected_http_errors--; return; }
    console_errors.push(`${label}: ${m.text()}`);
  });
  page.on('pageerror', (e) => console_errors.push(`${label}: uncaught ${e.message}`));
}

const num = (t) => Number(String(t).replace(/[^0-9+\-.]/g, ''));

// The checklist as the page shows it: the headline, the failing items, the Takeoff button.
async function checklist_shown(page) {
  return page.evaluate(() => {
    const btn = document.querySelector('[data-testid=btn-takeoff]');
    return {
      headline: document.querySelector('[data-testid=preflight-go]')?.textContent ?? '',
      failing: [...document.querySelectorAll('[data-testid=preflight-items] li[data-state=fail]')].map((li) => li.title),
      takeoff_disabled: !!btn?.disabled,
      takeoff_title: btn?.title ?? '',
    };
  });
}
// The live view fits the 1280x720 window without scrolling (noted at each step, checked at the end).
const layout_misfits = [];
async function note_fit(page, step) {
  const d = await page.evaluate(() => ({ w: document.documentElement.scrollWidth, h: document.documentElement.scrollHeight }));
  if (d.w > 1280 || d.h > 720) layout_misfits.push(`${step} ${d.w}x${d.h}`);
}

const headline_is = (page, want, timeout = 5000) =>
  page.waitForFunction((w) => document.querySelector('[data-testid=preflight-go]')?.textContent === w, want, { timeout }).catch(() => {});

// Arm through its confirmation dialog; 'armed', 'refused' (the page shows an error answer) or 'timeout'.
async function arm_through_dialog(page, base, shot) {
  await page.click('[data-testid=btn-arm]');
  await page.waitForSelector('[data-testid=confirm-dialog]');
  if (shot) await page.screenshot({ path: join(ART, shot) });
  expected_http_errors = 1; // a console that waits for the vehicle answers a refusal with 409
  await page.click('[data-testid=confirm-ok]');
  let outcome = 'timeout';
  for (let i = 0; i < 150 && outcome === 'timeout'; i++) {
    if ((await get(base, '/api/state')).uav.armed) outcome = 'armed';
    else if (await page.$('[data-testid=action-result].bad')) outcome = 'refused';
    else await sleep(100);
  }
  await sleep(100);
  expected_http_errors = 0;
  return outcome;
}

async function live_checks(page, base) {
  await page.goto(`${base}/#/live`);
  await page.waitForFunction(() => document.querySelector('[data-testid=tilt-forward]')?.textContent !== '–', null, { timeout: 10000 });
  // before Reset pose and arming: the checklist (a console that sends one) says NO-GO
  const s0 = await get(base, '/api/state');
  const has_checklist = Array.isArray(s0.preflight?.items);
  // the dev mock must show all of it, unless it plays an older console (MOCK_OLD_CONSOLE)
  const dev_strict = !!DEV_URL && !(await get(base, '/api/info')).mock_old_console;
  if (dev_strict) check(has_checklist && s0.uav.flight_phase !== undefined, 'live: the dev mock sends the preflight checklist and the flight phase');
  if (has_checklist) {
    await headline_is(page, 'NO-GO');
    const c = await checklist_shown(page);
    check(c.headline === 'NO-GO' && c.failing.length > 0, `live: the checklist says NO-GO before Reset pose and arming (${c.headline}: ${c.failing.join('; ')})`);
    check(c.takeoff_disabled && /^Not ready: \S/.test(c.takeoff_title), `live: Takeoff is disabled, its tooltip names the first failing item (${c.takeoff_title})`);
    await page.screenshot({ path: join(ART, 'live_nogo.png') });
    await note_fit(page, 'NO-GO');
  } else {
    console.log('# the console sends no preflight checklist (older console): the NO-GO/GO checks are skipped');
  }
  // the autopilot's messages: warning and worse highlighted (the mock boots with a pre-arm warning)
  const warned = (s0.autopilot_messages ?? []).filter((m) => m.severity <= 4);
  if (warned.length || dev_strict) {
    await page.waitForSelector('[data-testid=autopilot-log] .aplog-line.warn, [data-testid=autopilot-log] .aplog-line.bad', { timeout: 5000 }).catch(() => {});
    const hl = await page.evaluate(() => [...document.querySelectorAll('[data-testid=autopilot-log] .aplog-line')]
      .map((e) => ({ cls: e.className, sev: Number(e.getAttribute('data-severity')), text: e.textContent, bg: getComputedStyle(e).backgroundColor })));
    const warn = hl.find((l) => l.sev === 4);
    const all_marked = hl.every((l) => (l.sev <= 3) === /\bbad\b/.test(l.cls) && (l.sev === 4) === /\bwarn\b/.test(l.cls));
    check(!!warn && /\bwarn\b/.test(warn.cls) && warn.bg !== 'rgba(0, 0, 0, 0)' && all_marked,
      `live: the autopilot log highlights a warning (${warn ? `${warn.text}, ${warn.bg}` : `none of ${hl.length} lines`})`);
  } else {
    console.log('# the autopilot sent no warning: the log highlight check is skipped');
  }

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

  // Arm and Takeoff through their confirmation dialogs, then Hold with the space key. A refused
  // arm (the mock refuses the first one) shows the autopilot's reason; once ready, arm again.
  let arm = await arm_through_dialog(page, base, 'live_confirm_arm.png');
  if (arm === 'refused') {
    const line = await page.textContent('[data-testid=action-result]');
    const toast_text = await page.textContent('[data-testid=toast]').catch(() => '');
    const reason = dev_strict ? /^Arm refused: PreArm: Need Position Estimate/ : /^Arm refused: \S/;
    check(reason.test(line ?? '') && toast_text === line, `live: a refused Arm shows the autopilot's reason (${line})`);
    await page.screenshot({ path: join(ART, 'live_arm_refused.png') });
    await note_fit(page, 'arm refused');
    const logged = await page.textContent('[data-testid=autopilot-log]');
    if (dev_strict) check(/PreArm: Need Position Estimate/.test(logged ?? ''), 'live: the refusal is in the autopilot log too');
    // the autopilot gets ready (the mock: 3 s after the refusal): nothing fails but the arming itself
    let blocking = [];
    for (let i = 0; i < 100; i++) {
      blocking = ((await get(base, '/api/state')).preflight?.items ?? []).filter((it) => it.state === 'fail' && it.id !== 'armed');
      if (!blocking.length) break;
      await sleep(200);
    }
    if (blocking.length) console.log(`# still failing before the second arm: ${blocking.map((it) => `${it.label}: ${it.detail}`).join('; ')}`);
    if (has_checklist && !blocking.length) {
      // ready but not armed: GO, and Takeoff still waits for Arm
      await headline_is(page, 'GO');
      const c = await checklist_shown(page);
      check(c.headline === 'GO' && c.takeoff_disabled && /arm first/i.test(c.takeoff_title), `live: ready but disarmed, Takeoff waits for Arm (${c.headline}, ${c.takeoff_title})`);
    }
    arm = await arm_through_dialog(page, base, null);
  } else if (dev_strict) {
    check(false, `live: the dev mock refuses the first Arm (${arm})`);
  }
  check(arm === 'armed', `live: Arm through the confirmation dialog arms the UAV (${arm})`);
  const answer = await page.textContent('[data-testid=action-result]');
  check(/^Arm: (accepted|sent)/.test(answer ?? ''), `live: the arm's answer is shown (${answer})`);
  if (has_checklist) {
    await headline_is(page, 'GO');
    const c = await checklist_shown(page);
    check(c.headline === 'GO' && !c.takeoff_disabled, `live: the checklist says GO once reset, ready and armed, Takeoff enabled (${c.headline}${c.failing.length ? `: ${c.failing.join('; ')}` : ''})`);
    await page.screenshot({ path: join(ART, 'live_go.png') });
    await note_fit(page, 'GO');
  }
  await page.fill('[data-testid=takeoff-alt]', '2');
  await page.click('[data-testid=btn-takeoff]');
  await page.waitForSelector('[data-testid=confirm-dialog]');
  await page.click('[data-testid=confirm-ok]');
  // the hand's tilts fly the UAV once it is up: wait for it to move, so the session has a track;
  // meanwhile the page shows the flight phase and the takeoff's progress (consoles that send them)
  let moved = 0;
  const phases = [];
  let climb_shot = false;
  for (let i = 0; i < 150 && moved < 1.0; i++) {
    const u = (await get(base, '/api/state')).uav;
    moved = u.landed === 'in_air' ? Math.hypot(u.pos_ned_m[0], u.pos_ned_m[1]) : 0;
    const shown = (await page.textContent('[data-testid=flight-phase]'))?.trim().replace(/\s+/g, ' ');
    if (shown && phases[phases.length - 1] !== shown && phases.length < 200) phases.push(shown);
    if (!climb_shot && /climbing/.test(shown ?? '')) {
      climb_shot = true;
      await page.screenshot({ path: join(ART, 'live_takeoff.png') });
      await note_fit(page, 'climbing');
    }
    await sleep(100);
  }
  check(moved >= 1.0, `live: after Takeoff the hand's tilt flies the UAV (${moved.toFixed(2)} m from home)`);
  if (s0.uav.flight_phase !== undefined) {
    const climbing = phases.find((p) => /TAKING OFF · \S/.test(p));
    check(!!climbing && phases.some((p) => /FLYING/.test(p)), `live: the takeoff's progress shows beside the buttons (${climbing ?? phases[0]} ... ${phases[phases.length - 1]})`);
  }
  await page.screenshot({ path: join(ART, 'live_flying.png') });
  await note_fit(page, 'flying');
  check(layout_misfits.length === 0, `live: the view fits 1280x720 without scrolling${layout_misfits.length ? ` (not at: ${layout_misfits.join(', ')})` : ''}`);
  // the shortcut acts when no field has the focus (the takeoff altitude had it)
  await page.evaluate(() => { if (document.activeElement instanceof HTMLElement) document.activeElement.blur(); });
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

// When each wizard step starts, in s after the calibration scenario starts (data/scenarios/
// calibration.json): still 0-5 s, fingers open and hand still 6-10 s, figure eights 10-31 s, still
// with fingers open 31-37 s, fist 38-42 s. Each window holds the step's duration with a margin.
const CAL_SCHEDULE_S = { gyro_bias: 0.7, neutral_pose: 6.7, magnetometer: 10.5, fingers_open: 32.0, fingers_closed: 38.7 };

const step_status = (page) => page.getAttribute('[data-testid=cal-step]', 'data-status');

// Starts the selected step and waits for its end; returns {status, saw_progress}.
async function run_step(page, timeout_ms) {
  await page.click('[data-testid=cal-start]');
  await page.waitForSelector('[data-testid=cal-step][data-status=running]', { timeout: 5000 }).catch(() => {});
  let saw_progress = false;
  const deadline = Date.now() + timeout_ms;
  let status = await step_status(page);
  while (Date.now() < deadline && status !== 'done' && status !== 'refused') {
    const pct = num(await page.textContent('[data-testid=cal-progress-text]').catch(() => '0'));
    if (pct > 0 && pct < 100) saw_progress = true;
    await sleep(150);
    status = await step_status(page);
  }
  return { status: status === 'done' || status === 'refused' ? status : 'timeout', saw_progress };
}

async function select_step(page, id) {
  await page.click(`[data-testid=cal-steps] li[data-step="${id}"]`);
  await page.waitForSelector(`[data-testid=cal-step][data-step="${id}"]`, { timeout: 3000 });
}

async function calibration_checks(page, base, glove_port) {
  await page.goto(`${base}/#/calibration`);
  await page.waitForSelector('[data-testid=cal-step]', { timeout: 5000 });
  const info = await get(base, '/api/calibration');
  const ids = info.steps.map((st) => st.id);
  const n = (await page.$$('[data-testid=cal-steps] li')).length;
  check(n === ids.length && ids.every((id) => id in CAL_SCHEDULE_S), `calibration: the wizard lists the API's ${n} steps (${ids.join(', ')})`);

  // No glove yet: the first step is refused, the page says why and offers a retry
  await select_step(page, ids[0]);
  const first = await run_step(page, 10000);
  const reason = first.status === 'refused' ? await page.textContent('[data-testid=cal-reason]') : '';
  check(first.saw_progress, 'calibration: the progress bar moves while a step runs');
  check(first.status === 'refused' && /no glove frames/.test(reason ?? ''), `calibration: a step without glove frames is refused with the reason shown (${reason || first.status})`);
  const retry_label = await page.textContent('[data-testid=cal-start]');
  check(retry_label === 'Retry', `calibration: the refused step offers Retry (${retry_label})`);
  await page.screenshot({ path: join(ART, 'calibration_refused.png') });

  // The calibration scenario from now on: each step (the first one retried) inside its window
  const glove = start_glove_sim(glove_port, 'calibration');
  const results = {};
  try {
    for (const id of ids) {
      await select_step(page, id);
      const wait_ms = glove.t0_ms + CAL_SCHEDULE_S[id] * 1000 - Date.now();
      if (wait_ms < 0) console.log(`# step ${id} starts ${(-wait_ms / 1000).toFixed(2)} s late`);
      await sleep(Math.max(0, wait_ms));
      const duration_s = info.steps.find((st) => st.id === id).duration_s;
      const r = await run_step(page, (duration_s + 8) * 1000);
      results[id] = r.status;
      const quality = await page.textContent('[data-testid=cal-quality]');
      if (r.status === 'refused') {
        console.log(`# step ${id} refused at +${((Date.now() - glove.t0_ms) / 1000).toFixed(1)} s: ${await page.textContent('[data-testid=cal-reason]')}`);
      } else {
        console.log(`# step ${id}: ${r.status}, quality ${quality}`);
      }
      check(r.status === 'done' && quality !== '–', `calibration: step ${id} done in its pose window (quality ${quality})`);
      if (id === ids[0]) await page.screenshot({ path: join(ART, 'calibration_step1_done.png') });
    }
  } finally {
    if (glove.proc.exitCode === null) glove.proc.kill('SIGINT');
  }
  await page.waitForSelector('[data-testid=cal-save]:not([disabled])', { timeout: 3000 }).catch(() => {});
  const can_save = await page.$('[data-testid=cal-save]:not([disabled])');
  check(!!can_save, 'calibration: every step done, Save enabled');
  await page.screenshot({ path: join(ART, 'calibration_all_done.png') });
  if (can_save) {
    await can_save.click();
    await page.waitForSelector('[data-testid=toast]');
    const t = await page.textContent('[data-testid=toast]');
    check(/saved/i.test(t ?? ''), `calibration: saved (${t})`);
    await page.waitForFunction(() => /Saved to/.test(document.querySelector('[data-testid=cal-saved-to]')?.textContent ?? ''), null, { timeout: 3000 }).catch(() => {});
    const where = await page.textContent('[data-testid=cal-saved-to]');
    check(/Saved to/.test(where ?? ''), `calibration: the page says where the profile went (${where})`);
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
  const ser = await get(base, `/api/sessions/${id}/series?names=hand.tilt_forward_deg,uav.north_m&max_points=200`);
  check(Array.isArray(ser.t_s) && ser.t_s.length > 10, `review: the session has series data (${ser.t_s?.length ?? 0} rows)`);
  const track_px = await page.evaluate(() => {
    const c = document.querySelector('[data-testid=topdown]');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if ((d[i] === 0x90 && d[i + 1] === 0xca && d[i + 2] === 0xf9) || (d[i] === 0x0b && d[i + 1] === 0x4f && d[i + 2] === 0x9c)) n++;
    return n;
  });
  check(track_px > 20, `review: the top-down trajectory is drawn (${track_px} px)`);
  const detail = await get(base, `/api/sessions/${id}`);
  const world = detail.world;
  check(world?.name === 'warehouse' && world.obstacles?.length > 0 && world.gates?.length > 0,
    `review: the session detail carries its world (${world?.name}, ${world?.obstacles?.length ?? 0} obstacles, ${world?.gates?.length ?? 0} gates)`);
  const obstacle_px = await page.evaluate(() => {
    const c = document.querySelector('[data-testid=topdown]');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] === 0x8d && d[i + 1] === 0x6e && d[i + 2] === 0x63) n++;
    return n;
  });
  check(obstacle_px > 50, `review: the world's obstacles are drawn top-down (${obstacle_px} px)`);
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
    console.log('# DEV: the calibration part needs a real console and glove-sim: skipped');
    await review_checks(page, DEV_URL, null);
  } else {
    if (!existsSync(G2U)) throw new Error(`g2u binary not found at ${G2U} (pass --g2u)`);
    c = await start_console('tilts', db, tmp);
    session_id = await live_checks(page, c.base);
    await settings_checks(page, c.base);
    await page.goto('about:blank');
    await stop_console(c);
    c = await start_console(null, db, tmp);
    const info = await get(c.base, '/api/info');
    await calibration_checks(page, c.base, info.glove_port);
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
