// The fault matrix, MAVLink rows (docs/operator-guide.md "What happens when ..."): real g2u serve,
// g2u drone-sim (PX4 personality) and g2u glove-sim processes on loopback. The UAV link lost while
// flying (and back) is mavlink_failsafe.test.mjs; here: on the ground, the pilot taking over with
// the RC mode switch, and SIGTERM while flying.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { connectWs, startServe, waitFor } from './lib.mjs';
import { armAndTakeoff, bodyVelocity, droneLines, droneMode, startDroneSim, startMavlinkConsole, waitConnected } from './mavlink_lib.mjs';
import { hasAlarm, startScriptedGlove } from './fault_lib.mjs';

const modeAcks = (drone) => droneLines(drone).filter((l) => l.startsWith('ack 176 ')).length;
const hapticLevel4 = (glove) => glove.lines().some((l) => /^haptic level=4 pattern=pulse /.test(l));

test('row 3: UAV link lost and back on the ground: alarm, link-lost cue, takeoff refused, nothing sent by itself', { timeout: 90000 }, async () => {
  const { serve, drone, mavPort } = await startMavlinkConsole(['--no-record']);
  let drone2 = null;
  let glove = null;
  try {
    glove = await startScriptedGlove(serve.glovePort, 'level', [[0, 0, 0, 10], [600, 0, 0, 10]]);
    await waitFor('a fresh glove', async () => !(await serve.state()).glove.stale, 10000);
    assert.equal((await serve.post('/api/pose/reset')).status, 202);
    await waitFor('a reference pose', async () => (await serve.state()).hand.reference_set, 5000);
    await drone.stop('SIGKILL');
    const lost = await waitFor('uav_link_lost', async () => {
      const st = await serve.state();
      return hasAlarm(st, 'uav_link_lost') && !st.uav.link_ok ? st : null;
    }, 8000);
    assert.equal(lost.command.motion_enabled, false);
    assert.equal(lost.preflight.go, false);
    assert.equal(lost.preflight.items.find((i) => i.id === 'uav_link').state, 'fail');
    await waitFor('the link-lost haptic pattern on the glove', () => hapticLevel4(glove), 3000);
    const takeoff = await serve.post('/api/uav/takeoff', { alt_m: 2 });
    assert.equal(takeoff.status, 409, takeoff.text);
    assert.match(takeoff.json.error.message, /link/i);
    const arm = await serve.post('/api/uav/arm');
    assert.equal(arm.status, 409, arm.text);
    assert.match(arm.json.error.message, /no link/);

    // The autopilot comes back (a fresh boot): the link and the checklist recover, the cue stops,
    // and the console neither arms nor changes the mode by itself.
    drone2 = await startDroneSim(mavPort);
    await waitConnected(serve, drone2);
    const back = await waitFor('the alarm cleared', async () => {
      const st = await serve.state();
      return !hasAlarm(st, 'uav_link_lost') && st.haptic.level !== 4 ? st : null;
    }, 8000);
    assert.equal(back.uav.armed, false);
    await waitFor('the autopilot streams again', () => droneLines(drone2).filter((l) => l.startsWith('ack 511 ')).length >= 5, 5000);
    assert.ok(!droneLines(drone2).some((l) => /^ack (400|176|22) /.test(l)), droneLines(drone2).join('\n'));
    // The operator arms and takes off (the reference pose is kept).
    const flying = await armAndTakeoff(serve, drone2, 2.0, { resetPose: false });
    assert.equal(flying.uav.armed, true);
  } finally {
    await glove?.stop();
    const { code } = await serve.stop();
    assert.equal(code, 0, serve.output());
    await drone.stop();
    await drone2?.stop();
  }
});

test('row 4: the pilot takes over with the RC switch: the console does not fight it, says so, and Hold re-engages', { timeout: 90000 }, async () => {
  const { serve, drone } = await startMavlinkConsole(['--no-record']);
  let glove = null;
  let ws = null;
  try {
    glove = await startScriptedGlove(serve.glovePort, 'level', [[0, 0, 0, 10], [600, 0, 0, 10]]);
    await armAndTakeoff(serve, drone, 2.0);
    ws = await connectWs(serve.wsPort);
    const acksBefore = modeAcks(drone);
    drone.proc.kill('SIGUSR1');  // drone-sim: the pilot's mode switch to POSCTL
    await waitFor('drone-sim in POSCTL', () => droneMode(drone) === 'POSCTL', 3000);
    assert.ok(droneLines(drone).some((l) => l.startsWith('statustext RC: pilot took over')), droneLines(drone).join('\n'));
    const taken = await waitFor('control_mode_lost', async () => {
      const st = await serve.state();
      return st.uav.mode === 'POSCTL' && hasAlarm(st, 'control_mode_lost') ? st : null;
    }, 5000);
    const alarm = taken.alarms.find((a) => a.code === 'control_mode_lost');
    console.log(`alarm: ${alarm.message}`);
    assert.match(alarm.message, /left OFFBOARD/);
    assert.match(alarm.message, /Hold/);
    await waitFor('the alarm event', () => ws.messages.some((m) => m.msg.kind === 'alarm' && m.msg.code === 'control_mode_lost' && m.msg.active), 2000);
    assert.ok(taken.autopilot_messages.some((m) => m.text.startsWith('RC: pilot took over')), JSON.stringify(taken.autopilot_messages));
    // The glove goes silent meanwhile: the stale action (a hold) must not take control back either.
    await glove.stop('SIGKILL');
    glove = null;
    await waitFor('glove_lost (3 s of silence)', async () => hasAlarm(await serve.state(), 'glove_lost'), 6000);
    const during = await serve.state();
    assert.equal(during.uav.mode, 'POSCTL');
    assert.equal(droneMode(drone), 'POSCTL');
    assert.equal(modeAcks(drone), acksBefore, `the console asked for a mode by itself:\n${droneLines(drone).join('\n')}`);
    assert.ok(hasAlarm(during, 'control_mode_lost'));
    // The operator's Hold takes control back (a glove streaming again: a new process, a new
    // address, obeyed since the old one is silent and it never streamed beside it).
    glove = await startScriptedGlove(serve.glovePort, 'level', [[0, 0, 0, 10], [600, 0, 0, 10]]);
    await waitFor('a fresh glove', async () => !(await serve.state()).glove.stale, 5000);
    assert.ok(!hasAlarm(await serve.state(), 'glove_intruder'));
    const hold = await serve.post('/api/uav/hold');
    assert.equal(hold.status, 200, hold.text);
    const back = await waitFor('OFFBOARD again', async () => {
      const st = await serve.state();
      return st.uav.mode === 'OFFBOARD' && droneMode(drone) === 'OFFBOARD' && !hasAlarm(st, 'control_mode_lost') ? st : null;
    }, 8000);
    assert.ok(modeAcks(drone) > acksBefore);
    assert.equal(back.uav.landed, 'in_air');
  } finally {
    ws?.close();
    await glove?.stop();
    const { code } = await serve.stop();
    assert.equal(code, 0, serve.output());
    await drone.stop();
  }
});

test('row 7: SIGTERM while flying: the console holds, says it is leaving, ends the session and exits 0', { timeout: 90000 }, async () => {
  const { serve, drone } = await startMavlinkConsole();
  let glove = null;
  let ws = null;
  let after = null;
  try {
    // Level for the takeoff, then a held forward tilt: the drone flies forward when SIGTERM comes.
    glove = await startScriptedGlove(serve.glovePort, 'forward', [[0, 0, 0, 10], [20, 0, 0, 10], [21, 20, 0, 10], [600, 20, 0, 10]]);
    await armAndTakeoff(serve, drone, 2.0);
    await waitFor('flying forward', async () => bodyVelocity(await serve.state()).forward > 1.5, 30000);
    const sid = (await serve.state()).session_id;
    ws = await connectWs(serve.wsPort);
    await waitFor('a state message', () => ws.messages.length > 0, 2000);
    serve.proc.kill('SIGTERM');
    const { code } = await serve.exited;
    assert.equal(code, 0, serve.output());
    // What the operator was told: an event, an alarm, a log line.
    const msgs = ws.messages.map((m) => m.msg);
    const i = msgs.findIndex((m) => m.type === 'event' && m.kind === 'console' && m.event === 'shutting_down');
    assert.ok(i >= 0, `no shutting_down event: ${JSON.stringify(msgs.filter((m) => m.type === 'event'))}`);
    assert.ok(msgs.some((m) => m.type === 'event' && m.kind === 'alarm' && m.code === 'console_shutting_down'));
    assert.ok(serve.lines().some((l) => /^g2u serve: SIGTERM: shutting down: holding the vehicle/.test(l)), serve.output());
    // What the vehicle was commanded: zero velocity from the signal on.
    const later = msgs.slice(i).filter((m) => m.type === 'state');
    assert.ok(later.length >= 5, `state messages after the event: ${later.length}`);
    for (const s of later) {
      assert.equal(s.command.motion_enabled, false);
      assert.equal(s.command.forward_m_s, 0);
      assert.ok(hasAlarm(s, 'console_shutting_down'));
    }
    const last = msgs.slice(0, i).reverse().find((m) => m.type === 'state');
    assert.ok(later[later.length - 1].uav.ground_speed_m_s < last.uav.ground_speed_m_s,
      `slowing down: ${last.uav.ground_speed_m_s} -> ${later[later.length - 1].uav.ground_speed_m_s} m/s`);
    // Then the autopilot's own offboard-loss failsafe.
    await waitFor('the offboard-loss failsafe', () => droneLines(drone).includes('statustext Offboard lost: failsafe') &&
      droneMode(drone) === 'AUTO.LOITER', 5000);
    // The session ended cleanly ("shutdown"), not interrupted.
    after = await startServe([], { dataDir: serve.dataDir });
    const s = (await after.get(`/api/sessions/${sid}`)).json;
    assert.equal(s.end_reason, 'shutdown', JSON.stringify(s));
    assert.equal(s.interrupted, false);
    assert.equal(s.live, false);
  } finally {
    ws?.close();
    await glove?.stop();
    await serve.stop();
    await after?.stop();
    await drone.stop();
  }
});
