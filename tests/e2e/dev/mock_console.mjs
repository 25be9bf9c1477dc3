// DEV MOCK ONLY: a stand-in for `g2u serve` to develop the dashboard pages before the real server
// exists. Speaks the shapes of docs/api.md (including the dashboard's proposed additions) with a
// made-up tilting hand. Never used by the real end-to-end test (tests/e2e/dashboard_e2e.mjs).
// Usage: node tests/e2e/dev/mock_console.mjs [--port 8080] [--web-root web/dist]
import { createServer } from 'node:http';
import { createHash } from 'node:crypto';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize } from 'node:path';

const arg = (name, def) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : def; };
const PORT = Number(arg('--port', 8080));
const ROOT = arg('--web-root', new URL('../../../web/dist', import.meta.url).pathname);
const t0 = Date.now();
const clients = new Set();
let ref = [0, 0, 0]; // reference angle offsets (fwd, right, yaw) after Reset pose
let hold_until = 0;
let armed = false;
const config = {
  mapping: { forward: { gain_m_s_per_deg: 0.08, deadzone_deg: 5, expo: 0.3 }, lateral: { gain_m_s_per_deg: 0.08, deadzone_deg: 5 },
    yaw: { gain_deg_s_per_deg: 1.5, deadzone_deg: 8 } },
  limits: { max_speed_m_s: 3, max_yaw_rate_deg_s: 60, max_climb_m_s: 1 },
  haptic: { speed_thresholds_m_s: [1.5, 2.5, 3.5], enabled: true },
  safety: { glove_stale_ms: 250, glove_lost_action: 'hold', glove_lost_ms: 2000 },
};
const steps = [
  { id: 'gyro_bias', title: 'Hold still', instruction: 'Lay the glove flat on the table and do not touch it.', pose: 'still', duration_s: 3, quality_label: 'residual gyro bias, deg/s' },
  { id: 'reference_pose', title: 'Reference pose', instruction: 'Hold the hand flat, palm down, fingers forward, at the height you will fly from.', pose: 'flat', duration_s: 2, quality_label: 'tilt spread, deg' },
  { id: 'fingers_open', title: 'Fingers open', instruction: 'Open the hand fully and keep it open.', pose: 'open', duration_s: 2, quality_label: 'flex spread, deg' },
  { id: 'fingers_closed', title: 'Close the fist', instruction: 'Close the fist firmly and hold it.', pose: 'fist', duration_s: 2, quality_label: 'flex range, deg' },
].map((s) => ({ ...s, status: 'pending', progress: 0, quality: null, reason: null }));
let refuse_once = true;
const profile = { name: 'default', saved_ms: null, dirty: false };
const sessions = [1, 2, 3].map((id) => ({ id, started_ms: t0 - (4 - id) * 3600e3, ended_ms: t0 - (4 - id) * 3600e3 + 95e3, duration_s: 95 - id * 10,
  glove_id: 'G2U-01', uav_link: id === 3 ? 'mavlink' : 'sim', distance_m: 20 + id * 7.5, max_speed_m_s: 1.2 + id * 0.6, haptic_warnings: id - 1,
  gestures: 3 * id, frames_lost: id * 4, interrupted: id === 2, notes: id === 1 ? 'first flight' : '' }));

function hand(t) {
  const fwd = 25 * Math.sin(t * 0.6) - ref[0], right = 15 * Math.sin(t * 0.9) - ref[1], yaw = 20 * Math.sin(t * 0.3) - ref[2];
  const d = Math.PI / 180;
  // q_rel = yaw(z) * pitch(y, fingertips down +) * roll(x, right side down +)
  const qz = [Math.cos(yaw * d / 2), 0, 0, Math.sin(yaw * d / 2)], qy = [Math.cos(fwd * d / 2), 0, Math.sin(fwd * d / 2), 0], qx = [Math.cos(right * d / 2), Math.sin(right * d / 2), 0, 0];
  const mul = (a, b) => [a[0]*b[0]-a[1]*b[1]-a[2]*b[2]-a[3]*b[3], a[0]*b[1]+a[1]*b[0]+a[2]*b[3]-a[3]*b[2], a[0]*b[2]-a[1]*b[3]+a[2]*b[0]+a[3]*b[1], a[0]*b[3]+a[1]*b[2]-a[2]*b[1]+a[3]*b[0]];
  return { fwd, right, yaw, q: mul(mul(qz, qy), qx) };
}

function state() {
  const t = (Date.now() - t0) / 1000;
  const h = hand(t);
  const held = Date.now() < hold_until;
  const vf = held ? 0 : Math.max(-3, Math.min(3, h.fwd * 0.12)), vr = held ? 0 : h.right * 0.08;
  const spd = Math.hypot(vf, vr);
  const level = [1.5, 2.5, 3.5].filter((x) => spd >= x).length;
  const flex = 40 + 40 * Math.sin(t * 0.5);
  return {
    type: 'state', t_ms: Date.now() - t0, session_id: 4,
    glove: { id: 'G2U-01', connected: true, stale: false, last_frame_age_ms: 4, rate_hz: 199.8, loss_pct: 0.1, battery_v: 3.92, frames: Math.round(t * 200), rejected: { malformed_json: 0, out_of_range: 1 }, other_gloves: [] },
    hand: { reference_set: true, q: h.q, q_rel: h.q, roll_deg: h.right, pitch_deg: -h.fwd, yaw_deg: 90 + h.yaw, tilt_forward_deg: h.fwd, tilt_right_deg: h.right, yaw_left_deg: h.yaw,
      rate_deg_s: [15 * 0.9 * Math.cos(t * 0.9), 25 * 0.6 * Math.cos(t * 0.6), 6 * Math.cos(t * 0.3)], quasi_static: false, finger_lock: t % 20 > 15,
      fingers: { thumb: { present: true, flex_deg: flex * 0.5, closure: flex / 160 }, index: { present: true, flex_deg: flex, closure: flex / 80 }, middle: { present: true, flex_deg: flex * 0.9, closure: flex / 90 } } },
    gesture: { gripper: 'open', last: { kind: 'altitude_up', t_ms: 2000 }, recognising: null },
    command: { forward_m_s: vf, right_m_s: vr, down_m_s: 0, yaw_rate_deg_s: -h.yaw * 1.5, altitude_target_m: 1.5, motion_enabled: !held },
    uav: { link: 'sim', link_ok: true, armed, mode: held ? 'HOLD' : 'SIM', landed: armed ? 'in_air' : 'on_ground', altitude_m: armed ? 1.5 : 0, ground_speed_m_s: spd,
      pos_ned_m: [0, 0, 0], vel_ned_m_s: [vf, vr, 0], roll_deg: 0, pitch_deg: 0, yaw_deg: 0, battery_v: 16.2, battery_pct: 88, gripper_closed: false },
    haptic: { level, intensity: level / 3, pattern: level ? 'pulse' : 'off', speed_thresholds_m_s: [1.5, 2.5, 3.5] },
    alarms: process.env.MOCK_ALARM ? [{ code: 'uav_link_lost', message: 'no telemetry for 1.2 s', since_ms: 1000 }] : [],
    health: { setpoint_rate_hz: 50, ws_clients: clients.size },
  };
}

function series(id, names, max_points) {
  const s = sessions.find((x) => x.id === id);
  const n = Math.min(max_points || 1000, 1500), out = { t_s: [], series: {}, downsampled: true };
  names.forEach((k) => (out.series[k] = []));
  for (let i = 0; i < n; i++) {
    const t = (i / (n - 1)) * s.duration_s; out.t_s.push(t);
    const v = { 'hand.tilt_forward_deg': 25 * Math.sin(t * 0.6), 'hand.tilt_right_deg': 15 * Math.sin(t * 0.9), 'hand.yaw_left_deg': 20 * Math.sin(t * 0.3),
      'hand.rate_x_deg_s': 13.5 * Math.cos(t * 0.9), 'hand.rate_y_deg_s': 15 * Math.cos(t * 0.6), 'hand.rate_z_deg_s': 6 * Math.cos(t * 0.3),
      'uav.vel_forward_m_s': 3 * Math.sin(t * 0.6 - 0.3), 'uav.vel_right_m_s': 1.2 * Math.sin(t * 0.9 - 0.3), 'uav.ground_speed_m_s': Math.hypot(3 * Math.sin(t * 0.6 - 0.3), 1.2 * Math.sin(t * 0.9 - 0.3)),
      'command.forward_m_s': 3 * Math.sin(t * 0.6), 'command.right_m_s': 1.2 * Math.sin(t * 0.9), 'haptic.level': Math.abs(3 * Math.sin(t * 0.6 - 0.3)) > 2.5 ? 2 : Math.abs(3 * Math.sin(t * 0.6 - 0.3)) > 1.5 ? 1 : 0,
      'uav.pos_n_m': 8 * Math.sin(t * 0.1), 'uav.pos_e_m': 5 * Math.sin(t * 0.2), 'uav.pos_d_m': -1.5 - 0.5 * Math.sin(t * 0.05) };
    names.forEach((k) => out.series[k].push(k in v ? v[k] : null));
  }
  return out;
}

const json = (res, code, body) => { res.writeHead(code, { 'Content-Type': 'application/json' }); res.end(body === undefined ? '' : JSON.stringify(body)); };
const err = (res, code, c, message, field) => json(res, code, { error: { code: c, message, ...(field ? { field } : {}) } });
const body_of = (req) => new Promise((r) => { let b = ''; req.on('data', (c) => (b += c)); req.on('end', () => { try { r(b ? JSON.parse(b) : {}); } catch { r(null); } }); });
const broadcast = (msg) => { for (const c of clients) send(c, JSON.stringify(msg)); };

function run_step(s) {
  s.status = 'running'; s.progress = 0; s.reason = null;
  const t_start = Date.now();
  const timer = setInterval(() => {
    s.progress = Math.min(1, (Date.now() - t_start) / (s.duration_s * 1000));
    if (s.id === 'reference_pose' && refuse_once && s.progress > 0.5) {
      refuse_once = false; clearInterval(timer); s.status = 'refused'; s.reason = 'the hand moved (tilt spread 9.5 deg > 3 deg)';
      broadcast({ type: 'event', kind: 'calibration', t_ms: Date.now() - t0, step: s.id, status: 'refused', progress: s.progress, quality: 9.5, reason: s.reason });
      return;
    }
    if (s.progress >= 1) { clearInterval(timer); s.status = 'done'; s.quality = 0.02; profile.dirty = true; }
    broadcast({ type: 'event', kind: 'calibration', t_ms: Date.now() - t0, step: s.id, status: s.status, progress: s.progress, quality: s.quality, reason: null });
  }, 100);
}

async function api(req, res, url) {
  const p = url.pathname, m = req.method;
  if (m === 'GET' && p === '/api/state') return json(res, 200, state());
  if (m === 'GET' && p === '/api/info') return json(res, 200, { version: 'mock', mock: true });
  if (m === 'POST' && p === '/api/pose/reset') { const h = hand((Date.now() - t0) / 1000); ref = [ref[0] + h.fwd, ref[1] + h.right, ref[2] + h.yaw]; return json(res, 200, { ok: true }); }
  if (m === 'POST' && p === '/api/uav/hold') { hold_until = Date.now() + 3000; return json(res, 200, { ok: true }); }
  if (m === 'POST' && p === '/api/uav/arm') { armed = true; return json(res, 200, { ok: true }); }
  if (m === 'POST' && p === '/api/uav/disarm') { armed = false; return json(res, 200, { ok: true }); }
  if (m === 'POST' && /^\/api\/uav\/(takeoff|land)$/.test(p)) return json(res, 200, { ok: true });
  if (m === 'GET' && p === '/api/config') return json(res, 200, config);
  if (m === 'PUT' && p === '/api/config') {
    const b = await body_of(req);
    const th = b?.haptic?.speed_thresholds_m_s;
    if (!Array.isArray(th) || th.some((v, i) => i && v <= th[i - 1])) return err(res, 400, 'invalid_field', 'speed_thresholds_m_s must be increasing', 'haptic.speed_thresholds_m_s');
    if (!(b.limits?.max_speed_m_s > 0 && b.limits.max_speed_m_s <= 10)) return err(res, 400, 'invalid_field', 'max_speed_m_s must be in (0, 10]', 'limits.max_speed_m_s');
    Object.assign(config, b); return json(res, 200, config);
  }
  if (m === 'GET' && p === '/api/calibration') return json(res, 200, { steps, profile, complete: steps.every((s) => s.status === 'done') });
  let mm = p.match(/^\/api\/calibration\/(\w+)\/start$/);
  if (m === 'POST' && mm) { const s = steps.find((x) => x.id === mm[1]); if (!s) return err(res, 404, 'not_found', 'no such step'); run_step(s); return json(res, 202, { step: s }); }
  if (m === 'POST' && p === '/api/calibration/save') { profile.saved_ms = Date.now(); profile.dirty = false; return json(res, 200, { ok: true, profile }); }
  if (m === 'GET' && p === '/api/sessions') return json(res, 200, { sessions });
  mm = p.match(/^\/api\/sessions\/(\d+)(\/series|\/export\.csv)?$/);
  if (mm) {
    const id = Number(mm[1]), s = sessions.find((x) => x.id === id);
    if (!s) return err(res, 404, 'not_found', `no session ${id}`);
    if (mm[2] === '/series') return json(res, 200, series(id, (url.searchParams.get('names') || '').split(',').filter(Boolean), Number(url.searchParams.get('max_points'))));
    if (mm[2] === '/export.csv') { res.writeHead(200, { 'Content-Type': 'text/csv' }); return res.end('t_s,x\n0,0\n'); }
    if (m === 'GET') return json(res, 200, { ...s, series_names: [], events: [{ t_s: 12, kind: 'gesture', gesture: 'gripper_close' }, { t_s: 30, kind: 'haptic', level: 2, intensity: 0.7 }, { t_s: 33, kind: 'haptic', level: 0 }],
      world: { name: 'courtyard', obstacles: [{ kind: 'box', center_ned_m: [4, -3, -1], size_m: [2, 1, 2] }, { kind: 'cylinder', center_ned_m: [-3, 4, -1.5], radius_m: 0.6, height_m: 3 }] } });
    if (m === 'PUT') { const b = await body_of(req); s.notes = String(b?.notes ?? ''); return json(res, 200, s); }
    if (m === 'DELETE') { sessions.splice(sessions.indexOf(s), 1); res.writeHead(204); return res.end(); }
  }
  return err(res, 404, 'not_found', `no route ${m} ${p}`);
}

const TYPES = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.css': 'text/css', '.svg': 'image/svg+xml' };
const server = createServer(async (req, res) => {
  const url = new URL(req.url, 'http://x');
  if (url.pathname.startsWith('/api/')) return api(req, res, url);
  const rel = url.pathname === '/' ? 'index.html' : normalize(url.pathname).replace(/^\/+/, '');
  try { const data = await readFile(join(ROOT, rel)); res.writeHead(200, { 'Content-Type': TYPES[extname(rel)] || 'application/octet-stream' }); res.end(data); }
  catch { res.writeHead(404); res.end('not found'); }
});

// minimal RFC 6455 server side: handshake, unmasked text frames out, close on any client frame of opcode 8
function send(sock, text) {
  const data = Buffer.from(text); const n = data.length;
  const head = n < 126 ? Buffer.from([0x81, n]) : n < 65536 ? Buffer.from([0x81, 126, n >> 8, n & 255]) : (() => { const b = Buffer.alloc(10); b[0] = 0x81; b[1] = 127; b.writeBigUInt64BE(BigInt(n), 2); return b; })();
  sock.write(Buffer.concat([head, data]));
}
server.on('upgrade', (req, sock) => {
  if (!req.url.startsWith('/ws')) return sock.destroy();
  const accept = createHash('sha1').update(req.headers['sec-websocket-key'] + '258EAFA5-E914-47DA-95CA-C5AB0DC85B11').digest('base64');
  sock.write(`HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Accept: ${accept}\r\n\r\n`);
  clients.add(sock);
  sock.on('data', (b) => { if ((b[0] & 0x0f) === 8) sock.end(); });
  sock.on('close', () => clients.delete(sock));
  sock.on('error', () => clients.delete(sock));
});
setInterval(() => broadcast(state()), 33);
server.listen(PORT, '127.0.0.1', () => console.log(`DEV MOCK console on http://127.0.0.1:${server.address().port} (web root ${ROOT})`));
