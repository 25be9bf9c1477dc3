// Shared by the dashboard's browser end-to-end test (dashboard_e2e.mjs) and its steps: where
// things are, the pass/fail record, and the processes (g2u serve, g2u glove-sim) it drives.
import { spawn } from 'node:child_process';
import { mkdirSync } from 'node:fs';
import { createServer } from 'node:net';
import { join, resolve } from 'node:path';

const arg = (name, def) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : def; };
export const REPO = resolve(new URL('../..', import.meta.url).pathname);
export const G2U = arg('--g2u', process.env.G2U_BINARY || join(REPO, 'build/g2u'));
export const ART = process.env.G2U_ARTIFACTS || join(REPO, 'build/test-artifacts');
export const DEV_URL = process.env.G2U_E2E_BASE_URL || '';
export const DEV_WEB_ROOT = process.env.G2U_E2E_WEB_ROOT || ''; // dev only: serve a fresh vite build (--web-root)
mkdirSync(ART, { recursive: true });

/** What passed and failed, the browser's console errors, and how many 4xx answers the test provokes
 * on purpose (a rejected config, a refused arm: chromium logs each as a console error). */
export const report = { passed: 0, failures: [], console_errors: [], expected_http_errors: 0 };
export const check = (ok, what) => {
  if (ok) { report.passed++; console.log(`ok   ${what}`); } else { report.failures.push(what); console.log(`FAIL ${what}`); }
};
export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** Polls predicate() until it returns something truthy (returned) or timeout_ms passes (null). */
export async function wait_until(predicate, timeout_ms, every_ms = 50) {
  const deadline = Date.now() + timeout_ms;
  for (;;) {
    const v = await predicate().catch(() => null);
    if (v) return v;
    if (Date.now() >= deadline) return null;
    await sleep(every_ms);
  }
}

export async function free_port() {
  return new Promise((res, rej) => {
    const s = createServer();
    s.once('error', rej);
    s.listen(0, '127.0.0.1', () => { const p = s.address().port; s.close(() => res(p)); });
  });
}

// scenario: the built-in virtual glove's scenario, or null for none (glove frames from outside).
export async function start_console(scenario, db, data_dir) {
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
export function start_glove_sim(glove_port, scenario) {
  const args = ['glove-sim', '--to', `127.0.0.1:${glove_port}`, '--scenario', scenario];
  console.log(`# starting ${G2U} ${args.join(' ')}`);
  const proc = spawn(G2U, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  let log = '';
  proc.stdout.on('data', (d) => (log += d));
  proc.stderr.on('data', (d) => (log += d));
  return { proc, t0_ms: Date.now(), log: () => log };
}

export async function stop_console(c) {
  if (!c?.proc || c.proc.exitCode !== null) return;
  c.proc.kill('SIGINT');
  for (let i = 0; i < 50 && c.proc.exitCode === null; i++) await sleep(100);
  if (c.proc.exitCode === null) { console.log('# g2u did not stop on SIGINT within 5 s: killing'); c.proc.kill('SIGKILL'); }
}

export const get = async (base, path) => (await fetch(base + path)).json();

export function watch_console(page, label) {
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    // chromium logs every 4xx response as a console error: only the one the test provokes is allowed
    if (report.expected_http_errors > 0 && /Failed to load resource: the server responded with a status of 4(00|09|22)/.test(m.text())) { report.expected_http_errors--; return; }
    report.console_errors.push(`${label}: ${m.text()}`);
  });
  page.on('pageerror', (e) => report.console_errors.push(`${label}: uncaught ${e.message}`));
}

export const num = (t) => Number(String(t).replace(/[^0-9+\-.]/g, ''));
