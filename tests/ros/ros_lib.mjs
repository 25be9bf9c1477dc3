// Helpers for the ROS system tests: a roscore of the test's own on a free port, the small rospy
// vehicle node (tests/ros/driver_vehicle.py), and `g2u serve --uav ros:...` joined to them. Every
// ROS process is started (Debian's /usr/bin/python3: rospy is a Debian package) in its own process group and killed with it (roscore's rosmaster and rosout).
import { spawn } from 'node:child_process';
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServe, tempDir, waitFor } from '../system/lib.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
export const VEHICLE = path.join(here, 'driver_vehicle.py');

/** A TCP port that was free a moment ago. */
export async function freeTcpPort() {
  const s = net.createServer();
  await new Promise((r) => s.listen(0, '127.0.0.1', r));
  const { port } = s.address();
  await new Promise((r) => s.close(r));
  return port;
}

const groups = new Set();
process.on('exit', () => {
  for (const pid of groups) {
    try { process.kill(-pid, 'SIGKILL'); } catch { /* gone */ }
  }
});

/** Spawns a ROS process in its own group; resolves once a line matches `ready` (at once without): {lines(), output(), stop()}. */
export function startRos(cmd, args, { env = {}, ready, timeoutMs = 20000 } = {}) {
  const proc = spawn(cmd, args, { env: { ...process.env, ...env }, stdio: ['ignore', 'pipe', 'pipe'], detached: true });
  groups.add(proc.pid);
  const out = [];
  let buffer = '';
  const exited = new Promise((resolve) => proc.on('exit', (code, signal) => resolve({ code, signal })));
  const handle = {
    proc,
    lines: () => out.slice(),
    output: () => out.join('\n'),
    async stop() {
      try { process.kill(-proc.pid, 'SIGINT'); } catch { /* gone */ }
      const timer = setTimeout(() => { try { process.kill(-proc.pid, 'SIGKILL'); } catch { /* gone */ } }, 5000);
      await exited;
      clearTimeout(timer);
      // The group may outlive its leader: `rosbag record` (python) exits on SIGINT while its
      // recorder child still closes the bag (renames flight.bag.active). Let the group finish, up to
      // 10 s, before killing what is left.
      const groupAlive = () => { try { process.kill(-proc.pid, 0); return true; } catch { return false; } };
      for (let i = 0; i < 100 && groupAlive(); ++i) await new Promise((r) => setTimeout(r, 100));
      try { process.kill(-proc.pid, 'SIGKILL'); } catch { /* the group is gone */ }
      groups.delete(proc.pid);
    },
  };
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`${cmd} ${args.join(' ')}: not ready after ${timeoutMs} ms:\n${handle.output()}`)), timeoutMs);
    const onData = (d) => {
      buffer += d.toString();
      let i;
      while ((i = buffer.indexOf('\n')) >= 0) {
        const line = buffer.slice(0, i);
        buffer = buffer.slice(i + 1);
        out.push(line);
        if (ready && ready.test(line)) { clearTimeout(timer); resolve(handle); }
      }
    };
    proc.stdout.on('data', onData);
    proc.stderr.on('data', onData);
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`${cmd} exited (${code}) before ready:\n${handle.output()}`)); });
    if (!ready) { clearTimeout(timer); resolve(handle); } // nothing to wait for: the caller checks
  });
}

/** The environment of a ROS process joined to `uri`, with its logs in a temporary folder. */
export function rosEnv(uri) {
  const home = tempDir('g2u-ros-');
  return { ROS_MASTER_URI: uri, ROS_HOME: home, ROS_LOG_DIR: home, PYTHONUNBUFFERED: '1' };
}

/** `roscore -p PORT` on a free port: {uri, port, core}. */
export async function startRoscore(port = null) {
  const p = port ?? await freeTcpPort();
  const uri = `http://127.0.0.1:${p}`;
  const core = await startRos('roscore', ['-p', String(p)], { env: rosEnv(uri), ready: /started core service \[\/rosout\]/ });
  return { uri, port: p, core };
}

/** The rospy vehicle in namespace `ns` (extra: ['--wrong-type'] ...). */
export function startVehicle(uri, ns = '/uav1', extra = []) {
  return startRos('/usr/bin/python3', [VEHICLE, ...extra, `__ns:=${ns}`], { env: { ...rosEnv(uri), ROS_NAMESPACE: ns }, ready: /^vehicle: ready/ });
}

/** The vehicle's lines without the "vehicle: " prefix. */
export const vehicleLines = (v) => v.lines().filter((l) => l.startsWith('vehicle: ')).map((l) => l.slice(9));

/** `g2u serve --uav ros:PROFILE --ros-master URI --ros-ns NS ...`. */
export function startRosConsole(uri, { profile = 'driver', ns = '/uav1', extra = [] } = {}) {
  return startServe(['--uav', `ros:${profile}`, '--ros-master', uri, '--ros-ns', ns, ...extra]);
}

/** Waits for the console's link to the vehicle (odometry flowing). */
export const waitLinked = (serve, ms = 15000) => waitFor('the ROS link up', async () => (await serve.state()).uav.link_ok === true, ms);
