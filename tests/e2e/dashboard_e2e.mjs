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
// takeoff's progress shows beside the buttons. Alarms: sound enabled by a click, the glove's silence
// spoken once per alarm with a tone, the title and favicon showing the alarm state. Tablet: every
// page at 1024x768 and 768x1024, normal and high contrast, without sideways scrolling.
// Screenshots of every page go to $G2U_ARTIFACTS (default <repo>/build/test-artifacts).
// Exit 0 pass, 1 fail, 77 skip (chromium absent). The steps are in live_steps.mjs and
// calibration_review_steps.mjs, alarm_sound_steps.mjs and tablet_steps.mjs, the shared helpers in e2e_lib.mjs.
// Usage: node dashboard_e2e.mjs --g2u PATH/TO/g2u
// Dev only: G2U_E2E_BASE_URL=http://127.0.0.1:18080 runs the page checks against an already running
// console (e.g. tests/e2e/dev/mock_console.mjs) instead of starting g2u; G2U_E2E_WEB_ROOT=DIR serves
// a fresh `vite build` instead of the embedded copy. ctest sets neither. Start a fresh mock for each
// dev run (its autopilot refuses only the first Arm); MOCK_OLD_CONSOLE=1 on the mock plays a console
// without checklist, flight phase and autopilot messages (those checks are then skipped).
import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { alarm_sound_checks } from './alarm_sound_steps.mjs';
import { calibration_checks, review_checks } from './calibration_review_steps.mjs';
import { ART, DEV_URL, G2U, check, get, report, start_console, stop_console, watch_console } from './e2e_lib.mjs';
import { live_checks, settings_checks } from './live_steps.mjs';
import { tablet_checks } from './tablet_steps.mjs';
import { live_map_checks, live_map_mavlink_checks } from './live_map_steps.mjs';

const CHROMIUM = process.env.G2U_CHROMIUM || '/usr/bin/chromium';
if (!existsSync(CHROMIUM)) {
  console.log(`SKIP: chromium not installed (${CHROMIUM} absent; scripts/setup with G2U_SETUP_BROWSER=1 installs Debian's)`);
  process.exit(77);
}
const { chromium } = await import('playwright-core');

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
    await tablet_checks(page, DEV_URL, null);
    console.log('# DEV: the calibration part needs a real console and glove-sim: skipped');
    await review_checks(page, DEV_URL, null);
  } else {
    if (!existsSync(G2U)) throw new Error(`g2u binary not found at ${G2U} (pass --g2u)`);
    c = await start_console('tilts', db, tmp);
    session_id = await live_checks(page, c.base);
    await settings_checks(page, c.base);
    await tablet_checks(page, c.base, session_id);
    await page.goto('about:blank');
    await stop_console(c);
    c = await start_console(null, db, tmp);
    const info = await get(c.base, '/api/info');
    await calibration_checks(page, c.base, info.glove_port);
    await alarm_sound_checks(page, c.base, info.glove_port);
    await review_checks(page, c.base, session_id);
    await live_map_checks(browser);
    await live_map_mavlink_checks(browser);
  }
} catch (e) {
  report.failures.push(`exception: ${e.message}`);
  console.log(`FAIL ${e.stack}`);
  await page.screenshot({ path: join(ART, 'failure.png') }).catch(() => {});
  if (c) console.log(`# g2u log:\n${c.log()}`);
} finally {
  await browser.close();
  await stop_console(c);
  rmSync(tmp, { recursive: true, force: true });
}
const errors = report.console_errors;
check(errors.length === 0, `no browser console error${errors.length ? `:\n  ${errors.join('\n  ')}` : ''}`);
console.log(`# screenshots in ${ART}`);
console.log(`${report.passed} passed, ${report.failures.length} failed`);
process.exit(report.failures.length ? 1 : 0);
