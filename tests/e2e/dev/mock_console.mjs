// DEV MOCK ONLY: a stand-in for `g2u serve` to develop the dashboard pages before the real server
// exists. Speaks the shapes the real console serves (docs/api.md "The state snapshot" and docs/openapi.json: bare
// sessions array, store series names, calibration steps with required/quality_unit/reason/detail,
// config 422) with a made-up tilting hand, and a mock autopilot: its STATUSTEXT log
// (autopilot_messages, `autopilot` events), the preflight checklist, actions answered after the
// vehicle's answer (200 accepted, 409 arm_refused, 422 takeoff_refused) and a takeoff with
// progress (uav.flight_phase, uav.takeoff). Its script: the autopilot boots with a pre-arm warning
// and is not ready (NO-GO); the first Arm is refused with the autopilot's reason; 3 s later the
// estimator, home and pre-arm checks pass, and with a reference pose it is GO (not armed is
// `unknown`, which does not block, as in server/app/preflight.cpp); Takeoff needs Arm as well.
// The real server is the contract: when the two differ, fix this file. Never used by the real
// end-to-end test (tests/e2e/dashboard_e2e.mjs); start a fresh mock for each dev run of it.
// MOCK_OLD_CONSOLE=1: a console from before the checklist (no preflight, flight phase or autopilot
// messages; actions answered 202 at once, the arm never refused), for the page's fallbacks.
// Usage: node tests/e2e/dev/mock_console.mjs [--port 8080] [--web-root web/dist]
import { createServer } from 'node:http';
import { createHash } from 'node:crypto';
import { readFile } from 'node:fs/promises';
import { extname, join, normalize } from 'node:path';

const OLD = !!process.env.MOCK_OLD_CONSOLE;
const arg = (name, def) => { const i = process.argv.indexOf(name); return i > 0 ? process.argv[i + 1] : def; };
const PORT = Number(arg('--port', 8080));
const ROOT = arg('--web-root', new URL('../../../web/dist', import.meta.url).pathname);
const t0 = Date.now();
const clients = new Set();
let ref = [0, 0, 0]; // reference angle offsets (fwd, right, yaw) after Reset pose
let hold_until = 0;
let armed = false;
let ref_set = false; // until the first Reset pose
// the mock vehicle, moved by tick(): altitude, position, flight phase, takeoff progress
const veh = { alt_m: 0, pos: [0, 0, 0], phase: 'ground', takeoff: { state: 'none', target_m: 0, detail: '' } };
let ap_ready_at = Infinity; // console ms from which the autopilot's checks pass (3 s after the first refused arm)
let ap_ready_said = false;
const SEVERITY = ['emergency', 'alert', 'critical', 'error', 'warning', 'notice', 'info', 'debug'];
const ap_messages = []; // the last 20, as the snapshot carries them
const now_ms = () => Date.now() - t0;
const ap_ready = () => now_ms() >= ap_ready_at;
const config = {
  mapping: { forward: { gain_m_s_per_deg: 0.08, deadzone_deg: 5, expo: 0.3 }, lateral: { gain_m_s_per_deg: 0.08, deadzone_deg: 5 },
    yaw: { gain_deg_s_per_deg: 1.5, deadzone_deg: 8 } },
  limits: { max_speed_m_s: 3, max_yaw_rate_deg_s: 60, max_climb_m_s: 1 },
  haptics: { speed_thresholds_m_s: [1.5, 2.5, 3.5], hysteresis_m_s: 0.2 },
  safety: { glove_stale_ms: 250, glove_lost_action: 'hold', glove_lost_ms: 2000 },
};
// Steps in the shape of GET /api/calibration on the real console (server/app/calibration_wizard.cpp).
const steps = [
  { id: 'gyro_bias', title: 'Hold still', instruction: 'Rest the hand flat on the table, palm down, and keep it completely still.', duration_s: 3, required: true, quality_unit: 'deg/s' },
  { id: 'neutral_pose', title: 'Neutral pose', instruction: 'Hold the hand in your relaxed flying pose: flat, fingers open, pointing ahead. Keep it there.', duration_s: 2, required: true, quality_unit: 'deg' },
  { id: 'magnetometer', title: 'Turn the hand', instruction: 'Slowly turn the hand in every direction (figure eights, palm up and down).', duration_s: 4, required: false, quality_unit: 'uT' },
  { id: 'fingers_open', title: 'Fingers open', instruction: 'Open the hand fully and hold it open.', duration_s: 2, required: true, quality_unit: 'deg' },
  { id: 'fingers_closed', title: 'Fingers closed', instruction: 'Close the fingers into a loose fist and hold.', duration_s: 2, required: true, quality_unit: 'deg' },
].map((s) => ({ ...s, status: 'pending', progress: 0 }));
let refuse_once = true;
const missing = () => steps.filter((s) => s.required && s.status !== 'done').map((s) => s.id).join(', ');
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

// A STATUSTEXT from the mock autopilot: into the snapshot's list and out as an `autopilot` event.
function ap_say(severity, text) {
  if (OLD) return;
  const m = { t_ms: now_ms(), severity, severity_name: SEVERITY[severity], text };
  ap_messages.push(m);
  if (ap_messages.length > 20) ap_messages.shift();
  broadcast({ type: 'event', kind: 'autopilot', ...m });
}
setTimeout(() => ap_say(6, 'mock PX4 v1.14 ready for GCS'), 300);
setTimeout(() => ap_say(4, 'PreArm: Need Position Estimate'), 800);

function preflight() {
  const ready = ap_ready();
  const item = (id, label, state, detail) => ({ id, label, state, detail });
  const items = [
    item('glove_fresh', 'Glove streaming', 'ok', '199.8 Hz'),
    item('glove_calibrated', 'Glove calibrated', 'ok', 'operator profile loaded'),
    item('reference_set', 'Reference pose set', ref_set ? 'ok' : 'fail', ref_set ? 'set' : 'press Reset pose with the hand in its neutral pose'),
    item('uav_link', 'UAV link', 'ok', 'PX4 sys 1 comp 1'),
    item('prearm', 'Autopilot pre-arm checks', ready ? 'ok' : 'fail', ready ? 'passed' : 'PreArm: Need Position Estimate'),
    item('estimator', 'Position estimate', ready ? 'ok' : 'unknown', ready ? 'local position valid' : 'not reported yet'),
    item('home', 'Home position', ready ? 'ok' : 'fail', ready ? 'set' : 'no home position yet'),
    item('gps', 'GPS fix', 'na', 'indoor flight: no GPS'),
    item('battery', 'Battery', 'ok', '88 %'),
    item('armed', 'Armed', armed ? 'ok' : 'unknown', armed ? 'armed' : 'not armed: Arm before Takeoff'),
  ];
  return { go: items.every((i) => i.state !== 'fail'), items };
}

function command() {
  const h = hand((Date.now() - t0) / 1000);
  const held = Date.now() < hold_until;
  const vf = held ? 0 : Math.max(-3, Math.min(3, h.fwd * 0.12)), vr = held ? 0 : h.right * 0.08;
  return { h, held, vf, vr };
}

// 30 Hz: the takeoff climbs at 0.6 m/s, the landing descends, the hand flies the vehicle in the air.
const TICK_S = 0.033;
function tick() {
  if (ap_ready() && !ap_ready_said) { ap_ready_said = true; ap_say(6, 'EKF: position estimate ok'); ap_say(5, 'home position set'); }
  const { vf, vr } = command();
  if (veh.phase === 'taking_off') {
    const tk = veh.takeoff;
    veh.alt_m = Math.min(tk.target_m, veh.alt_m + 0.6 * TICK_S);
    tk.state = 'climbing';
    tk.detail = `climbing: ${veh.alt_m.toFixed(1)} of ${tk.target_m.toFixed(1)} m`;
    if (veh.alt_m >= tk.target_m) {
      veh.phase = 'flying'; tk.state = 'complete'; tk.detail = `at ${tk.target_m.toFixed(1)} m`;
      if (!OLD) broadcast({ type: 'event', kind: 'uav', t_ms: now_ms(), action: 'takeoff', result: 'complete', message: `reached ${tk.target_m.toFixed(1)} m` });
    }
  } else if (veh.phase === 'landing') {
    veh.alt_m = Math.max(0, veh.alt_m - 0.5 * TICK_S);
    if (veh.alt_m === 0) {
      veh.phase = 'ground'; armed = false; ap_say(6, 'Landing detected');
      if (!OLD) broadcast({ type: 'event', kind: 'uav', t_ms: now_ms(), action: 'land', result: 'landed', message: 'landed' });
    }
  } else if (veh.phase === 'flying') {
    veh.pos[0] += vf * TICK_S; veh.pos[1] += vr * TICK_S; // heading 0: forward = north
  }
}
setInterval(tick, TICK_S * 1000);

function state() {
  const s = new_state();
  if (OLD) { delete s.uav.flight_phase; delete s.uav.takeoff; }
  return s;
}

function new_state() {
  const t = (Date.now() - t0) / 1000;
  const { h, held, vf, vr } = command();
  const spd = Math.hypot(vf, vr);
  const level = [1.5, 2.5, 3.5].filter((x) => spd >= x).length;
  const flex = 40 + 40 * Math.sin(t * 0.5);
  return {
    type: 'state', t_ms: Date.now() - t0, session_id: 4,
    glove: { id: 'G2U-01', connected: true, stale: false, last_frame_age_ms: 4, rate_hz: 199.8, loss_pct: 0.1, battery_v: 3.92, frames: Math.round(t * 200), rejected: { malformed_json: 0, out_of_range: 1 }, other_gloves: [] },
    hand: { reference_set: ref_set, q: h.q, q_rel: h.q, roll_deg: h.right, pitch_deg: -h.fwd, yaw_deg: 90 + h.yaw, tilt_forward_deg: h.fwd, tilt_right_deg: h.right, yaw_left_deg: h.yaw,
      rate_deg_s: [15 * 0.9 * Math.cos(t * 0.9), 25 * 0.6 * Math.cos(t * 0.6), 6 * Math.cos(t * 0.3)], quasi_static: false, finger_lock: t % 20 > 15,
      fingers: { thumb: { present: true, flex_deg: flex * 0.5, closure: flex / 160 }, index: { present: true, flex_deg: flex, closure: flex / 80 }, middle: { present: true, flex_deg: flex * 0.9, closure: flex / 90 } } },
    gesture: { gripper: 'open', last: { kind: 'altitude_up', t_ms: 2000 }, recognising: null },
    command: { forward_m_s: vf, right_m_s: vr, down_m_s: 0, yaw_rate_deg_s: -h.yaw * 1.5, altitude_target_m: 1.5, motion_enabled: !held },
    uav: { link: 'mavlink', link_ok: true, armed, mode: held ? 'HOLD' : veh.phase === 'taking_off' ? 'AUTO.TAKEOFF' : veh.phase === 'landing' ? 'AUTO.LAND' : 'OFFBOARD',
      landed: veh.alt_m > 0.05 ? 'in_air' : 'on_ground', altitude_m: veh.alt_m, ground_speed_m_s: veh.phase === 'flying' ? spd : 0,
      pos_ned_m: [veh.pos[0], veh.pos[1], -veh.alt_m], vel_ned_m_s: veh.phase === 'flying' ? [vf, vr, 0] : [0, 0, 0], roll_deg: 0, pitch_deg: 0, yaw_deg: 0,
      battery_v: 16.2, battery_pct: 88, gripper_closed: false, flight_phase: veh.phase, takeoff: { ...veh.takeoff } },
    haptic: { level, intensity: level / 3, pattern: level ? 'pulse' : 'off', speed_thresholds_m_s: [1.5, 2.5, 3.5] },
    alarms: process.env.MOCK_ALARM ? [{ code: 'uav_link_lost', message: 'no telemetry for 1.2 s', since_ms: 1000 }] : [],
    health: { setpoint_rate_hz: 50, ws_clients: clients.size },
    ...(OLD ? {} : { preflight: preflight(), autopilot_messages: ap_messages.slice() }),
  };
}

// Series names as the real store gives them (storage::SessionStore::series_names(), a subset).
const SERIES_NAMES = ['hand.tilt_forward_deg', 'hand.tilt_right_deg', 'hand.yaw_left_deg', 'hand.rate_x_deg_s', 'hand.rate_y_deg_s', 'hand.rate_z_deg_s',
  'cmd.forward_m_s', 'cmd.right_m_s', 'uav.north_m', 'uav.east_m', 'uav.altitude_m', 'uav.vn_m_s', 'uav.ve_m_s', 'uav.ground_speed_m_s', 'uav.yaw_deg', 'haptic.level'];

function series(id, names, max_points) {
  const s = sessions.find((x) => x.id === id);
  const n = Math.min(max_points || 1000, 1500), out = { t_s: [], series: {}, downsampled: true };
  names.forEach((k) => (out.series[k] = []));
  for (let i = 0; i < n; i++) {
    const t = (i / (n - 1)) * s.duration_s; out.t_s.push(t);
    const vf = 3 * Math.sin(t * 0.6 - 0.3), vr = 1.2 * Math.sin(t * 0.9 - 0.3); // heading 0: north = forward
    const v = { 'hand.tilt_forward_deg': 25 * Math.sin(t * 0.6), 'hand.tilt_right_deg': 15 * Math.sin(t * 0.9), 'hand.yaw_left_deg': 20 * Math.sin(t * 0.3),
      'hand.rate_x_deg_s': 13.5 * Math.cos(t * 0.9), 'hand.rate_y_deg_s': 15 * Math.cos(t * 0.6), 'hand.rate_z_deg_s': 6 * Math.cos(t * 0.3),
      'uav.vn_m_s': vf, 'uav.ve_m_s': vr, 'uav.yaw_deg': 0, 'uav.ground_speed_m_s': Math.hypot(vf, vr),
      'cmd.forward_m_s': 3 * Math.sin(t * 0.6), 'cmd.right_m_s': 1.2 * Math.sin(t * 0.9), 'haptic.level': Math.abs(vf) > 2.5 ? 2 : Math.abs(vf) > 1.5 ? 1 : 0,
      'uav.north_m': 8 * Math.sin(t * 0.1), 'uav.east_m': 5 * Math.sin(t * 0.2), 'uav.altitude_m': 1.5 + 0.5 * Math.sin(t * 0.05) };
    names.forEach((k) => out.series[k].push(k in v ? v[k] : null));
  }
  return out;
}

const json = (res, code, body) => { res.writeHead(code, { 'Content-Type': 'application/json' }); res.end(body === undefined ? '' : JSON.stringify(body)); };
const err = (res, code, c, message, field) => json(res, code, { error: { code: c, message, ...(field ? { field } : {}) } });
const body_of = (req) => new Promise((r) => { let b = ''; req.on('data', (c) => (b += c)); req.on('end', () => { try { r(b ? JSON.parse(b) : {}); } catch { r(null); } }); });
const broadcast = (msg) => { for (const c of clients) send(c, JSON.stringify(msg)); };

function run_step(s) {
  s.status = 'running'; s.progress = 0; delete s.reason; delete s.detail; delete s.quality;
  const t_start = Date.now();
  const timer = setInterval(() => {
    s.progress = Math.min(1, (Date.now() - t_start) / (s.duration_s * 1000));
    if (s.progress < 1) { broadcast({ type: 'event', kind: 'calibration', t_ms: Date.now() - t0, step: s.id, status: 'running', progress: s.progress }); return; }
    clearInterval(timer);
    if (s.id === 'neutral_pose' && refuse_once) {
      refuse_once = false; s.status = 'refused'; s.reason = 'moving'; s.detail = 'orientation spread 9.50 deg > 3.00';
      broadcast({ type: 'event', kind: 'calibration', t_ms: Date.now() - t0, step: s.id, status: 'refused', progress: 1, reason: s.reason, detail: s.detail });
      return;
    }
    s.status = 'done'; s.quality = 0.02;
    broadcast({ type: 'event', kind: 'calibration', t_ms: Date.now() - t0, step: s.id, status: 'done', progress: 1, quality: s.quality });
  }, 200);
}

async function api(req, res, url) {
  const p = url.pathname, m = req.method;
  if (m === 'GET' && p === '/api/state') return json(res, 200, state());
  if (m === 'GET' && p === '/api/info') return json(res, 200, { version: 'mock', mock: true, mock_old_console: OLD });
  if (m === 'POST' && p === '/api/pose/reset') {
    const h = hand((Date.now() - t0) / 1000); ref = [ref[0] + h.fwd, ref[1] + h.right, ref[2] + h.yaw]; ref_set = true;
    return json(res, 202, { status: 'requested', message: 'reference pose reset requested' });
  }
  // the actions answer once the vehicle did (a short delay, like a COMMAND_ACK round trip)
  const uav = p.match(/^\/api\/uav\/(arm|disarm|takeoff|land|hold|gripper\/close|gripper\/open)$/);
  if (m === 'POST' && uav) {
    const action = uav[1].replace('/', '_');
    const b = await body_of(req);
    if (OLD) { // answered at once; what the vehicle did follows as a `uav` event
      if (action === 'arm') armed = true;
      else if (action === 'disarm') { armed = false; veh.alt_m = 0; veh.phase = 'ground'; }
      else if (action === 'takeoff' && veh.phase === 'ground') { veh.phase = 'taking_off'; veh.takeoff = { state: 'requested', target_m: b?.alt_m ?? 1.5, detail: '' }; }
      else if (action === 'land' && veh.phase !== 'ground') veh.phase = 'landing';
      else if (action === 'hold') hold_until = Date.now() + 3000;
      setTimeout(() => broadcast({ type: 'event', kind: 'uav', t_ms: now_ms(), action, result: 'accepted', message: '' }), 100);
      return json(res, 202, { action, status: 'requested' });
    }
    await new Promise((r) => setTimeout(r, 300));
    const accepted = (message) => { broadcast({ type: 'event', kind: 'uav', t_ms: now_ms(), action, result: 'accepted', message }); json(res, 200, { action, status: 'accepted', message }); };
    if (action === 'arm') {
      if (!ap_ready()) {
        ap_say(2, 'PreArm: Need Position Estimate');
        broadcast({ type: 'event', kind: 'uav', t_ms: now_ms(), action, result: 'failed', message: 'PreArm: Need Position Estimate (MAV_RESULT_FAILED)' });
        if (ap_ready_at === Infinity) ap_ready_at = now_ms() + 3000;
        return err(res, 409, 'arm_refused', 'arm refused: PreArm: Need Position Estimate (MAV_RESULT_FAILED)');
      }
      armed = true; ap_say(6, 'Armed by external command'); return accepted('armed');
    }
    if (action === 'disarm') { armed = false; veh.alt_m = 0; veh.phase = 'ground'; ap_say(6, 'Disarmed by external command'); return accepted('disarmed'); }
    if (action === 'takeoff') {
      const alt_m = b?.alt_m ?? 1.5;
      if (typeof alt_m !== 'number' || alt_m < 0.5 || alt_m > 50) return err(res, 400, 'out_of_range', 'alt_m must be in 0.5..50 m', 'alt_m');
      if (veh.phase !== 'ground') return err(res, 422, 'takeoff_refused', 'already flying');
      const f = preflight().items.find((i) => i.state === 'fail');
      if (f) return err(res, 422, 'takeoff_refused', `not ready: ${f.label}: ${f.detail}`);
      if (!armed) return err(res, 422, 'takeoff_refused', 'not ready: the vehicle is not armed (Arm first)');
      veh.phase = 'taking_off'; veh.takeoff = { state: 'requested', target_m: alt_m, detail: `takeoff to ${alt_m.toFixed(1)} m requested` };
      ap_say(6, 'Takeoff detected');
      broadcast({ type: 'event', kind: 'uav', t_ms: now_ms(), action: 'takeoff', result: 'climbing', message: `climbing to ${alt_m.toFixed(1)} m` });
      return accepted(`climbing to ${alt_m.toFixed(1)} m`);
    }
    if (action === 'land') { if (veh.phase !== 'ground') veh.phase = 'landing'; return accepted('landing'); }
    if (action === 'hold') { hold_until = Date.now() + 3000; return accepted('holding'); }
    return accepted(action);
  }
  if (m === 'GET' && p === '/api/config') return json(res, 200, config);
  if (m === 'PUT' && p === '/api/config') {
    const b = await body_of(req);
    const th = b?.haptics?.speed_thresholds_m_s;
    if (!Array.isArray(th) || th.some((v, i) => i && v <= th[i - 1])) return err(res, 422, 'invalid_field', 'thresholds must be strictly increasing', 'haptics.speed_thresholds_m_s');
    if (!(b.limits?.max_speed_m_s > 0 && b.limits.max_speed_m_s <= 10)) return err(res, 422, 'invalid_field', 'max_speed_m_s must be in (0, 10]', 'limits.max_speed_m_s');
    Object.assign(config, b); return json(res, 200, config);
  }
  if (m === 'GET' && p === '/api/calibration') return json(res, 200, { steps, complete: missing() === '', missing: missing() });
  let mm = p.match(/^\/api\/calibration\/(\w+)\/start$/);
  if (m === 'POST' && mm) {
    const s = steps.find((x) => x.id === mm[1]);
    if (!s) return err(res, 404, 'unknown_step', `no calibration step '${mm[1]}'`, 'step');
    if (s.id === 'fingers_closed' && steps.find((x) => x.id === 'fingers_open').status !== 'done') return err(res, 409, 'needs_fingers_open', 'calibrate the open hand first (fingers_open)', 'step');
    run_step(s); return json(res, 202, { steps, complete: missing() === '', missing: missing() });
  }
  if (m === 'POST' && p === '/api/calibration/save') {
    if (missing()) return err(res, 409, 'calibration_incomplete', `finish every required step before saving: ${missing()}`);
    steps.forEach((s) => { s.status = 'pending'; s.progress = 0; delete s.quality; });
    return json(res, 200, { status: 'saved', operator: 'default', saved_to: 'mock', profile: {} });
  }
  if (m === 'GET' && p === '/api/sessions') return json(res, 200, sessions);
  mm = p.match(/^\/api\/sessions\/(\d+)(\/series|\/export\.csv)?$/);
  if (mm) {
    const id = Number(mm[1]), s = sessions.find((x) => x.id === id);
    if (!s) return err(res, 404, 'not_found', `no session ${id}`);
    if (mm[2] === '/series') return json(res, 200, series(id, (url.searchParams.get('names') || '').split(',').filter(Boolean), Number(url.searchParams.get('max_points'))));
    if (mm[2] === '/export.csv') { res.writeHead(200, { 'Content-Type': 'text/csv' }); return res.end('t_s,x\n0,0\n'); }
    if (m === 'GET') return json(res, 200, { ...s, series_names: SERIES_NAMES, events: [{ t_s: 12, kind: 'gesture', gesture: 'gripper_close' }, { t_s: 30, kind: 'haptic', level: 2, intensity: 0.7 }, { t_s: 33, kind: 'haptic', level: 0 }],
      world: { name: 'warehouse', obstacles: [{ kind: 'box', center_ned_m: [4, -3, -1], size_m: [2, 1, 2] }, { kind: 'cylinder', center_ned_m: [-3, 4, -1.5], radius_m: 0.6, height_m: 3 }],
        gates: [{ name: 'gate_1', center_ned_m: [6, 2, -1.3], heading_deg: 0, width_m: 2.8, height_m: 2.6 }] } });
    if (m === 'PUT') { const b = await body_of(req); s.notes = String(b?.notes ?? ''); return json(res, 200, s); }
    if (m === 'DELETE') { sessions.splice(sessions.indexOf(s), 1); return json(res, 200, { deleted: id }); }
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
