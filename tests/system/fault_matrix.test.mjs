// The fault matrix, simulator rows (docs/operator-guide.md "What happens when ..."): real g2u
// serve and g2u glove-sim processes on loopback; each row asserts what the vehicle is commanded and
// what the operator is told. The MAVLink rows are in fault_matrix_mavlink.test.mjs.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { test } from 'node:test';
import { connectWs, stalledWsClient, startServe, tempDir, waitFor } from './lib.mjs';
import { flySim, hasAlarm, recordedCommands, startScriptedGlove, startServeWrapped } from './fault_lib.mjs';

const alarmEvents = (ws) => ws.messages.filter((m) => m.msg.type === 'event' && m.msg.kind === 'alarm').map((m) => m.msg);
const states = (ws) => ws.messages.filter((m) => m.msg.type === 'state');

test('row 1: duplicated and reordered glove bursts: the command stays smooth and finite, counted, no false alarm', { timeout: 60000 }, async () => {
  const serve = await startServe(['--uav', 'sim']);
  let glove = null;
  let ws = null;
  try {
    ws = await connectWs(serve.wsPort);
    // Level for 8 s (takeoff), then a slow forward tilt to 20 deg and back, again and again; every
    // frame duplicated or held back behind the next with high probability.
    glove = await startScriptedGlove(serve.glovePort, 'tilts', [[0, 0, 0, 10], [6, 0, 0, 10], [8, 28, 0, 10], [10, 28, 0, 10], [12, 0, 0, 10], [14, 0, 0, 10]],
      ['--duplicate', '0.4', '--reorder', '0.3'], { loop: true });
    const hover = await flySim(serve);
    const sid = hover.session_id;
    await waitFor('flying forward on the tilt', async () => (await serve.state()).command.forward_m_s > 1.5, 20000);
    await waitFor('back to level', async () => Math.abs((await serve.state()).command.forward_m_s) < 0.01, 8000);
    const st = await serve.state();
    const r = st.glove.rejected;
    console.log(`counters: ${JSON.stringify(r)} loss ${st.glove.loss_pct.toFixed(2)} % rate ${st.glove.rate_hz.toFixed(1)} Hz`);
    assert.ok((r.duplicate ?? 0) > 200, `duplicates counted: ${JSON.stringify(r)}`);
    assert.ok((r.reordered ?? 0) > 100, `reordered frames counted: ${JSON.stringify(r)}`);
    assert.equal(st.glove.stale, false);
    // Nothing alarmed from the takeoff on (before the first frame the glove is rightly stale).
    assert.deepEqual(alarmEvents(ws).filter((e) => e.active && e.t_ms > hover.t_ms), [], 'no alarm raised');
    assert.ok(states(ws).map((m) => m.msg).filter((m) => m.t_ms > hover.t_ms).every((m) => !m.glove.stale), 'never stale');
    assert.deepEqual(st.alarms, []);
    // The commands the console sent (recorded): finite, and no step larger than the ramp explains.
    const cmds = await waitFor('the commands recorded', async () => {
      const c = await recordedCommands(serve, sid);
      return c.filter((x) => x.forward > 1.5).length > 50 ? c : null;
    }, 5000);
    assert.ok(cmds.every((c) => [c.forward, c.right, c.down, c.yaw].every(Number.isFinite)), 'every command finite');
    let maxStep = 0;
    for (let i = 1; i < cmds.length; ++i) maxStep = Math.max(maxStep, Math.abs(cmds[i].forward - cmds[i - 1].forward));
    console.log(`${cmds.length} commands, largest step between consecutive commands ${maxStep.toFixed(3)} m/s`);
    assert.ok(maxStep < 0.25, `the command jumped by ${maxStep} m/s between two consecutive commands`);
    assert.ok(Math.max(...cmds.map((c) => Math.abs(c.right))) < 0.5, 'no lateral command from a forward tilt');
  } finally {
    ws?.close();
    await glove?.stop();
    const { code } = await serve.stop();
    assert.equal(code, 0, serve.output());
  }
});

test('row 2: a second glove with the same id from another address is not obeyed, counted and alarmed', { timeout: 60000 }, async () => {
  const serve = await startServe(['--uav', 'sim', '--no-record']);
  let glove = null;
  let intruder = null;
  let ws = null;
  try {
    glove = await startScriptedGlove(serve.glovePort, 'level', [[0, 0, 0, 10], [600, 0, 0, 10]]);
    const hover = await flySim(serve);
    assert.equal(hover.glove.id, 'G2U-SIM');
    ws = await connectWs(serve.wsPort);
    // The same id, complete valid frames from another socket (its own port), a strong tilt.
    intruder = await startScriptedGlove(serve.glovePort, 'tilted', [[0, 25, 20, 10], [600, 25, 20, 10]], ['--glove-id', 'G2U-SIM', '--seed', '7']);
    const alarmed = await waitFor('the glove_intruder alarm', async () => {
      const st = await serve.state();
      return hasAlarm(st, 'glove_intruder') && (st.glove.rejected.wrong_source ?? 0) > 400 ? st : null;
    }, 8000);
    const message = alarmed.alarms.find((a) => a.code === 'glove_intruder').message;
    console.log(`alarm: ${message}; wrong_source ${alarmed.glove.rejected.wrong_source}`);
    assert.ok(alarmEvents(ws).some((e) => e.code === 'glove_intruder' && e.active), 'an alarm event');
    // Two seconds of the intruder streaming (over 400 frames): the command stayed at the real
    // glove's level hand, and the drone hovered.
    const seen = states(ws).map((m) => m.msg);
    assert.ok(seen.length > 20, `state messages during the intrusion: ${seen.length}`);
    for (const s of seen) {
      assert.ok(Math.abs(s.command.forward_m_s) < 0.05 && Math.abs(s.command.right_m_s) < 0.05,
        `the intruder moved the command: ${JSON.stringify(s.command)}`);
      assert.ok(Math.abs(s.hand.tilt_forward_deg) < 3 && Math.abs(s.hand.tilt_right_deg) < 3, `hand ${s.hand.tilt_forward_deg}, ${s.hand.tilt_right_deg}`);
      assert.equal(s.glove.stale, false);
      // Before the pinning the intruder's frames (another seq/time base) disrupted the real stream:
      // loss near 100 %, re-acquisition, motion disabled.
      assert.equal(s.command.motion_enabled, true, 'the real glove lost control');
      assert.ok(s.glove.loss_pct < 5, `loss ${s.glove.loss_pct} %`);
    }
    assert.ok(alarmed.uav.ground_speed_m_s < 0.3 && alarmed.command.motion_enabled, JSON.stringify(alarmed.uav));
    // Haptic cues go to the pinned glove only.
    assert.ok(!intruder.lines().some((l) => l.startsWith('haptic ')), intruder.output());
    // The real glove dies: the other one, heard beside it, is still not obeyed (hover, then hold).
    await glove.stop('SIGKILL');
    glove = null;
    const refused = (await waitFor('the real glove stale', async () => {
      const st = await serve.state();
      return st.glove.stale ? st : null;
    }, 3000)).glove.rejected.wrong_source;
    const stale = await waitFor('the other glove still refused', async () => {
      const st = await serve.state();
      return st.glove.rejected.wrong_source > refused + 200 ? st : null;
    }, 5000);
    assert.equal(stale.glove.stale, true);
    assert.equal(stale.command.motion_enabled, false);
    assert.equal(stale.command.forward_m_s, 0);
    // The operator's Reset pose moves the pin: the other glove is obeyed, its pose the new neutral.
    assert.equal((await serve.post('/api/pose/reset')).status, 202);
    const moved = await waitFor('the other glove obeyed', async () => {
      const st = await serve.state();
      return !st.glove.stale && st.command.motion_enabled ? st : null;
    }, 5000);
    assert.ok(Math.abs(moved.command.forward_m_s) < 0.05 && Math.abs(moved.hand.tilt_forward_deg) < 3, JSON.stringify(moved.command));
    assert.ok(serve.lines().some((l) => /^g2u serve: glove G2U-SIM now obeyed at 127\.0\.0\.1:\d+/.test(l)), serve.output());
    await waitFor('the alarm cleared (5 s without refused frames)', async () => !hasAlarm(await serve.state(), 'glove_intruder'), 9000);
  } finally {
    ws?.close();
    await intruder?.stop();
    await glove?.stop();
    const { code } = await serve.stop();
    assert.equal(code, 0, serve.output());
  }
});

test('row 5: a browser closed mid-flight changes nothing in the command stream or the vehicle', { timeout: 60000 }, async () => {
  const serve = await startServe(['--uav', 'sim']);
  let glove = null;
  let observer = null;
  try {
    glove = await startScriptedGlove(serve.glovePort, 'level', [[0, 0, 0, 10], [600, 0, 0, 10]]);
    await flySim(serve);
    observer = await connectWs(serve.wsPort);
    const browser = await connectWs(serve.wsPort);
    const stuck = await stalledWsClient(serve.wsPort);
    await waitFor('three clients', async () => (await serve.state()).health.ws_clients === 3, 5000);
    await waitFor('the browser receiving', () => states(browser).length > 10, 5000);
    const before = await serve.state();
    const killedAt = Date.now();
    browser.ws.terminate();  // the tab killed: the TCP connection drops without a close frame
    stuck.close();           // a client process killed (SIGKILL)
    const after = await waitFor('one client left', async () => {
      const st = await serve.state();
      return st.health.ws_clients === 1 ? st : null;
    }, 8000);
    await waitFor('the observer streaming on', () => states(observer).filter((m) => m.at > Date.now() - 100).length > 0 &&
      states(observer).filter((m) => m.at > killedAt + 1000).length > 20, 5000);
    const stream = states(observer).map((m) => m.at);
    let maxGap = 0;
    let gapAt = 0;
    for (let i = 1; i < stream.length; ++i) {
      if (stream[i] - stream[i - 1] > maxGap) [maxGap, gapAt] = [stream[i] - stream[i - 1], stream[i - 1] - killedAt];
    }
    console.log(`observer: ${stream.length} states, largest gap ${maxGap} ms, starting ${gapAt} ms after the kill`);
    assert.ok(maxGap < 300, `the observer's state stream paused ${maxGap} ms (${gapAt} ms after the kill)`);
    for (const s of [before, after]) {
      assert.equal(s.uav.landed, 'in_air');
      assert.equal(s.uav.armed, true);
      assert.equal(s.command.motion_enabled, true);
      assert.ok(Math.abs(s.command.forward_m_s) < 0.05 && s.uav.ground_speed_m_s < 0.3, JSON.stringify(s.command));
    }
    assert.deepEqual(after.alarms, [], 'no alarm');
    assert.ok(after.health.setpoint_rate_hz >= 45, `setpoints ${after.health.setpoint_rate_hz} Hz`);
    // The recorded command stream around the disconnection (1 s either side): the 50 Hz tick and
    // the glove's frames went on.
    const sid = after.session_id;
    const startedMs = (await serve.get(`/api/sessions/${sid}`)).json.started_unix_ms;
    const cmds = await waitFor('the commands after the disconnection recorded', async () => {
      const c = (await recordedCommands(serve, sid)).map((x) => ({ ...x, rel_ms: startedMs + x.t_s * 1000 - killedAt }));
      return c.some((x) => x.rel_ms > 1000) ? c.filter((x) => Math.abs(x.rel_ms) <= 1000) : null;
    }, 5000);
    let gapMs = 0;
    for (let i = 1; i < cmds.length; ++i) gapMs = Math.max(gapMs, cmds[i].rel_ms - cmds[i - 1].rel_ms);
    console.log(`${cmds.length} commands within 1 s of the disconnection, largest gap ${gapMs.toFixed(1)} ms`);
    assert.ok(cmds.length >= 100, `only ${cmds.length} commands in 2 s`);
    assert.ok(gapMs < 150, `the command stream paused ${gapMs} ms`);
    assert.ok(cmds.every((c) => Math.abs(c.forward) < 0.05 && Math.abs(c.right) < 0.05));
  } finally {
    observer?.close();
    await glove?.stop();
    const { code } = await serve.stop();
    assert.equal(code, 0, serve.output());
  }
});

test('row 6: disk full while recording: the flight goes on and the recorder alarm says so', { timeout: 90000 }, async (t) => {
  if (process.getuid?.() !== 0) {
    t.skip('needs root for unshare -m and a 2 MB tmpfs under the console (run the system tests as root)');
    return;
  }
  const dataDir = tempDir('g2u-diskfull-');
  fs.rmSync(dataDir, { recursive: true, force: true });
  fs.mkdirSync(dataDir);
  const serve = await startServeWrapped(['unshare', '-m'], `mount -t tmpfs -o size=2m tmpfs ${dataDir}`, dataDir, ['--uav', 'sim']);
  let glove = null;
  try {
    glove = await startScriptedGlove(serve.glovePort, 'level', [[0, 0, 0, 10], [600, 0, 0, 10]], ['--rate', '500']);
    await flySim(serve);
    const started = Date.now();
    const full = await waitFor('the recorder alarm', async () => {
      const st = await serve.state();
      return hasAlarm(st, 'recorder') ? st : null;
    }, 60000, 200);
    const alarm = full.alarms.find((a) => a.code === 'recorder');
    console.log(`after ${((Date.now() - started) / 1000).toFixed(1)} s: ${alarm.message}`);
    assert.match(alarm.message, /full|failed|dropped/i);
    // The flight goes on: fresh glove frames still drive the 50 Hz command stream.
    const frames = full.glove.frames;
    const later = await waitFor('the glove still processed', async () => {
      const st = await serve.state();
      return st.glove.frames > frames + 1000 ? st : null;
    }, 10000);
    assert.equal(later.glove.stale, false);
    assert.equal(later.uav.landed, 'in_air');
    assert.equal(later.uav.armed, true);
    assert.equal(later.command.motion_enabled, true);
    assert.ok(later.health.setpoint_rate_hz >= 45, `setpoints ${later.health.setpoint_rate_hz} Hz`);
    assert.ok(later.health.glove_to_setpoint_us.p99 < 20000, `glove to setpoint p99 ${later.health.glove_to_setpoint_us.p99} us`);
    assert.ok(hasAlarm(later, 'recorder'), 'the alarm stays');
  } finally {
    await glove?.stop();
    const { code } = await serve.stop();
    assert.equal(code, 0, serve.output());
  }
});
