// --uav ros:driver with real ROS processes: a roscore of the test's own on a free port, the rospy
// vehicle node (tests/ros/driver_vehicle.py) in namespace /uav1, g2u serve and g2u glove-sim.
// Arm -> takeoff -> hand control on cmd_vel (sign, frame) -> hover on glove silence -> land; and the
// bad inputs: no master yet (a lost link, joined once roscore comes), odom of the wrong type, NaN odometry.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { sleep, startGloveSim, tempDir, waitFor, writeScript } from './lib.mjs';
import { bodyVelocity, timeline } from './mavlink_lib.mjs';
import { freeTcpPort, startRoscore, startRosConsole, startVehicle, vehicleLines, waitLinked } from '../ros/ros_lib.mjs';

const T0 = 14; // s of neutral hand while the test arms and takes off
const FLIGHT = timeline([[0, 0, 0, 10], [T0, 0, 0, 10], [T0 + 1, 15, 0, 10], [T0 + 60, 15, 0, 10]]);

const lastCmd = (v) => {
  const cmds = vehicleLines(v).filter((l) => l.startsWith('cmd '));
  const m = cmds.at(-1)?.match(/x=(-?[\d.]+) y=(-?[\d.]+) z=(-?[\d.]+) yaw=(-?[\d.]+)/);
  return m ? m.slice(1).map(Number) : null;
};
const alarmActive = (st, code) => (st.alarms ?? []).some((a) => a.code === code && a.active !== false);

test('ros:driver flight: arm, takeoff, hand control on cmd_vel, hover on glove silence, land', { timeout: 120000 }, async () => {
  const dir = tempDir();
  const { uri, core } = await startRoscore();
  let vehicle, serve, glove;
  try {
    vehicle = await startVehicle(uri);
    serve = await startRosConsole(uri);
    await waitLinked(serve);
    const st0 = await serve.state();
    assert.match(st0.health.uav_link.detail, /\/uav1\/cmd_vel/, st0.health.uav_link.detail);

    glove = await startGloveSim(serve.glovePort, { scenario: writeScript(dir, 'flight', FLIGHT), extra: ['--duration', '0'] });
    const t0 = Date.now();
    await waitFor('a fresh glove', async () => { const st = await serve.state(); return st.glove.connected && !st.glove.stale; });
    assert.ok((await serve.post('/api/pose/reset')).status < 300);
    await waitFor('a reference pose', async () => (await serve.state()).hand.reference_set === true);
    const arm = await serve.post('/api/uav/arm');
    assert.ok(arm.status < 300, arm.text);
    await waitFor('armed', async () => (await serve.state()).uav.armed === true, 5000);
    // Nothing moves on the ground: no cmd_vel before the takeoff.
    assert.equal(lastCmd(vehicle), null, vehicleLines(vehicle).join('\n'));
    const takeoff = await serve.post('/api/uav/takeoff', { alt_m: 1.0 });
    assert.ok(takeoff.status < 300, takeoff.text);
    await waitFor('the vehicle airborne and the console flying', async () => {
      const st = await serve.state();
      return vehicleLines(vehicle).includes('airborne') && st.uav.landed === 'in_air' && st.command.motion_enabled;
    }, 15000);
    const flyingAt = (Date.now() - t0) / 1000;
    assert.ok(flyingAt < T0, `flying only at ${flyingAt} s`);
    assert.ok(Math.abs((await serve.state()).uav.altitude_m - 1.0) < 0.15);
    // Neutral hand in the air: zero cmd_vel streamed.
    await waitFor('a zero cmd_vel', () => lastCmd(vehicle)?.every((x) => x === 0), 3000);

    // Hand control: a 15 deg forward tilt -> cmd_vel linear.x > 0 (body FLU), no sideways, no yaw;
    // the console's telemetry (from odom, ENU/FLU -> NED/FRD) shows the drone going forward.
    await waitFor('the tilt', () => (Date.now() - t0) / 1000 > T0 + 4, 30000, 100);
    const cmd = lastCmd(vehicle);
    const st = await serve.state();
    assert.ok(cmd[0] > 0.8 && cmd[0] < 2.0, `cmd_vel ${cmd} (command ${JSON.stringify(st.command)})`);
    assert.ok(Math.abs(cmd[1]) < 0.2 && Math.abs(cmd[3]) < 0.2, `cmd_vel ${cmd}`);
    assert.ok(Math.abs(cmd[0] - st.command.forward_m_s) < 0.1, `cmd_vel ${cmd} vs command ${st.command.forward_m_s}`);
    const bv = bodyVelocity(st);
    assert.ok(Math.abs(bv.forward - st.command.forward_m_s) < 0.3, `body velocity ${JSON.stringify(bv)} vs ${st.command.forward_m_s}`);
    assert.ok(Math.abs(bv.right) < 0.2, `body velocity ${JSON.stringify(bv)}`);
    assert.ok(st.health.setpoint_rate_hz >= 15, `cmd_vel at ${st.health.setpoint_rate_hz} Hz`);

    // Glove silence while tilted: zero cmd_vel at once (hover), the stale alarms, then the hold.
    await glove.stop('SIGKILL');
    glove = null;
    const silentAt = Date.now();
    await waitFor('a zero cmd_vel after the glove went silent', () => lastCmd(vehicle)?.every((x) => x === 0), 2000);
    assert.ok(Date.now() - silentAt < 1500, `hover after ${Date.now() - silentAt} ms`);
    await waitFor('glove_stale', async () => alarmActive(await serve.state(), 'glove_stale'), 3000);
    await waitFor('glove_lost and the hold', async () => alarmActive(await serve.state(), 'glove_lost'), 6000);
    await sleep(1000);
    const hover = bodyVelocity(await serve.state());
    assert.ok(Math.hypot(hover.forward, hover.right) < 0.1, `hovering at ${JSON.stringify(hover)}`);

    // Land: the land message, touchdown, the console on the ground and disarmed.
    const land = await serve.post('/api/uav/land');
    assert.ok(land.status < 300, land.text);
    await waitFor('landed', async () => {
      const s = await serve.state();
      return vehicleLines(vehicle).includes('landed') && s.uav.landed === 'on_ground' && !s.uav.armed;
    }, 10000);
    assert.deepEqual(vehicleLines(vehicle).filter((l) => !l.startsWith('cmd ')), ['ready odom=/uav1/odom', 'takeoff', 'airborne', 'land', 'landed']);
  } finally {
    if (glove) await glove.stop('SIGTERM');
    const served = serve ? await serve.stop('SIGTERM') : null;
    if (vehicle) await vehicle.stop();
    await core.stop();
    if (served) assert.equal(served.code, 0, serve.output());
  }
});

test('ros:driver without a master: a lost link that joins once roscore and the vehicle come', { timeout: 60000 }, async () => {
  const port = await freeTcpPort();
  const serve = await startRosConsole(`http://127.0.0.1:${port}`);
  let core, vehicle;
  try {
    const st = await waitFor('the no-master detail', async () => {
      const s = await serve.state();
      return /no ROS master at http:\/\/127\.0\.0\.1:\d+/.test(s.health.uav_link.detail) ? s : null;
    }, 5000);
    assert.equal(st.uav.link_ok, false);
    await waitFor('uav_link_lost', async () => alarmActive(await serve.state(), 'uav_link_lost'), 3000);
    const arm = await serve.post('/api/uav/arm');
    assert.match(arm.text, /no odometry|not_connected/, arm.text);
    ({ core } = await startRoscore(port));
    vehicle = await startVehicle(`http://127.0.0.1:${port}`);
    await waitLinked(serve, 20000);
    await waitFor('the alarm cleared', async () => !alarmActive(await serve.state(), 'uav_link_lost'), 3000);
    // roscore goes away: the link is lost again, the console keeps running.
    await core.stop();
    core = null;
    await waitFor('the link lost with the master', async () => (await serve.state()).uav.link_ok === false, 8000);
  } finally {
    const served = await serve.stop('SIGTERM');
    if (vehicle) await vehicle.stop();
    if (core) await core.stop();
    assert.equal(served.code, 0, serve.output());
  }
});

test('ros:driver bad input: odom of the wrong type, then NaN odometry, are reported and the console runs on', { timeout: 60000 }, async () => {
  const { uri, core } = await startRoscore();
  const serve = await startRosConsole(uri);
  let vehicle;
  try {
    vehicle = await startVehicle(uri, '/uav1', ['--wrong-type']);
    const st = await waitFor('the wrong type reported', async () => {
      const s = await serve.state();
      return /\/uav1\/odom is published as std_msgs\/String, expected nav_msgs\/Odometry/.test(s.health.uav_link.detail) ? s : null;
    }, 8000);
    assert.equal(st.uav.link_ok, false);
    await vehicle.stop();
    vehicle = await startVehicle(uri, '/uav1', ['--garbage']);
    await waitFor('NaN odometry refused and counted', async () => (await serve.state()).health.uav_link.errors_in > 10, 10000);
    assert.equal((await serve.state()).uav.link_ok, false);
    assert.equal((await serve.get('/api/state')).status, 200);
  } finally {
    const served = await serve.stop('SIGTERM');
    if (vehicle) await vehicle.stop();
    await core.stop();
    assert.equal(served.code, 0, serve.output());
  }
});
