// Console latency with real processes over loopback (run by scripts/bench-latency; not a ctest).
//
// 1. Glove datagram in -> setpoint datagram out: a fake glove (protocol v1, 200 Hz, the pitch
//    changing every frame so every frame changes the setpoint) and a fake PX4 autopilot (MAVLink v2
//    HEARTBEAT armed in OFFBOARD, EXTENDED_SYS_STATE in air, LOCAL_POSITION_NED at 50 Hz; parses
//    SET_POSITION_TARGET_LOCAL_NED) around `g2u serve --uav mavlink:udp://...` with 3 WebSocket
//    clients connected. A setpoint whose velocity differs from the previous one is matched to the
//    latest glove frame sent before it arrived (frames are 5 ms apart; the latency is far below).
//    Also the console's CPU (utime + stime from /proc/PID/stat) over the run.
// 2. Telemetry past a speed threshold -> haptic datagram to the glove: the fake autopilot steps
//    LOCAL_POSITION_NED vx 0.5 -> 2.0 -> 3.0 -> 4.0 m/s (past 1.5, 2.5, 3.5) and back; each step is
//    matched to the first haptic datagram of the new level.
//
// 3. The floor: with --relay PATH (build/tests/g2u_udp_relay) the same glove, autopilot and
//    matching run first against a bare UDP relay that answers each glove datagram with a setpoint
//    and each speed change with a haptic datagram (no pipeline, no recording, no WebSocket hub:
//    the 3 clients connect to the console only), then against the console, and the last line is
//    the ratio console/relay of both paths' p50 and p99.
//
// usage: node tests/bench/latency_bench.mjs --g2u build/server/g2u [--relay PATH] [--seconds 20] [--no-record]
import { spawn, execSync } from 'node:child_process';
import dgram from 'node:dgram';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import WebSocket from '../system/node_modules/ws/wrapper.mjs';

const arg = (name, def) => {
  const i = process.argv.indexOf(name);
  return i >= 0 ? process.argv[i + 1] : def;
};
const G2U = arg('--g2u', process.env.G2U_BINARY);
const SECONDS = Number(arg('--seconds', '20'));
const RECORD = !process.argv.includes('--no-record');
const RELAY = arg('--relay', '');
if (RELAY && !fs.existsSync(RELAY)) {
  console.error(`latency_bench: no relay binary at ${RELAY}`);
  process.exit(2);
}
if (!G2U || !fs.existsSync(G2U)) {
  console.error('latency_bench: --g2u PATH (the g2u binary) is required');
  process.exit(2);
}
const now = () => process.hrtime.bigint();
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// ---- MAVLink v2, just enough -------------------------------------------------------------------
function crc16(bytes, extra) {
  let crc = 0xffff;
  const acc = (b) => {
    let t = (b ^ (crc & 0xff)) & 0xff;
    t = (t ^ (t << 4)) & 0xff;
    crc = ((crc >> 8) ^ (t << 8) ^ (t << 3) ^ (t >> 4)) & 0xffff;
  };
  for (const b of bytes) acc(b);
  acc(extra);
  return crc;
}
let mavSeq = 0;
function frame(msgid, crcExtra, payload) {
  const f = Buffer.alloc(10 + payload.length + 2);
  f[0] = 0xfd; f[1] = payload.length; f[4] = mavSeq++ & 0xff; f[5] = 1; f[6] = 1;
  f[7] = msgid & 0xff; f[8] = (msgid >> 8) & 0xff; f[9] = (msgid >> 16) & 0xff;
  payload.copy(f, 10);
  f.writeUInt16LE(crc16(f.subarray(1, 10 + payload.length), crcExtra), 10 + payload.length);
  return f;
}
function heartbeat() {
  const p = Buffer.alloc(9);
  p.writeUInt32LE(0x00060000, 0); // PX4 OFFBOARD
  p[4] = 2; p[5] = 12; p[6] = 1 | 128; p[7] = 4; p[8] = 3; // quadrotor, PX4, custom|armed, active
  return frame(0, 50, p);
}
function extendedSysState() { return frame(245, 130, Buffer.from([0, 2])); } // in air
function localPosition(t_ms, vx) {
  const p = Buffer.alloc(28);
  p.writeUInt32LE(t_ms >>> 0, 0);
  p.writeFloatLE(-2.0, 12); // z: 2 m up
  p.writeFloatLE(vx, 16);
  return frame(32, 185, p);
}
/** SET_POSITION_TARGET_LOCAL_NED frames (id 84) in a datagram -> [{vx, vy, vz, yaw_rate}]. */
function setpoints(buf) {
  const out = [];
  for (let i = 0; i + 12 <= buf.length;) {
    if (buf[i] !== 0xfd) { i++; continue; }
    const len = buf[i + 1];
    const id = buf[i + 7] | (buf[i + 8] << 8) | (buf[i + 9] << 16);
    if (id === 84) {
      const p = Buffer.alloc(53);
      buf.copy(p, 0, i + 10, i + 10 + len); // zero-filled after truncation
      out.push({ key: `${p.readFloatLE(16)}|${p.readFloatLE(20)}|${p.readFloatLE(24)}|${p.readFloatLE(44)}`, vx: p.readFloatLE(16) });
    }
    i += 12 + len;
  }
  return out;
}

// ---- glove protocol v1 --------------------------------------------------------------------------
const RATE_HZ = 200;
function gloveFrame(k, pitchDeg, pitchRateDegS) {
  const th = (pitchDeg * Math.PI) / 180;
  // Hand pitched fingertips-down by th about y: gravity in the hand frame is (-sin th, 0, cos th).
  return Buffer.from(JSON.stringify({
    v: 1, glove: 'BENCH', seq: k, t_us: 1_000_000 + Math.round((k * 1e6) / RATE_HZ),
    imu: { wrist: { acc: [-Math.sin(th), 0, Math.cos(th)], gyr: [0, pitchRateDegS, 0] } }, bat_v: 3.9, btn: 0,
  }));
}
/** Pitch of frame k: flat for the first second, then a triangle 10..25 deg with a 2 s period. */
function pitchOf(k) {
  const t = k / RATE_HZ - 1;
  if (t < 0) return [0, 0];
  const ph = (t % 2) / 2;
  const slope = 15 / 1; // deg/s
  return ph < 0.5 ? [10 + 30 * ph, slope] : [25 - 30 * (ph - 0.5), -slope];
}

// ---- processes ------------------------------------------------------------------------------------
async function freePort() {
  const s = dgram.createSocket('udp4');
  await new Promise((r) => s.bind(0, '127.0.0.1', r));
  const p = s.address().port;
  await new Promise((r) => s.close(r));
  return p;
}
function startServe(mavPort, dataDir) {
  const args = ['serve', '--http', '127.0.0.1:0', '--glove', 'udp://127.0.0.1:0', '--data-dir', dataDir,
    '--uav', `mavlink:udp://127.0.0.1:${mavPort}`];
  if (!RECORD) args.push('--no-record');
  const proc = spawn(G2U, args, { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    let buf = '';
    proc.stdout.on('data', (d) => {
      buf += d.toString();
      const m = buf.match(/listening http=http:\/\/127\.0\.0\.1:(\d+) ws=(\d+) glove=udp:\/\/[^:]+:(\d+)/);
      if (m) resolve({ proc, http: Number(m[1]), ws: Number(m[2]), glove: Number(m[3]) });
    });
    proc.on('exit', (c) => reject(new Error(`g2u serve exited ${c}`)));
  });
}
function startRelay(mavPort) {
  const proc = spawn(RELAY, ['--mavlink', String(mavPort)], { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    let buf = '';
    proc.stdout.on('data', (d) => {
      buf += d.toString();
      const m = buf.match(/relay: listening glove=udp:\/\/[^:]+:(\d+)/);
      if (m) resolve({ proc, glove: Number(m[1]) });
    });
    proc.on('exit', (c) => reject(new Error(`relay exited ${c}`)));
  });
}
const CLK_TCK = Number(execSync('getconf CLK_TCK').toString().trim()) || 100;
function cpuTicks(pid) {
  const f = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
  const rest = f.slice(f.lastIndexOf(')') + 2).split(' ');
  return Number(rest[11]) + Number(rest[12]); // fields 14 utime, 15 stime
}
function percentile(sorted, q) {
  if (!sorted.length) return NaN;
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
}
const fmt = (ns) => (Number(ns) / 1000).toFixed(0);

/** One run against the console (relay false) or the relay: both paths' latencies, printed. */
async function measure(relay) {
  const name = relay ? 'relay' : 'console';
  const dataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'g2u-bench-'));
  const mavPort = await freePort();
  const serve = relay ? await startRelay(mavPort) : await startServe(mavPort, dataDir);
  const api = (method, route) => fetch(`http://127.0.0.1:${serve.http}${route}`, { method, body: method === 'POST' ? '' : undefined }).then((r) => r.json());
  const result = {};
  try {
    // Fake autopilot.
    const ap = dgram.createSocket('udp4');
    await new Promise((r) => ap.bind(0, '127.0.0.1', r));
    let vxTelemetry = 0.5;
    const apStart = Date.now();
    const sendAp = (b) => ap.send(b, mavPort, '127.0.0.1');
    const hb = setInterval(() => { sendAp(heartbeat()); sendAp(extendedSysState()); }, 1000);
    let lpnTimer = setInterval(() => sendAp(localPosition(Date.now() - apStart, vxTelemetry)), 20);
    sendAp(heartbeat()); sendAp(extendedSysState());
    const setpointLog = []; // {at, key}
    ap.on('message', (msg) => {
      const at = now();
      for (const s of setpoints(msg)) setpointLog.push({ at, key: s.key, vx: s.vx });
    });

    // Fake glove.
    const glove = dgram.createSocket('udp4');
    await new Promise((r) => glove.bind(0, '127.0.0.1', r));
    const hapticLog = []; // {at, level}
    glove.on('message', (msg) => {
      const at = now();
      try { hapticLog.push({ at, level: JSON.parse(msg.toString()).level }); } catch { /* ignore */ }
    });
    const sent = []; // {k, at}
    let k = 0;
    let running = true;
    const t0 = Date.now();
    const gloveLoop = (async () => {
      while (running) {
        const due = t0 + (k * 1000) / RATE_HZ;
        const wait = due - Date.now();
        if (wait > 0) await sleep(wait);
        const [p, rate] = pitchOf(k);
        const d = gloveFrame(k, p, rate);
        sent.push({ k, at: now() });
        glove.send(d, serve.glove, '127.0.0.1');
        k++;
      }
    })();

    // 3 WebSocket clients (the console's; the relay has none).
    const clients = [];
    const wsBytes = [0, 0, 0];
    for (let i = 0; i < (relay ? 0 : 3); i++) {
      const ws = new WebSocket(`ws://127.0.0.1:${serve.ws}/ws`);
      ws.on('message', (d) => { wsBytes[i] += d.length; });
      await new Promise((r, j) => { ws.once('open', r); ws.once('error', j); });
      clients.push(ws);
    }
    // Reference pose once the flat hand has settled (frames 0..199 are flat).
    await sleep(700);
    if (!relay) await api('POST', '/api/pose/reset');
    await sleep(1500);
    let st = relay ? null : await api('GET', '/api/state');
    if (st && !st.command.motion_enabled) throw new Error(`motion not enabled: ${JSON.stringify({ uav: st.uav, alarms: st.alarms, hand: st.hand.reference_set })}`);

    // ---- 1. glove -> setpoint ----
    const from = now();
    const sentFrom = sent.length;
    const logFrom = setpointLog.length;
    const cpu0 = cpuTicks(serve.proc.pid);
    const wall0 = now();
    await sleep(SECONDS * 1000);
    const cpu1 = cpuTicks(serve.proc.pid);
    const wall1 = now();
    const frames = sent.slice(sentFrom);
    const sps = setpointLog.slice(logFrom);
    const lat = [];
    let prevKey = setpointLog[logFrom - 1]?.key;
    let fi = 0;
    const matched = new Set();
    for (const s of sps) {
      const changed = s.key !== prevKey;
      prevKey = s.key;
      if (!changed) continue;
      while (fi + 1 < frames.length && frames[fi + 1].at <= s.at) fi++;
      if (frames[fi].at > s.at || matched.has(fi)) continue; // a change not caused by a new frame
      matched.add(fi);
      lat.push(s.at - frames[fi].at);
    }
    lat.sort((a, b) => (a < b ? -1 : a > b ? 1 : 0));
    const cpuPct = ((cpu1 - cpu0) / CLK_TCK) / (Number(wall1 - wall0) / 1e9) * 100;
    st = relay ? null : await api('GET', '/api/state');
    const elapsed = Number(now() - from) / 1e9;
    console.log(`[${name}] glove -> setpoint over loopback: ${frames.length} glove frames in ${elapsed.toFixed(1)} s (${(frames.length / elapsed).toFixed(1)} Hz), ` +
      `${sps.length} setpoints, ${lat.length} matched to their frame` +
      (st ? `, ${st.health.ws_clients} WebSocket clients (${wsBytes.map((b) => (b / 1024).toFixed(0)).join('/')} KiB received)` : ''));
    console.log(`  latency us: p50 ${fmt(percentile(lat, 0.5))}  p99 ${fmt(percentile(lat, 0.99))}  max ${fmt(lat[lat.length - 1])}  (target p99 < 1000)`);
    console.log(`  ${name} CPU: ${cpuPct.toFixed(1)} % of one core (utime+stime ${(cpu1 - cpu0)} ticks at ${CLK_TCK} Hz; target < 10 %)`);
    if (st) console.log(`  console's own glove_to_setpoint_us: p50 ${st.health.glove_to_setpoint_us.p50} p99 ${st.health.glove_to_setpoint_us.p99}; pipeline_latency_us p50 ${st.health.pipeline_latency_us.p50} p99 ${st.health.pipeline_latency_us.p99}; recording ${RECORD ? 'on' : 'off'}`);
    result.setpoint = { p50: percentile(lat, 0.5), p99: percentile(lat, 0.99) };

    // ---- 2. telemetry -> haptic ----
    clearInterval(lpnTimer);
    lpnTimer = null;
    const steps = []; // {at, level}
    const cycles = Math.max(10, Math.round(SECONDS * 2));
    for (let c = 0; c < cycles; c++) {
      for (const [vx, level] of [[2.0, 1], [3.0, 2], [4.0, 3]]) {
        vxTelemetry = vx;
        steps.push({ at: now(), level, idx: hapticLog.length });
        sendAp(localPosition(Date.now() - apStart, vx));
        await sleep(60);
        sendAp(localPosition(Date.now() - apStart, vx)); // keep telemetry fresh
        await sleep(60);
      }
      vxTelemetry = 0.5;
      for (let i = 0; i < 25; i++) { sendAp(localPosition(Date.now() - apStart, 0.5)); await sleep(20); }
    }
    const hl = [];
    let misses = 0;
    for (const s of steps) {
      const h = hapticLog.slice(s.idx).find((x) => x.level === s.level && x.at >= s.at);
      if (!h) { misses++; continue; }
      hl.push(h.at - s.at);
    }
    hl.sort((a, b) => (a < b ? -1 : a > b ? 1 : 0));
    console.log(`[${name}] telemetry past a threshold -> haptic datagram: ${steps.length} steps (1.5 / 2.5 / 3.5 m/s), ${hl.length} matched, ${misses} without a haptic of the new level`);
    console.log(`  latency us: p50 ${fmt(percentile(hl, 0.5))}  p99 ${fmt(percentile(hl, 0.99))}  max ${fmt(hl[hl.length - 1])}  (target p99 < 1000)`);
    result.haptic = { p50: percentile(hl, 0.5), p99: percentile(hl, 0.99) };

    running = false;
    await gloveLoop;
    clearInterval(hb);
    for (const c of clients) c.close();
    glove.close();
    ap.close();
  } finally {
    serve.proc.kill('SIGTERM');
    await new Promise((r) => serve.proc.once('exit', r));
    fs.rmSync(dataDir, { recursive: true, force: true });
  }
  return result;
}

async function main() {
  const floor = RELAY ? await measure(true) : null;
  const console_ = await measure(false);
  if (!floor) return;
  const r = (a, b) => (Number(a) / Number(b)).toFixed(2);
  console.log(`ratio console/relay: glove->setpoint p50 ${r(console_.setpoint.p50, floor.setpoint.p50)} p99 ${r(console_.setpoint.p99, floor.setpoint.p99)}; ` +
    `telemetry->haptic p50 ${r(console_.haptic.p50, floor.haptic.p50)} p99 ${r(console_.haptic.p99, floor.haptic.p99)}`);
}

main().then(() => process.exit(0), (e) => { console.error(`latency_bench: ${e.stack || e}`); process.exit(1); });
