// Issue-5 system tests: a session recorded from the virtual glove with the sim replays with zero
// differences (also with operator actions mid-session, and a tampered one does not); a g2u serve
// killed with SIGKILL mid-flight leaves an intact database, the session marked interrupted and its
// data up to the last second.
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { G2U, startGloveSim, startServe, tempDir, waitFor, writeScript } from './lib.mjs';

// A looping hand: neutral, forward, neutral, right, neutral, a grip; 14 s per loop.
const SCRIPT = {
  description: 'recording test: tilts and a grip, looping',
  loop: true,
  duration_s: 14,
  keyframes: [
    { t_s: 0, roll_deg: 0, pitch_deg: 0, yaw_deg: 0, fingers: { all: 10 } },
    { t_s: 4.0 }, { t_s: 4.5, pitch_deg: 20 }, { t_s: 7.0 }, { t_s: 7.5, pitch_deg: 0 },
    { t_s: 8.0, roll_deg: -15 }, { t_s: 9.5 }, { t_s: 10.0, roll_deg: 0 }, { t_s: 10.8 },
    { t_s: 11.0, fingers: { all: 80 } }, { t_s: 12.2 }, { t_s: 12.4, fingers: { all: 10 } }, { t_s: 14 },
  ],
};

function run(args) {
  return new Promise((resolve) => {
    execFile(args[0], args.slice(1), { timeout: 30000 }, (err, stdout, stderr) =>
      resolve({ code: err ? (err.code ?? 1) : 0, stdout, stderr }));
  });
}
const replay = (id, db) => run([G2U, 'replay', String(id), '--db', db, '--quiet']);
const sqlite = (db, sql) => run(['sqlite3', db, sql]);

// A recorded settings change mid-session (here: 6-axis wrist) must replay exactly too.
async function sixAxis(serve) {
  const r = await serve.put('/api/config', { wrist: { use_mag: false } });
  assert.equal(r.status, 200, r.text);
}

async function takeOff(serve) {
  assert.equal((await serve.post('/api/pose/reset')).status, 202);
  await waitFor('reference pose', async () => (await serve.state()).hand.reference_set, 2000);
  assert.equal((await serve.post('/api/uav/arm')).status, 200);
  await waitFor('armed', async () => (await serve.state()).uav.armed, 2000);
  const r = await serve.post('/api/uav/takeoff', { alt_m: 1.5 });
  assert.equal(r.status, 200, r.text);
  await waitFor('in the air', async () => (await serve.state()).uav.landed === 'in_air', 8000);
}

async function land(serve) {
  assert.equal((await serve.post('/api/uav/land')).status, 200);
  await waitFor('landed', async () => (await serve.state()).uav.landed === 'on_ground', 10000);
}

// `live` is read from the database (end_us still NULL): false once the writer committed the end,
// which it does after every record queued before it (one FIFO queue, docs/storage.md "Writing").
async function stopSession(serve, id) {
  const r = await serve.post(`/api/sessions/${id}/stop`);
  assert.equal(r.status, 200, r.text);
  await waitFor('session closed', async () => (await serve.get(`/api/sessions/${id}`)).json.live === false, 3000);
}

// The session's glove frames as committed to the database (its summary row, written with every batch).
const recordedFrames = async (serve, id) => (await serve.get(`/api/sessions/${id}`)).json.frames;

// Waits until the database holds `n` more glove frames of session `id` than now: inputs recorded
// after the operator action just taken, so its replay exercises that action.
async function recordedMore(serve, id, n, what) {
  const from = await recordedFrames(serve, id);
  await waitFor(`${n} frames recorded after ${what}`, async () => (await recordedFrames(serve, id)) >= from + n, 5000);
}

test('sessions from the virtual glove with the sim replay identically, with operator actions too; a tampered one differs', async () => {
  const dir = tempDir();
  const serve = await startServe(['--uav', 'sim']);
  let glove;
  try {
    await sixAxis(serve);
    glove = await startGloveSim(serve.glovePort, { script: writeScript(dir, 'loop', SCRIPT) });
    await waitFor('a session', async () => (await serve.state()).session_id, 3000);
    const first = (await serve.state()).session_id;
    await takeOff(serve);
    await waitFor('flying forward', async () => (await serve.state()).uav.ground_speed_m_s > 1.5, 6000);
    await waitFor('the grip', async () => (await serve.state()).uav.gripper_closed, 8000);
    await land(serve);
    await stopSession(serve, first);

    const r1 = await replay(first, serve.db);
    assert.equal(r1.code, 0, r1.stdout + r1.stderr);
    assert.match(r1.stdout, /^identical$/m, r1.stdout);
    const frames = Number(r1.stdout.match(/\((\d+) glove frames/)[1]);
    const commands = Number(r1.stdout.match(/commands: (\d+) recorded/)[1]);
    const cues = Number(r1.stdout.match(/haptic cues: (\d+) recorded/)[1]);
    assert.ok(frames > 1500, `${frames} frames replayed`);
    assert.ok(commands > 1500, `${commands} commands compared`);
    assert.ok(cues > 0, `${cues} haptic cues compared (the forward flight passes 1.5 m/s)`);
    assert.match(r1.stdout, /commands: \d+ recorded, \d+ replayed, 0 differ/);

    // Operator actions mid-session: Reset pose, hold while tilted, a config change, land.
    const started = await serve.post('/api/sessions/start');
    assert.equal(started.status, 201, started.text);
    const second = started.json.session_id;
    await takeOff(serve);
    await waitFor('moving', async () => (await serve.state()).command.motion_enabled &&
      Math.abs((await serve.state()).command.forward_m_s) + Math.abs((await serve.state()).command.right_m_s) > 0.5, 14000);
    assert.equal((await serve.post('/api/uav/hold')).status, 200);
    await waitFor('the hold zeroing the command', async () => {
      const c = (await serve.state()).command;
      return c.forward_m_s === 0 && c.right_m_s === 0;
    }, 2000);
    const put = await serve.put('/api/config', { mapping: { max_speed_m_s: 2 }, haptics: { speed_thresholds_m_s: [1, 1.5, 1.8] } });
    assert.equal(put.status, 200, put.text);
    await recordedMore(serve, second, 300, 'the config change');
    assert.equal((await serve.post('/api/pose/reset')).status, 202);
    await recordedMore(serve, second, 200, 'the Reset pose');
    await land(serve);
    await stopSession(serve, second);
    const r2 = await replay(second, serve.db);
    assert.equal(r2.code, 0, r2.stdout + r2.stderr);
    assert.match(r2.stdout, /^identical$/m);
    const ops = Number(r2.stdout.match(/(\d+) operator requests/)[1]);
    assert.ok(ops >= 5, `${ops} operator requests replayed (reset x2, takeoff, hold, config)`);

    // The comparison can fail: a copy whose recorded config says another speed limit differs.
    const copy = path.join(dir, 'tampered.db');
    const backup = await sqlite(serve.db, `.backup '${copy}'`);
    assert.equal(backup.code, 0, backup.stderr);
    const upd = await sqlite(copy, `UPDATE sessions SET config_json = json_set(config_json, '$.config.mapping.max_speed_m_s', 0.5) WHERE id = ${first}`);
    assert.equal(upd.code, 0, upd.stderr);
    const bad = await replay(first, copy);
    assert.equal(bad.code, 1, bad.stdout);
    assert.match(bad.stdout, /^DIFFERENT: /m, bad.stdout);
    assert.doesNotMatch(bad.stdout, /^identical$/m);
  } finally {
    await glove?.stop();
    const r = await serve.stop('SIGTERM');
    assert.equal(r.code, 0, serve.output());
  }
});

// Issue 10: a session is bookkeeping. Stopping one and starting another while flying keeps the
// reference pose, the altitude target and the command stream; the new session records the
// console's state at its start and replays identically from it.
test('a session boundary mid-flight changes nothing, and the new session replays from its saved start', async () => {
  const dir = tempDir();
  const serve = await startServe(['--uav', 'sim']);
  let glove;
  try {
    glove = await startGloveSim(serve.glovePort, { script: writeScript(dir, 'loop', SCRIPT) });
    await waitFor('a session', async () => (await serve.state()).session_id, 3000);
    const first = (await serve.state()).session_id;
    await takeOff(serve);
    const before = await waitFor('flying forward', async () => {
      const s = await serve.state();
      return s.uav.ground_speed_m_s > 1.0 && s.command.motion_enabled ? s : null;
    }, 8000);
    await stopSession(serve, first);
    const started = await serve.post('/api/sessions/start');
    assert.equal(started.status, 201, started.text);
    const second = started.json.session_id;
    const after = await serve.state();
    assert.equal(after.session_id, second);
    assert.equal(after.hand.reference_set, true, 'the reference pose survives the boundary');
    assert.equal(after.command.altitude_target_m, before.command.altitude_target_m, 'the altitude target too');
    assert.equal(after.uav.landed, 'in_air');
    assert.ok(after.command.motion_enabled, 'the glove still flies the drone');
    await waitFor('flying on in the new session', async () => (await serve.state()).uav.ground_speed_m_s > 1.0, 14000);
    await land(serve);
    await stopSession(serve, second);
    const r = await replay(second, serve.db);
    assert.equal(r.code, 0, r.stdout + r.stderr);
    assert.match(r.stdout, /^identical$/m, r.stdout);
    assert.match(r.stdout, /commands: \d+ recorded, \d+ replayed, 0 differ/);
    // The saved start state is what makes it exact: without it the replay differs.
    const copy = path.join(dir, 'no-start.db');
    assert.equal((await sqlite(serve.db, `.backup '${copy}'`)).code, 0);
    assert.equal((await sqlite(copy, `UPDATE sessions SET start_state = NULL WHERE id = ${second}`)).code, 0);
    const bad = await replay(second, copy);
    assert.equal(bad.code, 1, bad.stdout);
    assert.match(bad.stdout, /^DIFFERENT: /m, bad.stdout);
  } finally {
    await glove?.stop();
    const r = await serve.stop('SIGTERM');
    assert.equal(r.code, 0, serve.output());
  }
});

test('SIGKILL mid-flight: integrity ok, the session marked interrupted, its data up to the last second', async () => {
  const dir = tempDir();
  const dataDir = tempDir();
  const serve = await startServe(['--uav', 'sim'], { dataDir });
  let glove;
  let restarted;
  try {
    await sixAxis(serve);
    glove = await startGloveSim(serve.glovePort, { script: writeScript(dir, 'loop', SCRIPT) });
    await waitFor('a session', async () => (await serve.state()).session_id, 3000);
    const id = (await serve.state()).session_id;
    await takeOff(serve);
    await waitFor('flying forward', async () => (await serve.state()).uav.ground_speed_m_s > 1.5, 6000);
    // the flight committed: the summary row (written with every batch) has seen the speed
    await waitFor('the flight in the database', async () => (await serve.get(`/api/sessions/${id}`)).json.max_speed_m_s > 1.5, 3000);
    const before = (await serve.get(`/api/sessions/${id}`)).json;
    assert.equal(before.live, true);
    serve.proc.kill('SIGKILL');
    const killedUnixMs = Date.now();
    const { signal } = await serve.exited;
    assert.equal(signal, 'SIGKILL');
    await glove.stop();
    glove = null;

    const check = await sqlite(serve.db, 'PRAGMA integrity_check');
    assert.equal(check.code, 0, check.stderr);
    assert.equal(check.stdout.trim(), 'ok');

    restarted = await startServe(['--uav', 'sim'], { dataDir });
    const list = (await restarted.get('/api/sessions')).json;
    const s = list.find((x) => x.id === id);
    assert.ok(s, JSON.stringify(list));
    assert.equal(s.interrupted, true, JSON.stringify(s));
    assert.equal(s.live, false);
    assert.equal(typeof s.ended_ms, 'number');
    const expected_s = (killedUnixMs - s.started_ms) / 1000;
    assert.ok(s.duration_s >= expected_s - 1.0 && s.duration_s <= expected_s + 0.5,
      `recorded ${s.duration_s.toFixed(2)} s of a session killed after ${expected_s.toFixed(2)} s`);
    assert.ok(s.max_speed_m_s > 1.5, `max speed ${s.max_speed_m_s}`);
    const series = await restarted.get(`/api/sessions/${id}/series?names=uav.ground_speed_m_s,hand.tilt_forward_deg,cmd.forward_m_s&max_points=100000`);
    assert.equal(series.status, 200, series.text.slice(0, 300));
    const t = series.json.t_s;
    assert.ok(t.at(-1) >= expected_s - 1.0, `series end at ${t.at(-1).toFixed(2)} s of ${expected_s.toFixed(2)} s`);
    const lastSpeed = series.json.series['uav.ground_speed_m_s'].filter((v) => v !== null).at(-1);
    assert.ok(lastSpeed > 1.0, `the last recorded speed ${lastSpeed} is from the flight`);
    assert.equal(restarted.proc.exitCode, null, 'the console runs on the reopened database');
  } finally {
    await glove?.stop();
    if (restarted) assert.equal((await restarted.stop('SIGTERM')).code, 0, restarted.output());
    else await serve.stop('SIGKILL');
  }
});
