// Failures over MAVLink with real processes (g2u serve + g2u drone-sim + g2u glove-sim):
// - glove silence (glove-sim killed while flying forward) -> zero-velocity setpoints within 300 ms
//   and the drone's velocity decaying to a hover;
// - drone-sim killed -> alarm uav_link_lost on the API and the link-lost haptic pattern on the
//   glove (level 4, pulse every 100 ms); drone-sim restarted -> link_ok again, and after the
//   operator arms and takes off again the glove flies it.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { startGloveSim, tempDir, waitFor, writeScript } from './lib.mjs';
import { armAndTakeoff, bodyVelocity, droneLines, startDroneSim, startMavlinkConsole, timeline, waitConnected } from './mavlink_lib.mjs';

const hasAlarm = (st, code) => st.alarms.some((a) => a.code === code);

test('mavlink failsafes: glove silence, autopilot loss and reconnection', { timeout: 180000 }, async () => {
  const dir = tempDir();
  const { serve, drone, mavPort } = await startMavlinkConsole();  // recorded: exact timing below
  let drone2 = null;
  let glove = null;
  try {
    // 1. Flying forward on a held 20 deg tilt, then the glove goes silent.
    const T0 = 20;
    glove = await startGloveSim(serve.glovePort, {
      script: writeScript(dir, 'forward', timeline([[0, 0, 0, 10], [T0, 0, 0, 10], [T0 + 1, 20, 0, 10], [T0 + 2, 20, 0, 10]])),
      extra: ['--duration', '0'],
    });
    const t0 = Date.now();
    await armAndTakeoff(serve, drone, 2.0);
    assert.ok((Date.now() - t0) / 1000 < T0, 'flying before the tilt starts');
    await waitFor('flying forward', async () => bodyVelocity(await serve.state()).forward > 1.5, (T0 + 8) * 1000 - (Date.now() - t0));
    const before = await serve.state();
    assert.ok(before.command.motion_enabled && before.command.forward_m_s > 1.5);

    await glove.stop('SIGKILL');
    const killedAt = Date.now();
    // Polled every 5 ms (the figure below is the first snapshot showing it), for at most 2 s.
    const zero = await waitFor('a zero-velocity setpoint after glove silence', async () => {
      const st = await serve.state();
      const c = st.command;
      return !c.motion_enabled && c.forward_m_s === 0 && c.right_m_s === 0 ? { at: Date.now(), st } : null;
    }, 2000, 5);
    const zeroAt = zero.at;
    const zeroAgeMs = zero.st.glove.last_frame_age_ms;
    assert.ok(zero.st.glove.stale && hasAlarm(zero.st, 'glove_stale'), JSON.stringify(zero.st.alarms));
    // The console's own clock: the first snapshot with the zero command was taken zeroAgeMs after
    // the last glove frame (an upper bound of frame -> zero command). The wall time from the kill to
    // seeing it also holds the HTTP polling delay on a loaded machine.
    const zeroMs = zeroAt - killedAt;
    console.log(`glove silence -> zero-velocity setpoint: seen ${zeroAgeMs} ms after the last glove frame, ${zeroMs} ms after the kill`);
    // Exact figure from the console's own record (its clock, no polling delay): the last glove
    // datagram received and the first zero-velocity command after it, once the recorder (a commit
    // every 200 ms, in queue order: the frames before the command are in by then) has stored it.
    const sid = (await serve.state()).session_id;
    const csv = async (stream) => (await serve.get(`/api/sessions/${sid}/export.csv?stream=${stream}`)).text
      .trim().split('\n').slice(1).map((l) => l.split(','));
    const { lastFrameUs, firstZero } = await waitFor('a zero-velocity command recorded after the last frame', async () => {
      const frames = (await csv('inputs')).filter((r) => r[2] === 'glove_datagram').map((r) => Number(r[1]));
      const last = Math.max(...frames);
      const first = (await csv('commands')).map((r) => ({ t: Number(r[1]), fwd: Number(r[3]), right: Number(r[4]) }))
        .find((c) => c.t > last && c.fwd === 0 && c.right === 0);
      return first ? { lastFrameUs: last, firstZero: first } : null;
    }, 5000, 100);
    const exactMs = (firstZero.t - lastFrameUs) / 1000;
    console.log(`glove silence -> first zero-velocity command (recorded): ${exactMs.toFixed(1)} ms`);
    assert.ok(exactMs <= 300, `zero velocity ${exactMs} ms after the last frame (> 300 ms)`);
    assert.ok(zeroAgeMs <= 400, `a snapshot showed zero velocity only ${zeroAgeMs} ms after the last frame`);
    assert.ok(zeroMs <= 600, `zero velocity seen ${zeroMs} ms after the kill`);
    // The setpoint stream keeps going (hover), and the drone's velocity decays.
    const hover = await waitFor('the drone hovering', async () => {
      const st = await serve.state();
      return st.uav.ground_speed_m_s < 0.3 ? st : null;
    }, 4000);
    assert.equal(hover.uav.mode === 'OFFBOARD' || hover.uav.mode === 'AUTO.LOITER', true, hover.uav.mode);
    assert.ok(hover.health.setpoint_rate_hz >= 19, `setpoints keep streaming: ${hover.health.setpoint_rate_hz} Hz`);
    assert.equal(hover.uav.armed, true);

    // 2. A glove again (neutral, then forward after the reconnection), and the autopilot dies.
    const T1 = 26;
    glove = await startGloveSim(serve.glovePort, {
      script: writeScript(dir, 'resume', timeline([[0, 0, 0, 10], [T1, 0, 0, 10], [T1 + 1, 20, 0, 10], [T1 + 2, 20, 0, 10]])),
      extra: ['--duration', '0'],
    });
    const t1 = Date.now();
    await waitFor('a fresh glove', async () => !(await serve.state()).glove.stale, 5000);
    await drone.stop('SIGKILL');
    const lost = await waitFor('uav_link_lost', async () => {
      const st = await serve.state();
      return hasAlarm(st, 'uav_link_lost') && st.uav.link_ok === false ? st : null;
    }, 8000);
    assert.equal(lost.command.motion_enabled, false);
    await waitFor('the link-lost haptic pattern on the glove', () =>
      glove.lines().some((l) => /^haptic level=4 pattern=pulse intensity=1\.00 period_ms=100 /.test(l)), 3000);
    assert.equal(lost.haptic.level, 4);

    // 3. The autopilot comes back (a fresh boot: on the ground, disarmed).
    drone2 = await startDroneSim(mavPort);
    const back = await waitFor('link_ok again', async () => {
      const st = await serve.state();
      return st.uav.link_ok && !hasAlarm(st, 'uav_link_lost') ? st : null;
    }, 8000);
    await waitConnected(serve, drone2);
    assert.ok(back.health && back.uav.armed === false);
    await waitFor('the link-lost cue cleared', async () => (await serve.state()).haptic.level !== 4, 3000);
    // The operator arms and takes off again; the reference pose is kept.
    await armAndTakeoff(serve, drone2, 2.0, { resetPose: false });
    assert.ok((Date.now() - t1) / 1000 < T1, 'flying again before the resume tilt');
    await waitFor('flying forward again', async () => bodyVelocity(await serve.state()).forward > 1.5, (T1 + 8) * 1000 - (Date.now() - t1));
    const lines = droneLines(drone2);
    assert.ok(lines.includes('mode OFFBOARD') && lines.includes('armed'), lines.join('\n'));
  } finally {
    if (glove) await glove.stop('SIGTERM');
    await serve.stop('SIGTERM');
    await drone.stop('SIGTERM');
    if (drone2) await drone2.stop('SIGTERM');
  }
});
