// --ros-publish with real ROS processes: a roscore of the test's own on a free port, g2u serve with
// the built-in simulator (--uav sim) and a g2u glove-sim closing and opening the hand. Each topic is
// read with `rostopic echo -n 1`; `rosbag record` for a few seconds, then `rosbag info` and a python
// read of the bag (tests/ros/bag_summary.py): every topic with increasing header stamps from the
// glove clock, close to the recording time. Then the link-loss haptic cue on g2u/haptic with
// --uav ros:driver and no vehicle (the publisher and the link share the console's one ROS node).
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';
import { sleep, startGloveSim, startServe, tempDir, waitFor } from './lib.mjs';
import { rosEnv, startRos, startRoscore } from '../ros/ros_lib.mjs';

const run = promisify(execFile);
const here = path.dirname(fileURLToPath(import.meta.url));
const NS = '/rp';
const TOPICS = ['imu', 'fingers', 'attitude', 'attitude_rel', 'gesture', 'haptic', 'command'].map((t) => `${NS}/g2u/${t}`);

/** `rostopic echo -n 1 TOPIC` as YAML text (rostopic is a python tool: Debian's python3). */
async function echoOnce(uri, topic) {
  const { stdout } = await run('/usr/bin/python3', ['/usr/bin/rostopic', 'echo', '-n', '1', topic], { env: { ...process.env, ...rosEnv(uri) }, timeout: 15000 });
  return stdout;
}
const field = (yaml, name) => Number(yaml.match(new RegExp(`\\b${name}: (-?[\\d.e+-]+)`))?.[1]);

test('--ros-publish with --uav sim: every topic echoes, and a rosbag holds them with increasing glove-clock stamps', { timeout: 120000 }, async () => {
  const dir = tempDir();
  const { uri, core } = await startRoscore();
  let serve, glove, bag;
  try {
    serve = await startServe(['--ros-publish', '--ros-master', uri, '--ros-ns', NS]);
    await waitFor('the publisher joined', () => /--ros-publish: publishing on ROS master/.test(serve.output()), 5000);
    glove = await startGloveSim(serve.glovePort, { scenario: 'grip', extra: ['--duration', '0'] });
    const gloveAt = Date.now();
    await waitFor('a fresh glove', async () => { const st = await serve.state(); return st.glove.connected && !st.glove.stale; });
    assert.ok((await serve.post('/api/pose/reset')).status < 300);
    // Record from now: the grip scenario closes the hand at 3.6 s and opens it at 6.6 s.
    bag = await startRos('/usr/bin/python3', ['/usr/bin/rosbag', 'record', '-O', path.join(dir, 'flight.bag'), ...TOPICS],
      { env: rosEnv(uri) });
    // rosbag logs nothing on a pipe: it is recording once its file is open and it subscribed.
    await waitFor('rosbag recording', () => fs.existsSync(path.join(dir, 'flight.bag.active')), 15000, 100);

    const imu = await echoOnce(uri, `${NS}/g2u/imu`);
    assert.match(imu, /frame_id: "g2u_hand"/, imu);
    // The hand is level and still: gravity reads +9.8 m/s^2 on the hand's z (back of the hand).
    assert.ok(Math.abs(field(imu.slice(imu.indexOf('linear_acceleration:')), 'z') - 9.8) < 0.6, imu);
    const q = ['x', 'y', 'z', 'w'].map((k) => Number(imu.slice(imu.indexOf('orientation:')).match(new RegExp(`${k}: (-?[\\d.e+-]+)`))[1]));
    assert.ok(Math.abs(Math.hypot(...q) - 1) < 1e-6, imu);
    const cov = imu.match(/orientation_covariance: \[([^\]]+)\]/)[1].split(',').map(Number);
    assert.ok(cov[0] > 0 && cov[4] > 0 && cov[8] > 0, imu);
    const fingers = await echoOnce(uri, `${NS}/g2u/fingers`);
    for (const n of ['thumb_flex', 'index_flex', 'middle_flex']) assert.match(fingers, new RegExp(`- ${n}`), fingers);
    const attitude = await echoOnce(uri, `${NS}/g2u/attitude`);
    assert.match(attitude, /frame_id: "g2u_reference"/, attitude);
    assert.ok(Math.abs(field(attitude, 'x')) < 3, attitude); // near the reference just taken (deg)
    assert.match(await echoOnce(uri, `${NS}/g2u/attitude_rel`), /quaternion:/);
    const command = await echoOnce(uri, `${NS}/g2u/command`);
    assert.match(command, /frame_id: "g2u_uav_body"/, command);
    assert.equal(field(command, 'x'), 0, command); // on the ground: zero velocity
    const gesture = await echoOnce(uri, `${NS}/g2u/gesture`); // waits for the hand to close
    assert.match(gesture, /- gripper_(close|open)/, gesture);

    await waitFor('8 s of recording', () => Date.now() - gloveAt > 9000, 20000, 100);
    await bag.stop();
    bag = null;
    const info = (await run('/usr/bin/python3', ['/usr/bin/rosbag', 'info', path.join(dir, 'flight.bag')])).stdout;
    for (const [t, type] of [['imu', 'sensor_msgs/Imu'], ['fingers', 'sensor_msgs/JointState'], ['attitude', 'geometry_msgs/Vector3Stamped'],
      ['attitude_rel', 'geometry_msgs/QuaternionStamped'], ['command', 'geometry_msgs/TwistStamped'], ['gesture', 'sensor_msgs/JointState']]) {
      assert.match(info, new RegExp(`${NS}/g2u/${t} +\\d+ msgs? +: ${type}`), info);
    }
    const summary = JSON.parse((await run('/usr/bin/python3', [path.join(here, '../ros/bag_summary.py'), path.join(dir, 'flight.bag')])).stdout);
    const imuS = summary[`${NS}/g2u/imu`];
    assert.ok(imuS.count > 200, JSON.stringify(imuS));
    for (const t of ['imu', 'fingers', 'attitude', 'attitude_rel', 'command', 'gesture']) {
      const s = summary[`${NS}/g2u/${t}`];
      assert.ok(s && s.increasing, `${t}: ${JSON.stringify(s)}`);
      // Stamps are the glove clock mapped to ROS time: never far from when the bag got them.
      assert.ok(s.max_lag_s < 0.5, `${t}: ${JSON.stringify(s)}`);
    }
    // The glove clock's spacing (glove-sim sends at 200 Hz), not the receive jitter's.
    assert.ok(Math.abs(imuS.median_spacing_s - 0.005) < 0.0005, JSON.stringify(imuS));
    assert.ok(imuS.span_s > 4, JSON.stringify(imuS));
    assert.ok(summary[`${NS}/g2u/gesture`].names.includes('gripper_close'), JSON.stringify(summary[`${NS}/g2u/gesture`]));
    assert.equal((await serve.get('/api/state')).status, 200);
  } finally {
    if (bag) await bag.stop();
    if (glove) await glove.stop('SIGTERM');
    const served = serve ? await serve.stop('SIGTERM') : null;
    await core.stop();
    if (served) assert.equal(served.code, 0, serve.output());
  }
});

test('--ros-publish with --uav ros:driver and no vehicle: the link-loss haptic cue on g2u/haptic', { timeout: 60000 }, async () => {
  const { uri, core } = await startRoscore();
  let serve;
  try {
    serve = await startServe(['--uav', 'ros:driver', '--ros-publish', '--ros-master', uri, '--ros-ns', NS]);
    await waitFor('uav_link_lost', async () => (await serve.state()).alarms.some((a) => a.code === 'uav_link_lost'), 5000);
    const haptic = await echoOnce(uri, `${NS}/g2u/haptic`);
    const level = Number(haptic.match(/position: \[([^,]+),/)[1]);
    assert.match(haptic, /- level\s+- intensity\s+- pattern/, haptic);
    const st = (await serve.state()).haptic;
    assert.ok(st.level > 0 && st.pattern !== 'off', JSON.stringify(st)); // the link-loss cue
    assert.equal(level, st.level, haptic);
    await sleep(200);
  } finally {
    const served = serve ? await serve.stop('SIGTERM') : null;
    await core.stop();
    if (served) assert.equal(served.code, 0, serve.output());
  }
});
