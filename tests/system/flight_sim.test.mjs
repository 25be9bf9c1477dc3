// The issue-4 flight with the built-in simulator: g2u serve --uav sim and a separate g2u glove-sim
// playing a scripted hand. Reset pose, arm, takeoff, fly by tilting (sign and magnitude), haptic
// levels with hysteresis, gripper by gesture, glove silence -> zero velocity, land.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { connectWs, sleep, startGloveSim, startServe, tempDir, waitFor, writeScript } from './lib.mjs';

// Glove time (s since glove-sim start) of each phase. Hold windows are sampled late in each hold,
// when the drone (velocity time constant 0.4 s) has settled.
const P = {
  fwdSmall: [7.8, 8.5], // pitch 12: 4 * (12-5)/25 = 1.1 m/s, under the first threshold
  fwdFull: [10.3, 11.0], // pitch 30: 4 m/s, every level reached
  heldAt3: [12.6, 13.4], // pitch 25 after 30: 3.2 m/s, level 3 held (leaves below 3.5 - 0.6)
  fellTo0: [15.0, 15.5], // pitch 0
  rose2: [17.1, 17.9], // pitch 25 again from rest: 3.2 m/s is level 2 on the way up
  right: [19.6, 20.3], // roll 25
  yawLeft: [21.4, 22.5], // yaw 40 (counter-clockwise)
  killAt: 27.6, // pitch 20, moving forward, when the glove goes silent
};

const SCRIPT = {
  description: 'system test flight: tilts, haptic thresholds, yaw, grip, then a forward tilt',
  duration_s: 60,
  interpolation: 'linear',
  keyframes: [
    { t_s: 0, roll_deg: 0, pitch_deg: 0, yaw_deg: 0, fingers: { all: 10 } },
    { t_s: 6.0 }, { t_s: 6.5, pitch_deg: 12 }, { t_s: 8.5 },
    { t_s: 9.0, pitch_deg: 30 }, { t_s: 11.0 },
    { t_s: 11.4, pitch_deg: 25 }, { t_s: 13.4 },
    { t_s: 13.8, pitch_deg: 0 }, { t_s: 15.5 },
    { t_s: 15.9, pitch_deg: 25 }, { t_s: 17.9 },
    { t_s: 18.3, pitch_deg: 0, roll_deg: 25 }, { t_s: 20.3 },
    { t_s: 20.7, roll_deg: 0, yaw_deg: 40 }, { t_s: 22.5 },
    { t_s: 22.9, yaw_deg: 0 }, { t_s: 23.7 },
    { t_s: 23.9, fingers: { all: 80 } }, { t_s: 25.1 }, // grip held 1.2 s > 600 ms
    { t_s: 25.3, fingers: { all: 10 } }, { t_s: 26.0 }, // open held > 300 ms
    { t_s: 26.4, pitch_deg: 20 }, { t_s: 60 },
  ],
};

const bodyVel = (s) => {
  const [vn, ve] = s.uav.vel_ned_m_s;
  const y = (s.uav.yaw_deg * Math.PI) / 180;
  return { forward: vn * Math.cos(y) + ve * Math.sin(y), right: -vn * Math.sin(y) + ve * Math.cos(y) };
};
const mean = (xs) => xs.reduce((a, b) => a + b, 0) / xs.length;

test('flight with --uav sim: tilt sign and magnitude, haptic hysteresis, gripper, glove silence, land', async () => {
  const dir = tempDir();
  const serve = await startServe(['--uav', 'sim', '--no-record']);
  let glove;
  let ws;
  try {
    // Linear forward axis (expo 0) so a tilt gives a predictable speed; wider haptic hysteresis
    // (0.6 m/s) so a hold between two thresholds shows it clearly. Default 9-axis wrist.
    const cfg = await serve.put('/api/config', {
      mapping: { forward: { expo: 0 } }, haptics: { hysteresis_m_s: 0.6 } });
    assert.equal(cfg.status, 200, cfg.text);
    ws = await connectWs(serve.wsPort);
    glove = await startGloveSim(serve.glovePort, { script: writeScript(dir, 'flight', SCRIPT) });
    const t0 = Date.now();
    const gt = () => (Date.now() - t0) / 1000;
    const snaps = () => ws.messages.filter((m) => m.msg.type === 'state').map((m) => ({ g: (m.at - t0) / 1000, s: m.msg }));
    const window = ([a, b]) => snaps().filter((x) => x.g >= a && x.g <= b).map((x) => x.s);
    const events = (kind) => ws.messages.filter((m) => m.msg.type === 'event' && m.msg.kind === kind).map((m) => m.msg);
    const until = async (t) => { const d = t * 1000 - (Date.now() - t0); if (d > 0) await sleep(d); };

    await waitFor('glove frames', async () => (await serve.state()).glove.frames > 20, 3000);
    assert.equal((await serve.post('/api/pose/reset')).status, 202);
    await waitFor('reference pose', async () => (await serve.state()).hand.reference_set, 2000);
    assert.equal((await serve.post('/api/uav/arm')).status, 200);
    await waitFor('armed', async () => (await serve.state()).uav.armed, 2000);
    const takeoff = await serve.post('/api/uav/takeoff', { alt_m: 1.5 });
    assert.equal(takeoff.status, 200, takeoff.text);
    await waitFor('in the air', async () => (await serve.state()).uav.landed === 'in_air', 6000);
    assert.ok(gt() < 6.3, `takeoff took until glove t=${gt().toFixed(1)} s, after the script's first tilt`);
    const hover = await serve.state();
    assert.equal(hover.command.motion_enabled, true, JSON.stringify(hover.command));
    assert.ok(Math.abs(hover.command.forward_m_s) < 0.05 && hover.uav.ground_speed_m_s < 0.3, 'neutral hand: hover');

    // Forward tilt -> +forward body velocity; more tilt -> faster.
    await until(P.fwdFull[1] + 0.1);
    const small = window(P.fwdSmall);
    const full = window(P.fwdFull);
    const vSmall = mean(small.map((s) => bodyVel(s).forward));
    const vFull = mean(full.map((s) => bodyVel(s).forward));
    assert.ok(vSmall > 0.6 && vSmall < 1.5, `pitch 12 deg: forward ${vSmall.toFixed(2)} m/s (expected ~1.1)`);
    assert.ok(vFull > 3.6, `pitch 30 deg: forward ${vFull.toFixed(2)} m/s (expected ~4)`);
    assert.ok(mean(small.map((s) => s.command.forward_m_s)) > 0.6);
    assert.ok(full.every((s) => s.command.forward_m_s <= 4.0 + 1e-9), 'never beyond max_speed_m_s');
    const drift = mean(full.map((s) => bodyVel(s).right));
    assert.ok(Math.abs(drift) < 0.3, `sideways ${drift.toFixed(2)} m/s on a pure forward tilt (command right ` +
      `${mean(full.map((s) => s.command.right_m_s)).toFixed(2)}, hand right ${mean(full.map((s) => s.hand.tilt_right_deg)).toFixed(1)} deg, ` +
      `yaw ${full.at(-1).uav.yaw_deg.toFixed(1)} deg, vel_ned ${full.at(-1).uav.vel_ned_m_s.map((v) => v.toFixed(2))})`);
    assert.ok(small.every((s) => s.haptic.level === 0), `1.1 m/s is under 1.5: levels ${small.map((s) => s.haptic.level)}`);
    assert.ok(full.slice(-5).every((s) => s.haptic.level === 3), `4 m/s: level 3 (${full.map((s) => s.haptic.level)})`);

    // Hysteresis: at 3.2 m/s after 4, level 3 stays; at 3.2 m/s from rest, level 2.
    await until(P.rose2[1] + 0.1);
    const held = window(P.heldAt3);
    assert.ok(held.every((s) => s.uav.ground_speed_m_s < 3.45 && s.uav.ground_speed_m_s > 2.95),
      `pitch 25 deg: speeds ${held.map((s) => s.uav.ground_speed_m_s.toFixed(2))}`);
    assert.ok(held.every((s) => s.haptic.level === 3), `level held at 3 below its threshold: ${held.map((s) => s.haptic.level)}`);
    assert.ok(window(P.fellTo0).every((s) => s.haptic.level === 0), 'back to 0 at rest');
    const rose = window(P.rose2);
    assert.ok(rose.every((s) => s.uav.ground_speed_m_s < 3.45 && s.uav.ground_speed_m_s > 2.95));
    assert.ok(rose.every((s) => s.haptic.level === 2), `same speed from below: level 2 (${rose.map((s) => s.haptic.level)})`);

    // Right tilt -> +right; yaw left -> negative yaw rate, heading turning counter-clockwise.
    await until(P.yawLeft[1] + 0.1);
    const right = window(P.right);
    const vRight = mean(right.map((s) => bodyVel(s).right));
    assert.ok(vRight > 2.0, `roll 25 deg: right ${vRight.toFixed(2)} m/s`);
    assert.ok(Math.abs(mean(right.map((s) => bodyVel(s).forward))) < 0.4, 'no forward motion on a pure right tilt');
    const yaw = window(P.yawLeft);
    assert.ok(yaw.every((s) => s.command.yaw_rate_deg_s < -10), `yaw left: ${yaw.map((s) => s.command.yaw_rate_deg_s.toFixed(0))}`);
    assert.ok(yaw.at(-1).uav.yaw_deg - yaw[0].uav.yaw_deg < -15, `heading ${yaw[0].uav.yaw_deg.toFixed(1)} -> ${yaw.at(-1).uav.yaw_deg.toFixed(1)}`);
    assert.ok(yaw.every((s) => s.hand.yaw_left_deg > 20));

    // Grip: gripper_close, then gripper_open; the drone's gripper follows.
    await until(26.2);
    const gestures = events('gesture').map((e) => e.gesture);
    assert.deepEqual(gestures, ['gripper_close', 'gripper_open'], `gesture events ${gestures}`);
    const closedSeen = snaps().filter((x) => x.g > 23.9 && x.g < 25.6).some((x) => x.s.uav.gripper_closed);
    assert.ok(closedSeen, 'uav.gripper_closed while the fist is held');
    assert.equal((await serve.state()).uav.gripper_closed, false);

    // Glove silence while flying forward: zero velocity within 300 ms of the last frame.
    await until(P.killAt);
    const moving = await serve.state();
    assert.ok(moving.command.motion_enabled && moving.command.forward_m_s > 1, JSON.stringify(moving.command));
    glove.proc.kill('SIGKILL');
    await glove.exited;
    const killedAt = Date.now();
    const alarm = await waitFor('glove_stale alarm', () => events('alarm').find((e) => e.code === 'glove_stale' && e.active), 2000);
    const after = () => ws.messages.filter((m) => m.msg.type === 'state' && m.at >= killedAt).map((m) => m.msg);
    const lastFrameMs = (s) => s.t_ms - s.glove.last_frame_age_ms;
    // every snapshot from 300 ms after the last frame on must be zero: wait for 5 of them
    const late = await waitFor('5 snapshots more than 300 ms after the last frame', () => {
      const a = after();
      const l = a.filter((s) => s.t_ms - lastFrameMs(a.at(-1)) > 300);
      return l.length >= 5 ? l : null;
    }, 3000);
    const lastFrame = lastFrameMs(late.at(-1));
    assert.ok(alarm.t_ms - lastFrame <= 300, `glove_stale raised ${alarm.t_ms - lastFrame} ms after the last frame`);
    for (const s of late) {
      const c = s.command;
      assert.ok(!c.motion_enabled && c.forward_m_s === 0 && c.right_m_s === 0 && c.yaw_rate_deg_s === 0,
        `${s.t_ms - lastFrame} ms after the last frame: ${JSON.stringify(c)}`);
    }
    const stale = await serve.state();
    assert.ok(stale.alarms.some((a) => a.code === 'glove_stale'), JSON.stringify(stale.alarms));
    await waitFor('hovering', async () => (await serve.state()).uav.ground_speed_m_s < 0.2, 3000);

    // The haptic level, as the glove played it: up through every threshold, down with hysteresis.
    const played = glove.lines().map((l) => (l.match(/^haptic level=(\d)/) ? Number(l.match(/^haptic level=(\d)/)[1]) : /^haptic off/.test(l) ? 0 : null))
      .filter((v) => v !== null).filter((v, i, a) => i === 0 || v !== a[i - 1]);
    // Up 1,2,3 at 4 m/s; 3 held at 3.2; down 2,1,0 at rest; up 1,2 to 3.2; then the right tilt
    // (3.2 m/s, level 2 held), the yaw and the grip at rest, the final forward tilt (2.4 m/s: 1).
    assert.deepEqual(played.slice(0, 8), [1, 2, 3, 2, 1, 0, 1, 2], `glove-sim played levels ${played} \n${glove.output()}`);

    assert.equal((await serve.post('/api/uav/land')).status, 200);
    await waitFor('landed', async () => (await serve.state()).uav.landed === 'on_ground', 8000);
  } finally {
    ws?.close();
    await glove?.stop();
    const r = await serve.stop('SIGTERM');
    assert.equal(r.code, 0, serve.output());
  }
});

// Regression: the robust estimator used to accept its first magnetic reference 5 s after start and
// jump its heading (~20 deg), so a still hand after an early Reset pose read as yaw beyond the
// deadzone. It now aligns the heading at once and the reference pose follows any later alignment.
test('a still hand after an early Reset pose commands no yaw once the magnetometer is in use', async () => {
  const serve = await startServe(['--uav', 'sim', '--no-record']);
  let glove;
  try {
    glove = await startGloveSim(serve.glovePort, { scenario: 'still' });
    await waitFor('glove frames', async () => (await serve.state()).glove.frames > 20, 3000);
    assert.equal((await serve.post('/api/pose/reset')).status, 202);
    await waitFor('reference pose', async () => (await serve.state()).hand.reference_set, 2000);
    // Every snapshot of the 6.5 s after the Reset pose (the window in which the magnetometer comes
    // into use; the wait is the thing under test), judged by its worst value.
    const ws = await connectWs(serve.wsPort);
    let states;
    try {
      await sleep(6500);
      states = ws.messages.filter((m) => m.msg.type === 'state').map((m) => m.msg);
    } finally {
      ws.close();
    }
    assert.ok(states.length >= 6.5 * 20, `${states.length} snapshots in 6.5 s (30 Hz expected)`);
    const worst = states.reduce((w, s) => (Math.abs(s.hand.yaw_left_deg) > Math.abs(w.hand.yaw_left_deg) ? s : w));
    assert.ok(Math.abs(worst.hand.yaw_left_deg) < 5,
      `still hand reads yaw_left up to ${worst.hand.yaw_left_deg.toFixed(1)} deg (heading ${worst.hand.yaw_deg.toFixed(1)}, t_ms ${worst.t_ms})`);
    const locked = states.filter((s) => s.hand.finger_lock).length;
    assert.equal(locked, 0, `Finger Lock engaged under a still hand in ${locked} of ${states.length} snapshots`);
  } finally {
    await glove?.stop();
    await serve.stop('SIGTERM');
  }
});
