// Helpers for the MAVLink system tests: g2u serve on a MAVLink UDP port with g2u drone-sim as the
// autopilot (PX4 SITL style: the console listens, drone-sim sends with udpout), and the steps an
// operator takes (Reset pose, Arm, Takeoff) until the drone flies in OFFBOARD.
import dgram from 'node:dgram';
import { start, startServe, waitFor } from './lib.mjs';

/** A UDP port that was free a moment ago (bind port 0, read it, close). */
export async function freeUdpPort() {
  const s = dgram.createSocket('udp4');
  await new Promise((r) => s.bind(0, '127.0.0.1', r));
  const { port } = s.address();
  await new Promise((r) => s.close(r));
  return port;
}

/** `g2u drone-sim --mavlink udpout://127.0.0.1:PORT` (ready once its start line is printed). */
export function startDroneSim(port, extra = []) {
  return start(['drone-sim', '--mavlink', `udpout://127.0.0.1:${port}`, ...extra], { ready: /^drone-sim: sending / });
}

/**
 * `g2u serve --uav mavlink:udp://127.0.0.1:PORT` on a free port, with drone-sim connected
 * (droneArgs: e.g. ['--autopilot', 'ardupilot']).
 */
export async function startMavlinkConsole(serveArgs = [], { droneArgs = [] } = {}) {
  const mavPort = await freeUdpPort();
  const serve = await startServe(['--uav', `mavlink:udp://127.0.0.1:${mavPort}`, ...serveArgs]);
  const drone = await startDroneSim(mavPort, droneArgs);
  await waitConnected(serve, drone);
  return { serve, drone, mavPort };
}

/**
 * Both directions up: the console hears drone-sim (link_ok) and drone-sim has had the console's
 * HEARTBEAT (PX4 refuses to arm without a GCS; the console's 1 Hz heartbeat reaches a peer that
 * spoke first up to 1 s after the link came up).
 */
export async function waitConnected(serve, drone) {
  await waitFor('the console to hear drone-sim', async () => (await serve.state()).uav.link_ok === true, 10000);
  await waitFor('drone-sim to hear the console', () => droneLines(drone).includes('gcs connected'), 5000);
}

/** The lines drone-sim printed after its start line, without the "drone-sim: " prefix. */
export const droneLines = (drone) => drone.lines().filter((l) => l.startsWith('drone-sim: ')).map((l) => l.slice(11));

/** The last "mode X" drone-sim printed. */
export function droneMode(drone) {
  const modes = droneLines(drone).filter((l) => l.startsWith('mode ')).map((l) => l.slice(5));
  return modes.length ? modes[modes.length - 1] : null;
}

/** Forward and right body-frame speed of the drone from /api/state (NED velocity rotated by yaw). */
export function bodyVelocity(st) {
  const [vn, ve] = st.uav.vel_ned_m_s;
  const yaw = (st.uav.yaw_deg * Math.PI) / 180;
  return { forward: vn * Math.cos(yaw) + ve * Math.sin(yaw), right: -vn * Math.sin(yaw) + ve * Math.cos(yaw) };
}

/**
 * Operator steps with a streaming glove: Reset pose, Arm (the console engages OFFBOARD once its
 * setpoints have streamed 1 s), Takeoff to altM (PX4 AUTO.TAKEOFF then AUTO.LOITER; the console
 * hands control back to OFFBOARD in the air). Resolves with the state once flying in OFFBOARD.
 */
export async function armAndTakeoff(serve, drone, altM = 2.5, { resetPose = true } = {}) {
  await waitFor('a fresh glove', async () => {
    const st = await serve.state();
    return st.glove.connected && !st.glove.stale;
  }, 10000);
  if (resetPose) {
    const r = await serve.post('/api/pose/reset');
    if (r.status >= 300) throw new Error(`reset pose: ${r.status} ${r.text}`);
  }
  await waitFor('a reference pose', async () => (await serve.state()).hand.reference_set === true, 5000);
  const arm = await serve.post('/api/uav/arm');
  if (arm.status >= 300) throw new Error(`arm: ${arm.status} ${arm.text}`);
  await waitFor('armed in OFFBOARD', async () => {
    const st = await serve.state();
    return st.uav.armed && st.uav.mode === 'OFFBOARD' && droneMode(drone) === 'OFFBOARD';
  }, 10000);
  const takeoff = await serve.post('/api/uav/takeoff', { alt_m: altM });
  if (takeoff.status >= 300) throw new Error(`takeoff: ${takeoff.status} ${takeoff.text}`);
  return waitFor('in the air in OFFBOARD', async () => {
    const st = await serve.state();
    return st.uav.landed === 'in_air' && st.uav.mode === 'OFFBOARD' && droneMode(drone) === 'OFFBOARD' &&
      st.command.motion_enabled ? st : null;
  }, 15000);
}

/**
 * A glove-sim scenario (pass as --scenario FILE): keyframes [t_s, pitch_deg, roll_deg, fingers],
 * linear in between. The gyro bias is zero: with glove-sim's default 1 deg/s bias sigma the
 * console's heading drifts ~1 deg/s while the hand is tilted (zero-back only corrects at rest),
 * which would yaw the drone and engage Finger Lock; that is the estimator's business, not the link's.
 */
export function timeline(frames, { loop = false } = {}) {
  return {
    description: 'mavlink system test timeline',
    interpolation: 'linear',
    sensor: { gyr_bias_sigma_dps: 0, gyr_bias_walk_dps_rts: 0 },
    loop,
    duration_s: frames[frames.length - 1][0],
    keyframes: frames.map(([t, pitch, roll, fingers]) => ({
      t_s: t, pitch_deg: pitch, roll_deg: roll, yaw_deg: 0, fingers: { all: fingers },
    })),
  };
}
