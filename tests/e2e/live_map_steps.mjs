// The live map (issue 15) in Chromium: it follows the UAV, in the simulator (with the warehouse
// world, its bounds and the distance to them) and over MAVLink (g2u drone-sim: home and the trail,
// no world). The map canvas carries what it drew last in data attributes (data-uav "n,e",
// data-trail, data-world), which the checks compare with the console's own /api/state.
import { spawn } from 'node:child_process';
import { createSocket } from 'node:dgram';
import { join } from 'node:path';
import { ART, G2U, check, free_port, get, report, sleep, wait_until } from './e2e_lib.mjs';

const post = async (base, path, body) =>
  fetch(base + path, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: body ? JSON.stringify(body) : '' });

const map_state = (page) => page.evaluate(() => {
  const c = document.querySelector('[data-testid=live-map]');
  const [n, e] = (c?.dataset.uav ?? '').split(',').map(Number);
  const [gn, ge] = (c?.dataset.gps ?? '').split(',').map(Number);
  return { n, e, gn, ge, gps: c?.dataset.gps ?? '', trail: Number(c?.dataset.trail ?? 0), world: c?.dataset.world ?? null,
    caption: document.querySelector('[data-testid=live-map-bounds]')?.textContent ?? '' };
});

/** Samples the map and the console together: the map's UAV within `tol_m` of the console's, and
 * the UAV moved at least `min_move_m` over the samples. */
async function follows(page, base, what, tol_m = 1.5, min_move_m = 1.0) {
  const samples = [];
  for (let k = 0; k < 6; k++) {
    const s = await get(base, '/api/state');
    const m = await map_state(page);
    samples.push({ map: m, uav: s.uav.pos_ned_m });
    await sleep(500);
  }
  const off = Math.max(...samples.map((x) => Math.hypot(x.map.n - x.uav[0], x.map.e - x.uav[1])));
  const a = samples[0].map, b = samples[samples.length - 1].map;
  const moved = Math.hypot(b.n - a.n, b.e - a.e);
  check(Number.isFinite(off) && off <= tol_m && moved >= min_move_m && b.trail > a.trail,
    `${what}: the map follows the UAV (within ${off.toFixed(2)} m of /api/state, moved ${moved.toFixed(1)} m, trail ${a.trail} -> ${b.trail} points)`);
}

/** Flies the UAV with its own console (`serve` arguments), the virtual glove's tilts and, over
 * MAVLink, g2u drone-sim; checks the map in a page of its own. */
async function map_flight(browser, what, serve_args, with_drone, checks) {
  const port = await free_port();
  const mav = await new Promise((res) => { const u = createSocket('udp4'); u.bind(0, '127.0.0.1', () => { const p = u.address().port; u.close(() => res(p)); }); });
  const procs = [];
  const run = (args) => { const p = spawn(G2U, args, { stdio: ['ignore', 'pipe', 'pipe'] }); let log = ''; p.stdout.on('data', (d) => (log += d)); p.stderr.on('data', (d) => (log += d)); procs.push({ p, log: () => log }); return p; };
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = [];
  page.on('console', (m) => {
    // the page asks GET /api/world once: 404 no_world without the simulator is the documented answer
    if (m.type() === 'error' && !(/status of 404/.test(m.text()) && /\/api\/world/.test(m.location()?.url ?? ''))) errors.push(m.text());
  });
  page.on('pageerror', (e) => errors.push(`uncaught ${e.message}`));
  try {
    run(['serve', '--http', `127.0.0.1:${port}`, '--glove', 'udp://127.0.0.1:0', '--no-record', '--sim-glove', 'tilts',
      ...serve_args(mav)]);
    if (with_drone) run(['drone-sim', '--mavlink', `udpout://127.0.0.1:${mav}`]);
    const base = `http://127.0.0.1:${port}`;
    const linked = await wait_until(async () => (await get(base, '/api/state')).uav.link_ok, 15000, 200);
    check(!!linked, `${what}: the console hears the vehicle`);
    await page.goto(`${base}/#/live`);
    await page.waitForSelector('[data-testid=live-map]', { timeout: 5000 });
    if (with_drone) await sleep(1500); // drone-sim hears the console's heartbeat (it refuses to arm without a GCS)
    await post(base, '/api/pose/reset');
    const arm = await post(base, '/api/uav/arm');
    await wait_until(async () => (await get(base, '/api/state')).uav.armed, 5000);
    const takeoff = await post(base, '/api/uav/takeoff', { alt_m: 2 });
    const flying = await wait_until(async () => (await get(base, '/api/state')).uav.flight_phase === 'flying', 20000, 200);
    check(!!flying, `${what}: arm ${arm.status}, takeoff ${takeoff.status}, flying`);
    const moving = await wait_until(async () => Math.hypot(...(await get(base, '/api/state')).uav.vel_ned_m_s.slice(0, 2)) > 0.5, 20000);
    check(!!moving, `${what}: the tilts glove moves the UAV`);
    await follows(page, base, what);
    await checks(page, base);
    await page.locator('[data-testid=live-map-panel]').screenshot({ path: join(ART, `live_map_${with_drone ? 'mavlink' : 'sim'}.png`) });
    check(errors.length === 0, `${what}: no browser console error${errors.length ? `: ${errors.join('; ')}` : ''}`);
  } catch (e) {
    report.failures.push(`${what}: ${e.message}`);
    for (const x of procs) console.log(`# log:\n${x.log()}`);
  } finally {
    await page.close();
    for (const x of procs) x.p.kill('SIGINT');
    await sleep(500);
    for (const x of procs) if (x.p.exitCode === null) x.p.kill('SIGKILL');
  }
}

/** The simulator with the warehouse world: the world drawn, the distance to its bounds said. */
export const live_map_checks = (browser) =>
  map_flight(browser, 'live map (simulator)', () => ['--uav', 'sim', '--world', 'warehouse'], false, async (page, base) => {
    // the tilts glove backs the UAV into the warehouse's south side (2 m behind the start): the
    // bounds alarm reaches the page's banner
    const alarm = await wait_until(async () => (await get(base, '/api/state')).alarms.find((a) => a.code === 'bounds'), 30000, 100);
    const banner = alarm
      ? await wait_until(() => page.evaluate(() => document.getElementById('alarm-banner')?.textContent ?? '').then((t) => /BOUNDS: the UAV is/.test(t) && t), 3000)
      : null;
    check(!!alarm && !!banner, `live map: the bounds alarm shows in the page's banner (${alarm?.message ?? 'not raised'}; "${banner || ''}")`);
    const m = await map_state(page);
    check(m.world === 'warehouse', `live map: draws the simulator's world (${m.world})`);
    check(m.gps === '', 'live map (simulator): no GPS position (the simulator reports none)');
    check(/^(\d+\.\d m to the (north|south|east|west|ceiling) bound|AT the \w+ bound|OUTSIDE the bounds: .*)$/.test(m.caption),
      `live map: says the distance to the world's bounds (${m.caption})`);
  });

/** MAVLink with g2u drone-sim: no world; home and the trail. */
export const live_map_mavlink_checks = (browser) =>
  map_flight(browser, 'live map (MAVLink, drone-sim)', (mav) => ['--uav', `mavlink:udp://127.0.0.1:${mav}`], true, async (page) => {
    const m = await map_state(page);
    // drone-sim reports a GPS position and home: the map draws it where the local position is
    const gap = Math.hypot(m.gn - m.n, m.ge - m.e);
    check(m.gps !== '' && gap < 2, `live map (MAVLink): draws the GPS position from home (${m.gps || 'none'}, ${gap.toFixed(2)} m from the local position)`);
    check(m.world === '' && m.caption === 'no geofence (the vehicle keeps its own)',
      `live map (MAVLink): no world, and it says the vehicle keeps its own fence (${m.world}, ${m.caption})`);
  });
