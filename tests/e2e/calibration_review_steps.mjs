// The dashboard's calibration wizard and session review, driven in the browser (dashboard_e2e.mjs).
import { join } from 'node:path';
import { ART, check, get, num, sleep, start_glove_sim } from './e2e_lib.mjs';

// The pose each wizard step needs, as the console sees the hand (/api/state), in the order the
// calibration scenario (data/scenarios/calibration.json) holds them: still 0-5 s, fingers open and
// hand still 6-10 s, figure eights 10-31 s, still with fingers open 31-37 s, fist 38-42 s. A step
// starts once its pose has held for STABLE_MS; each window holds the step's duration with a margin.
const fingers_of = (s) => Object.values(s.hand.fingers ?? {}).filter((f) => f.present);
const turning_deg_s = (s) => Math.hypot(...s.hand.rate_deg_s);
const still = (s) => !s.glove.stale && s.glove.frames > 0 && s.hand.quasi_static && turning_deg_s(s) < 5;
// Before calibration a finger held at 10 deg reads 8-12 deg and an open one -3..2 deg.
const open = (s) => fingers_of(s).length > 0 && fingers_of(s).every((f) => Math.abs(f.flex_deg) < 4);
const CAL_POSE = {
  gyro_bias: { what: 'the hand still', ready: still },
  neutral_pose: { what: 'the hand still, fingers open', ready: (s) => still(s) && open(s) },
  magnetometer: { what: 'the hand turning', ready: (s) => !s.glove.stale && turning_deg_s(s) > 15 },
  fingers_open: { what: 'the hand still again, fingers open', ready: (s) => still(s) && open(s) },
  fingers_closed: { what: 'a fist', ready: (s) => fingers_of(s).length > 0 && fingers_of(s).every((f) => f.flex_deg > 60) },
};
const STABLE_MS = 300;

// Waits (at most timeout_ms) until pose.ready has held on every poll for STABLE_MS; the last state
// seen, and whether it held.
async function wait_pose(base, pose, timeout_ms) {
  const deadline = Date.now() + timeout_ms;
  let since = null;
  let st = null;
  while (Date.now() < deadline) {
    st = await get(base, '/api/state');
    since = pose.ready(st) ? since ?? Date.now() : null;
    if (since !== null && Date.now() - since >= STABLE_MS) return { held: true, st };
    await sleep(50);
  }
  return { held: false, st };
}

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

export async function calibration_checks(page, base, glove_port) {
  await page.goto(`${base}/#/calibration`);
  await page.waitForSelector('[data-testid=cal-step]', { timeout: 5000 });
  const info = await get(base, '/api/calibration');
  const ids = info.steps.map((st) => st.id);
  const n = (await page.$$('[data-testid=cal-steps] li')).length;
  check(n === ids.length && ids.every((id) => id in CAL_POSE), `calibration: the wizard lists the API's ${n} steps (${ids.join(', ')})`);

  // No glove yet: the first step is refused, the page says why and offers a retry
  await select_step(page, ids[0]);
  const first = await run_step(page, 10000);
  const reason = first.status === 'refused' ? await page.textContent('[data-testid=cal-reason]') : '';
  check(first.saw_progress, 'calibration: the progress bar moves while a step runs');
  check(first.status === 'refused' && /no glove frames/.test(reason ?? ''), `calibration: a step without glove frames is refused with the reason shown (${reason || first.status})`);
  const retry_label = await page.textContent('[data-testid=cal-start]');
  check(retry_label === 'Retry', `calibration: the refused step offers Retry (${retry_label})`);
  await page.screenshot({ path: join(ART, 'calibration_refused.png') });

  // The calibration scenario from now on: each step (the first one retried) once its pose holds
  const glove = start_glove_sim(glove_port, 'calibration');
  const results = {};
  try {
    for (const id of ids) {
      await select_step(page, id);
      const pose = await wait_pose(base, CAL_POSE[id], 15000);
      const at_s = ((Date.now() - glove.t0_ms) / 1000).toFixed(1);
      const hand = `turning ${turning_deg_s(pose.st).toFixed(1)} deg/s, quasi_static ${pose.st.hand.quasi_static}, ` +
        `flex ${fingers_of(pose.st).map((f) => f.flex_deg.toFixed(1)).join('/')}`;
      check(pose.held, `calibration: the scenario holds ${CAL_POSE[id].what} for step ${id} (+${at_s} s: ${hand})`);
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

export async function review_checks(page, base, session_id) {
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
  // every series is drawn as one line at its own samples: no null between its first and last one
  // (the plots' data-line-breaks, per series label), the UAV velocity included
  const breaks = await page.evaluate(() =>
    [...document.querySelectorAll('[data-testid=review-plot]')].map((p) => ({
      title: p.querySelector('.u-title')?.textContent ?? '',
      breaks: JSON.parse(p.getAttribute('data-line-breaks') ?? 'null'),
    })));
  const broken = breaks.flatMap((p) => (p.breaks ? Object.entries(p.breaks).filter(([, n]) => n > 0).map(([l, n]) => `${p.title}: ${l} ${n}`) : [`${p.title}: no data-line-breaks`]));
  const velocity_drawn = breaks.filter((p) => p.breaks && 'UAV fwd m/s' in p.breaks).length;
  const down = (await get(base, `/api/sessions/${id}/series?names=hand.tilt_forward_deg,uav.vn_m_s&max_points=1600`)).downsampled;
  check(broken.length === 0 && velocity_drawn >= 2,
    `review: every plotted series is one continuous line, UAV velocity in ${velocity_drawn} plots (downsampled ${down})${broken.length ? `: breaks in ${broken.join('; ')}` : ''}`);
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
