// The geofence in simulation (issue 15): g2u serve --uav sim in a small world and a separate
// g2u glove-sim flying the UAV north out of it. The console must warn before the side (alarm
// `bounds`, haptic level 5 on the glove), say when the UAV is beyond it, pass the simulator's
// collision on as an alarm, record all of it in the session, and clear the alarm once the UAV is
// back inside. GET /api/world gives the world the live map draws; without the simulator it is 404.
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { writeFileSync } from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { G2U, connectWs, startGloveSim, startServe, tempDir, waitFor, writeScript } from './lib.mjs';
import { freeUdpPort } from './mavlink_lib.mjs';

const replay = (id, db) => new Promise((resolve) => {
  execFile(G2U, ['replay', String(id), '--db', db, '--quiet'], { timeout: 30000 }, (err, stdout, stderr) =>
    resolve({ code: err ? (err.code ?? 1) : 0, stdout, stderr }));
});

// North bound at 6 m: at 4 m/s (pitch 30, linear mapping) the UAV is within the 1.5 m margin about
// a second after it starts and on the bound a moment later.
const WORLD = {
  version: 1,
  name: 'fence-test',
  bounds: { north_m: [-20, 6], east_m: [-20, 20], ceiling_m: 12 },
  start: { north_m: 0, east_m: 0, heading_deg: 0 },
};

const SCRIPT = {
  description: 'geofence test: hover, pitch forward until past the north bound, then back up',
  duration_s: 60,
  interpolation: 'linear',
  keyframes: [
    { t_s: 0, roll_deg: 0, pitch_deg: 0, yaw_deg: 0, fingers: { all: 10 } },
    { t_s: 7.0 }, { t_s: 7.3, pitch_deg: 30 }, { t_s: 10.5 },
    { t_s: 10.8, pitch_deg: -30 }, { t_s: 14.5 },
    { t_s: 14.8, pitch_deg: 0 }, { t_s: 60 },
  ],
};

test('the world bounds in simulation: bounds alarm, haptic level 5, collision alarm, recorded; /api/world', async () => {
  const dir = tempDir();
  const worldFile = path.join(dir, 'fence-test.json');
  writeFileSync(worldFile, JSON.stringify(WORLD));
  const serve = await startServe(['--uav', 'sim', '--world', worldFile]);
  let glove;
  let ws;
  try {
    const world = await serve.get('/api/world');
    assert.equal(world.status, 200, world.text);
    assert.equal(world.json.name, 'fence-test');
    assert.deepEqual(world.json.bounds_ned_m.max.slice(0, 2), [6, 20]);

    assert.equal((await serve.put('/api/config', { mapping: { forward: { expo: 0 } } })).status, 200);
    ws = await connectWs(serve.wsPort);
    glove = await startGloveSim(serve.glovePort, { script: writeScript(dir, 'fence', SCRIPT) });
    const events = (kind) => ws.messages.filter((m) => m.msg.type === 'event' && m.msg.kind === kind).map((m) => m.msg);
    const states = () => ws.messages.filter((m) => m.msg.type === 'state').map((m) => m.msg);

    await waitFor('glove frames', async () => (await serve.state()).glove.frames > 20, 3000);
    await waitFor('a session', async () => (await serve.state()).session_id, 3000);
    const id = (await serve.state()).session_id;
    assert.equal((await serve.post('/api/pose/reset')).status, 202);
    await waitFor('reference pose', async () => (await serve.state()).hand.reference_set, 2000);
    assert.equal((await serve.post('/api/uav/arm')).status, 200);
    assert.equal((await serve.post('/api/uav/takeoff', { alt_m: 1.5 })).status, 200);
    await waitFor('in the air', async () => (await serve.state()).uav.landed === 'in_air', 6000);

    const hover = await serve.state();
    assert.equal(hover.bounds.state, 'inside', JSON.stringify(hover.bounds));
    assert.equal(hover.bounds.margin_m, 1.5);
    assert.deepEqual(hover.bounds.max_ned_m, [6, 20, 0]);
    assert.ok(hover.alarms.every((a) => a.code !== 'bounds'), JSON.stringify(hover.alarms));

    // Flying north: first "near" (within 1.5 m of the north side), then on it.
    const near = await waitFor('the bounds alarm (near)', async () =>
      events('alarm').find((e) => e.code === 'bounds' && e.active && /from the north bound/.test(e.message)), 8000);
    assert.match(near.message, /the UAV is \d+\.\d m from the north bound of the world/);
    await waitFor('haptic level 5', async () => events('haptic').some((e) => e.level === 5), 2000);
    const nearState = await waitFor('a snapshot near the north bound', async () =>
      states().find((s) => s.bounds?.state === 'near' && s.haptic.level === 5), 3000);
    assert.ok(nearState && nearState.bounds.side === 'north' && nearState.bounds.distance_m < 1.5, JSON.stringify(nearState?.bounds));
    assert.equal(nearState.haptic.level, 5);

    // The simulator stops the UAV on its fence: "at the north bound" (beyond it: "outside the world").
    await waitFor('at the north bound', async () =>
      events('alarm').some((e) => e.code === 'bounds' && e.active && /at the north bound of the world/.test(e.message)), 6000);
    await waitFor('the simulator\'s collision as an alarm', async () =>
      events('alarm').some((e) => e.code === 'collision' && e.active && /collision with bounds/.test(e.message)), 6000);

    // Backing up: inside the margin again, the bounds alarm clears and the cue goes back to speed levels.
    await waitFor('the bounds alarm cleared', async () =>
      events('alarm').some((e) => e.code === 'bounds' && !e.active), 10000);
    const back = await serve.state();
    assert.equal(back.bounds.state, 'inside', JSON.stringify(back.bounds));
    assert.notEqual(back.haptic.level, 5);

    // Recorded: the alarms are in the session's events.
    const stop = await serve.post(`/api/sessions/${id}/stop`);
    assert.equal(stop.status, 200, stop.text);
    await waitFor('session closed', async () => (await serve.get(`/api/sessions/${id}`)).json.live === false, 3000);
    const detail = (await serve.get(`/api/sessions/${id}`)).json;
    const recorded = detail.events.filter((e) => e.kind === 'alarm');
    assert.ok(recorded.some((e) => e.code === 'bounds' && e.active), JSON.stringify(recorded));
    assert.ok(recorded.some((e) => e.code === 'bounds' && !e.active), JSON.stringify(recorded));
    assert.ok(recorded.some((e) => e.code === 'collision'), JSON.stringify(recorded));
    assert.ok(detail.events.some((e) => e.kind === 'haptic' && e.level === 5));
    assert.deepEqual(detail.config.geofence.max_ned_m, [6, 20, 0]);
    // The replay gives the same cues, the geofence's included: the snapshot carried the fence.
    const r = await replay(id, serve.db);
    assert.equal(r.code, 0, r.stdout + r.stderr);
    assert.match(r.stdout, /^identical$/m, r.stdout);
  } finally {
    ws?.close();
    await glove?.stop();
    await serve.stop();
  }
});

test('GET /api/world without the simulator: 404 no_world, and no bounds in the snapshot', async () => {
  const serve = await startServe(['--uav', `mavlink:udp://127.0.0.1:${await freeUdpPort()}`, '--no-record']);
  try {
    const r = await serve.get('/api/world');
    assert.equal(r.status, 404, r.text);
    assert.equal(r.json.error.code, 'no_world');
    const s = await serve.state();
    assert.equal(s.bounds, null);
  } finally {
    await serve.stop();
  }
});
