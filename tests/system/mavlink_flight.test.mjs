// A whole flight over MAVLink with real processes: g2u serve --uav mavlink:udp://... + g2u drone-sim
// (PX4-like autopilot) + g2u glove-sim on a scripted hand timeline. Reset pose, arm (OFFBOARD),
// takeoff (AUTO.TAKEOFF -> LOITER -> OFFBOARD), fly by tilting (sign and magnitude), gripper close
// and open (DO_GRIPPER acks), haptic levels rising past each speed threshold and falling back with
// hysteresis, land; then the recorded session replays identically.
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { test } from 'node:test';
import { G2U, connectWs, sleep, startGloveSim, tempDir, waitFor, writeScript } from './lib.mjs';
import { armAndTakeoff, bodyVelocity, droneLines, startMavlinkConsole, timeline } from './mavlink_lib.mjs';

// Glove timeline (s from glove-sim start): neutral while the test arms and takes off, then the flight.
const T0 = 22;
const FLIGHT = timeline([
  [0, 0, 0, 10], [T0, 0, 0, 10],
  [T0 + 1, 15, 0, 10], [T0 + 5, 15, 0, 10],      // forward, moderate tilt
  [T0 + 6, 0, 0, 10], [T0 + 8, 0, 0, 10],
  [T0 + 9, -15, 0, 10], [T0 + 13, -15, 0, 10],   // backward
  [T0 + 14, 0, 0, 10], [T0 + 15, 0, 15, 10], [T0 + 19, 0, 15, 10],  // right
  [T0 + 20, 0, 0, 10], [T0 + 22, 0, 0, 10],
  [T0 + 22.5, 0, 0, 95], [T0 + 25, 0, 0, 95],     // fist: gripper close
  [T0 + 25.5, 0, 0, 10], [T0 + 28, 0, 0, 10],     // open: gripper open
  [T0 + 30, 35, 0, 10], [T0 + 34, 35, 0, 10],     // full tilt: past 1.5, 2.5, 3.5 m/s
  [T0 + 42, 0, 0, 10], [T0 + 46, 0, 0, 10],       // slow return: levels fall with hysteresis
]);

/** Polls /api/state into samples [{at (ms since glove start), st}] until stopped. */
function sampler(serve, t0) {
  const samples = [];
  let on = true;
  const done = (async () => {
    while (on) {
      try { samples.push({ at: (Date.now() - t0) / 1000, st: await serve.state() }); } catch { /* shutting down */ }
      await sleep(30);
    }
  })();
  return { samples, stop: async () => { on = false; await done; } };
}

const within = (samples, from, to) => samples.filter((s) => s.at >= from && s.at <= to);
const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;

test('mavlink flight: arm, takeoff, tilt, gripper, haptics, land, replay', { timeout: 180000 }, async () => {
  const dir = tempDir();
  const { serve, drone } = await startMavlinkConsole();
  const ws = await connectWs(serve.wsPort);
  let glove;
  let sessionId;
  let served;
  try {
    glove = await startGloveSim(serve.glovePort, { scenario: writeScript(dir, 'flight', FLIGHT), extra: ['--duration', '0'] });
    const t0 = Date.now();
    const ready = await armAndTakeoff(serve, drone, 2.5);
    const readyAt = (Date.now() - t0) / 1000;
    assert.ok(readyAt < T0, `flying in OFFBOARD only at ${readyAt} s, after the timeline's tilt start ${T0} s`);
    // PX4's NAV_TAKEOFF p7 is AMSL: the console sent home AMSL (34 m) + 2.5, drone-sim climbed 2.5 m.
    assert.ok(Math.abs(ready.uav.altitude_m - 2.5) < 0.3, `altitude after takeoff ${ready.uav.altitude_m}`);
    const acks = droneLines(drone);
    assert.ok(acks.includes('ack 400 accepted'), acks.join('\n'));
    assert.ok(acks.includes('ack 176 accepted'), acks.join('\n'));
    assert.ok(acks.includes('ack 22 accepted'), acks.join('\n'));

    const rec = sampler(serve, t0);
    await waitFor('the end of the timeline', () => (Date.now() - t0) / 1000 > T0 + 46, (T0 + 50) * 1000, 200);
    await rec.stop();
    const s = rec.samples;

    // Fly by tilting: the drone's body velocity follows the hand's sign and magnitude.
    const fwd = within(s, T0 + 3.5, T0 + 5).map((x) => bodyVelocity(x.st));
    const back = within(s, T0 + 11.5, T0 + 13).map((x) => bodyVelocity(x.st));
    const right = within(s, T0 + 17.5, T0 + 19).map((x) => bodyVelocity(x.st));
    const full = within(s, T0 + 32.5, T0 + 34).map((x) => bodyVelocity(x.st));
    const cmdFwd = mean(within(s, T0 + 3.5, T0 + 5).map((x) => x.st.command.forward_m_s));
    assert.ok(cmdFwd > 0.8 && cmdFwd < 2.0, `15 deg forward tilt command ${cmdFwd}`);
    assert.ok(Math.abs(mean(fwd.map((v) => v.forward)) - cmdFwd) < 0.3, `forward ${mean(fwd.map((v) => v.forward))} vs ${cmdFwd}`);
    assert.ok(Math.abs(mean(fwd.map((v) => v.right))) < 0.2);
    assert.ok(Math.abs(mean(back.map((v) => v.forward)) + cmdFwd) < 0.3, `backward ${mean(back.map((v) => v.forward))}`);
    assert.ok(Math.abs(mean(right.map((v) => v.right)) - cmdFwd) < 0.3, `right ${mean(right.map((v) => v.right))}`);
    assert.ok(Math.abs(mean(right.map((v) => v.forward))) < 0.2);
    assert.ok(mean(full.map((v) => v.forward)) > 3.6, `35 deg: ${mean(full.map((v) => v.forward))} m/s (limit 4)`);
    // Altitude held while flying horizontally.
    for (const x of within(s, T0 + 2, T0 + 40)) assert.ok(Math.abs(x.st.uav.altitude_m - 2.5) < 0.5, `altitude ${x.st.uav.altitude_m}`);

    // Gripper: the fist closed it and the open hand opened it, both acked by the autopilot.
    const lines = droneLines(drone);
    const close = lines.indexOf('gripper closed');
    const open = lines.indexOf('gripper open');
    const fist = within(s, T0 + 24, T0 + 24.1)[0]?.st;
    assert.ok(close >= 0 && open > close, `${lines.join('\n')}\nat the fist: ${JSON.stringify({ gesture: fist?.gesture, lock: fist?.hand.finger_lock, tilt: [fist?.hand.tilt_forward_deg, fist?.hand.tilt_right_deg, fist?.hand.yaw_left_deg], cmd: fist?.command })}`);
    assert.equal(lines.filter((l) => l === 'ack 211 accepted').length, 2, lines.join('\n'));
    const closedSeen = within(s, T0 + 24, T0 + 25).some((x) => x.st.uav.gripper_closed);
    const openSeen = within(s, T0 + 27, T0 + 28).every((x) => !x.st.uav.gripper_closed);
    assert.ok(closedSeen && openSeen, 'console telemetry shows the gripper closed then open');

    // Haptics: levels 1, 2, 3 in order as the speed passes 1.5 / 2.5 / 3.5 m/s, then back down.
    const thr = s[0].st.haptic.speed_thresholds_m_s;
    assert.deepEqual(thr, [1.5, 2.5, 3.5]);
    const hyst = 0.2;
    const haptic = within(s, T0 + 28, T0 + 46);
    const levels = [];
    for (const x of haptic) if (levels[levels.length - 1] !== x.st.haptic.level) levels.push(x.st.haptic.level);
    assert.deepEqual(levels, [0, 1, 2, 3, 2, 1, 0], `levels seen ${levels}`);
    for (const x of haptic) {
      const L = x.st.haptic.level;
      const v = x.st.uav.ground_speed_m_s;
      if (L > 0) assert.ok(v >= thr[L - 1] - hyst - 0.05, `level ${L} at ${v} m/s`);
      if (L < 3) assert.ok(v < thr[L] + 0.15, `level ${L} at ${v} m/s (should be higher)`);
    }
    // Hysteresis: while slowing down, a level is kept below its threshold (until threshold - 0.2).
    const slowing = within(s, T0 + 34, T0 + 46);
    const held = [1, 2, 3].filter((L) => slowing.some((x) => x.st.haptic.level === L && x.st.uav.ground_speed_m_s < thr[L - 1] - 0.05));
    assert.ok(held.length >= 2, `levels held below their threshold while slowing: ${held}`);
    // The glove played them.
    const gl = glove.lines().filter((l) => /^haptic level=/.test(l)).map((l) => Number(l.match(/level=(\d)/)[1]));
    for (const L of [1, 2, 3]) assert.ok(gl.includes(L), `glove-sim played ${gl}:\n${glove.lines().filter((l) => l.startsWith('haptic')).join('\n')}`);
    // ... and the WebSocket stream carried them as events.
    const wsLevels = ws.messages.filter((m) => m.msg.type === 'event' && m.msg.kind === 'haptic').map((m) => m.msg.level ?? m.msg.fields?.level);
    assert.ok(wsLevels.length >= 6, `haptic events on the WebSocket: ${JSON.stringify(wsLevels)}`);

    // Land: AUTO.LAND, touchdown, auto-disarm.
    const land = await serve.post('/api/uav/land');
    assert.ok(land.status < 300, land.text);
    await waitFor('landed and disarmed', async () => {
      const st = await serve.state();
      return st.uav.landed === 'on_ground' && !st.uav.armed;
    }, 15000);
    assert.ok(droneLines(drone).includes('mode AUTO.LAND'));
    assert.ok(droneLines(drone).includes('disarmed'));
  } finally {
    ws.close();
    if (glove) await glove.stop('SIGTERM');
    sessionId = (await serve.state().catch(() => ({})))?.session_id;
    served = await serve.stop('SIGTERM');
    await drone.stop('SIGTERM');
  }
  assert.equal(served.code, 0, serve.output());
  // The recorded session replays to the same commands and haptic cues.
  assert.ok(sessionId, 'a session was recorded');
  const r = spawnSync(G2U, ['replay', String(sessionId), '--db', serve.db, '--quiet'], { encoding: 'utf8' });
  assert.equal(r.status, 0, r.stdout + r.stderr);
  assert.match(r.stdout, /^identical$/m, r.stdout);
});
