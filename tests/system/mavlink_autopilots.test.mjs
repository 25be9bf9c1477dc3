// Real processes against both drone-sim personalities: the console flies ArduCopter (GUIDED) and
// PX4 (OFFBOARD) the way the real stacks need, and tells the operator what the autopilot said.
// - ArduPilot: pre-arm refusal with the autopilot's words in the API answer, the snapshot and the
//   checklist; takeoff refused while not ready; a takeoff that runs to its end before any
//   setpoint (a setpoint during it would keep the copter on the ground until it auto-disarms);
//   glove flight in GUIDED; the gripper reported missing; land and disarm.
// - PX4: the arming refusal's two STATUSTEXT chunks joined in the answer.
// - No link: every command refused with a clear reason.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { connectWs, sleep, startGloveSim, startServe, tempDir, waitFor, writeScript } from './lib.mjs';
import { bodyVelocity, droneLines, freeUdpPort, startMavlinkConsole, timeline } from './mavlink_lib.mjs';

const T0 = 20;  // glove time (s) of the first tilt; arming and takeoff happen before it
const FLIGHT = timeline([[0, 0, 0, 10], [T0, 0, 0, 10], [T0 + 1, 15, 0, 10], [T0 + 6, 15, 0, 10], [T0 + 7, 0, 0, 10], [T0 + 30, 0, 0, 10]]);

test('ArduPilot: refused with its reason until ready, takeoff to the end, glove flight, no gripper, land', { timeout: 120000 }, async () => {
  const dir = tempDir();
  const { serve, drone } = await startMavlinkConsole([], { droneArgs: ['--autopilot', 'ardupilot', '--ready-after', '6'] });
  const ws = await connectWs(serve.wsPort);
  let glove;
  try {
    glove = await startGloveSim(serve.glovePort, { scenario: writeScript(dir, 'flight', FLIGHT), extra: ['--duration', '0'] });
    const t0 = Date.now();
    await waitFor('glove frames', async () => (await serve.state()).glove.frames > 50, 5000);
    assert.equal((await serve.post('/api/pose/reset')).status, 202);
    await waitFor('a reference pose', async () => (await serve.state()).hand.reference_set, 3000);

    // Not ready: the autopilot's own reason, in the answer and on the page's data.
    const refused = await serve.post('/api/uav/arm');
    assert.equal(refused.status, 409, refused.text);
    assert.equal(refused.json.error.code, 'arm_refused');
    assert.equal(refused.json.error.message, 'arm refused: PreArm: Need Position Estimate (MAV_RESULT_FAILED)');
    let st = await serve.state();
    assert.ok(st.autopilot_messages.some((m) => m.text === 'PreArm: Need Position Estimate' && m.severity_name === 'critical'),
      JSON.stringify(st.autopilot_messages));
    assert.ok(ws.messages.some((m) => m.msg.kind === 'autopilot' && m.msg.text === 'PreArm: Need Position Estimate'));
    const takeoffEarly = await serve.post('/api/uav/takeoff', { alt_m: 2 });
    assert.equal(takeoffEarly.status, 409, takeoffEarly.text);
    assert.equal(takeoffEarly.json.error.code, 'takeoff_refused');
    assert.match(takeoffEarly.json.error.message, /^not ready: /);
    st = await waitFor('the checklist to show the estimator failing', async () => {
      const s = await serve.state();
      return s.preflight.items.find((i) => i.id === 'estimator')?.state === 'fail' ? s : null;
    }, 5000);
    assert.equal(st.preflight.go, false);
    assert.equal(st.preflight.items.find((i) => i.id === 'prearm').state, 'fail');

    // Ready after its "EKF" has a position.
    st = await waitFor('preflight go', async () => {
      const s = await serve.state();
      const ok = (id) => s.preflight.items.find((i) => i.id === id)?.state === 'ok';
      return s.preflight.go && ok('prearm') && ok('estimator') ? s : null;
    }, 15000, 100);
    assert.equal(st.preflight.items.find((i) => i.id === 'gps').state, 'ok');
    assert.equal(st.preflight.items.find((i) => i.id === 'home').state, 'ok');
    const arm = await serve.post('/api/uav/arm');
    assert.equal(arm.status, 200, arm.text);
    await waitFor('armed in GUIDED', async () => {
      const s = await serve.state();
      return s.uav.armed && s.uav.mode === 'GUIDED';
    }, 5000);

    // The takeoff runs to its end: no setpoint replaces its target.
    const takeoff = await serve.post('/api/uav/takeoff', { alt_m: 2 });
    assert.equal(takeoff.status, 200, takeoff.text);
    assert.equal(takeoff.json.message, 'takeoff accepted');
    const flying = await waitFor('takeoff complete', async () => {
      const s = await serve.state();
      if (s.uav.takeoff.state === 'failed') throw new Error(`takeoff failed: ${s.uav.takeoff.detail}`);
      return s.uav.takeoff.state === 'complete' ? s : null;
    }, 15000, 50);
    assert.ok(flying.uav.altitude_m >= 1.8, `altitude ${flying.uav.altitude_m}`);
    assert.equal(flying.uav.flight_phase, 'flying');
    assert.ok(!droneLines(drone).slice(droneLines(drone).indexOf('armed')).includes('disarmed'), droneLines(drone).join('\n'));
    assert.ok(ws.messages.some((m) => m.msg.kind === 'uav' && m.msg.action === 'takeoff' && m.msg.result === 'complete'));
    assert.ok((Date.now() - t0) / 1000 < T0, 'flying before the timeline tilts');

    // Glove flight in GUIDED: the tilt flies forward.
    const fwd = await waitFor('forward flight on the tilt', async () => {
      const s = await serve.state();
      return bodyVelocity(s).forward > 0.8 ? s : null;
    }, (T0 + 8) * 1000 - (Date.now() - t0), 50);
    assert.equal(fwd.uav.mode, 'GUIDED');

    // No gripper on this vehicle: said so.
    const grip = await serve.post('/api/uav/gripper/close');
    assert.equal(grip.status, 409, grip.text);
    assert.equal(grip.json.error.code, 'gripper_close_refused');
    assert.match(grip.json.error.message, /MAV_RESULT_FAILED\): the vehicle has no gripper/);

    // Land: LAND mode, down, disarmed.
    await waitFor('stopped after the tilt', async () => (await serve.state()).uav.ground_speed_m_s < 0.3, 10000);
    const land = await serve.post('/api/uav/land');
    assert.equal(land.status, 200, land.text);
    await waitFor('landed and disarmed', async () => {
      const s = await serve.state();
      return s.uav.landed === 'on_ground' && !s.uav.armed && s.uav.flight_phase === 'ground';
    }, 20000);
    assert.ok(droneLines(drone).includes('mode LAND'));
  } finally {
    ws.close();
    await glove?.stop();
    await drone.stop();
    await serve.stop('SIGTERM');
  }
});

test('PX4: an arming refusal carries both STATUSTEXT chunks of the reason', { timeout: 60000 }, async () => {
  const { serve, drone } = await startMavlinkConsole([], { droneArgs: ['--autopilot', 'px4', '--ready-after', '30'] });
  try {
    const arm = await serve.post('/api/uav/arm');
    assert.equal(arm.status, 409, arm.text);
    assert.equal(arm.json.error.message,
      'arm refused: Preflight Fail: vertical velocity unstable; Arming denied: Resolve system health failures first (MAV_RESULT_DENIED)');
  } finally {
    await drone.stop();
    await serve.stop('SIGTERM');
  }
});

test('no vehicle: commands are refused with the reason, takeoff is not ready', { timeout: 30000 }, async () => {
  const serve = await startServe(['--uav', `mavlink:udp://127.0.0.1:${await freeUdpPort()}`]);
  const glove = await startGloveSim(serve.glovePort);
  try {
    await waitFor('glove frames', async () => (await serve.state()).glove.frames > 50, 5000);
    assert.equal((await serve.post('/api/pose/reset')).status, 202);
    await waitFor('a reference pose', async () => (await serve.state()).hand.reference_set, 3000);
    for (const action of ['arm', 'land', 'gripper/close']) {
      const r = await serve.post(`/api/uav/${action}`);
      assert.equal(r.status, 409, `${action}: ${r.text}`);
      assert.match(r.json.error.message, /refused: no link to the vehicle$/, action);
    }
    const t = await serve.post('/api/uav/takeoff', { alt_m: 2 });
    assert.equal(t.status, 409, t.text);
    assert.equal(t.json.error.code, 'takeoff_refused');
    assert.match(t.json.error.message, /link/i);
    const st = await serve.state();
    assert.equal(st.preflight.go, false);
    assert.equal(st.preflight.items.find((i) => i.id === 'uav_link').state, 'fail');
    await sleep(10);
  } finally {
    await glove.stop();
    await serve.stop('SIGTERM');
  }
});
