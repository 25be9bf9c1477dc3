// Flies a real SITL autopilot (ArduCopter or PX4 SIH) through `g2u serve` with a virtual glove:
// reset pose -> wait until the vehicle is ready -> arm -> takeoff -> forward on a hand tilt ->
// stop when level -> yaw -> an altitude-step gesture -> gripper -> land, and prints a pass/fail
// table with figures. Run by scripts/sitl-flight (which puts it in a loopback-only network
// namespace); see docs/mavlink.md "Verified against real autopilots".
// With --signed: a fresh random key is provisioned to the vehicle with SETUP_SIGNING (on another
// channel than the console's: ArduPilot's serial0, PX4's GCS port), an unsigned console and one
// with the wrong key are tried against the signed vehicle, then the console flies the same steps
// with `g2u serve --mavlink-key` (docs/mavlink.md "Signing").
// Usage: node sitl_flight.mjs --g2u BIN [--ardupilot DIR] [--px4 DIR] [--signed] [--report FILE]
import { spawn } from 'node:child_process';
import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { MavlinkProbe, REQUEST_MESSAGE, AUTOPILOT_VERSION, resultName } from './mavlink_probe.mjs';

const args = process.argv.slice(2);
const opt = (name) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : undefined;
};
process.env.G2U_BINARY = opt('--g2u') ?? process.env.G2U_BINARY;
const { startServe, startGloveSim, writeScript, connectWs, tempDir, waitFor, sleep } = await import('../system/lib.mjs');

const log = (...a) => console.log('sitl-flight:', ...a);
const ALT_M = 2.5;
const SIGNED = args.includes('--signed');
/** The UDP ports: where the console listens, and (--signed) where the key is provisioned. */
const PORTS = {
  ardupilot: SIGNED ? { console: 14551, provision: 14550 } : { console: 14550 },
  px4: { console: 14540, provision: 14550 },
};

/** The flight after takeoff, in glove time (s): docs/virtual-glove.md scenario format. */
const FLIGHT = {
  forward: [4, 11], stop: [11, 16], yaw: [17, 22], step: 26.3, grip: [32, 35.6], end: 40,
};
function flightScript() {
  const k = (t_s, o = {}) => ({ t_s, ...o });
  const open = { thumb: 8, index: 8, middle: 8 };
  const fist = { thumb: 60, index: 85, middle: 85 };
  return {
    description: 'sitl-flight: forward, stop, yaw, altitude step, grip',
    interpolation: 'linear',
    tremor: { amplitude_deg: 0.05, frequency_hz: 9 },
    sensor: { gyr_bias_sigma_dps: 0, gyr_bias_walk_dps_rts: 0 },
    duration_s: FLIGHT.end,
    keyframes: [
      k(0, { roll_deg: 0, pitch_deg: 0, yaw_deg: 0, fingers: open }), k(3),
      k(4, { pitch_deg: 20 }), k(10), k(11, { pitch_deg: 0 }), k(16),
      k(17, { yaw_deg: 30 }), k(21), k(22, { yaw_deg: 0 }), k(26),
      k(26.1, { fingers: { index: 75, middle: 75 } }), k(26.2), k(26.3, { fingers: open }), k(32),
      k(32.6, { fingers: fist }), k(35), k(35.6, { fingers: open }), k(FLIGHT.end),
    ],
  };
}
const STILL = {
  description: 'sitl-flight: a level hand', interpolation: 'linear', loop: true, duration_s: 10,
  tremor: { amplitude_deg: 0.05, frequency_hz: 9 }, sensor: { gyr_bias_sigma_dps: 0, gyr_bias_walk_dps_rts: 0 },
  keyframes: [{ t_s: 0, roll_deg: 0, pitch_deg: 0, yaw_deg: 0, fingers: { all: 8 } }, { t_s: 10 }],
};

function startSitl(kind, dir, work) {
  const logFile = path.join(work, `${kind}.log`);
  const out = fs.openSync(logFile, 'w');
  let proc;
  if (kind === 'ardupilot') {
    const bin = path.join(dir, 'build/sitl/bin/arducopter');
    if (!fs.existsSync(bin)) throw new Error(`no ArduCopter SITL at ${bin} (build it: docs/mavlink.md)`);
    // Signed: serial0 (MAVLink channel 0, which ArduPilot always lets unsigned frames through on:
    // its USB port on a flight controller) is the provisioning link, the console is on serial1.
    const serial1 = SIGNED ? `udpclient:127.0.0.1:${PORTS.ardupilot.console}` : 'tcp:5762';
    proc = spawn(bin, ['--model', 'quad', '--speedup', '1', '-w', '--defaults',
      path.join(dir, 'Tools/autotest/default_params/copter.parm'), '--sim-address', '127.0.0.1',
      '--serial0', 'udpclient:127.0.0.1:14550', '--serial1', serial1, '--serial2', 'none'],
    { cwd: work, stdio: ['ignore', out, out] });
  } else {
    const rootfs = path.join(dir, 'build/px4_sitl_default/rootfs');
    if (!fs.existsSync(path.join(rootfs, '../bin/px4'))) throw new Error(`no PX4 SITL at ${rootfs}/../bin/px4`);
    proc = spawn('../bin/px4', ['-d'], {
      cwd: rootfs, stdio: ['ignore', out, out],
      env: { ...process.env, PX4_SIM_MODEL: 'sihsim_quadx', PX4_SIMULATOR: 'sihsim', PX4_SYS_AUTOSTART: '10040', HEADLESS: '1' },
    });
  }
  process.on('exit', () => { try { proc.kill('SIGKILL'); } catch { /* gone */ } });
  return { proc, logFile, started: Date.now() };
}

const bodyForward = (st) => {
  const [vn, ve] = st.uav.vel_ned_m_s;
  const yaw = (st.uav.yaw_deg * Math.PI) / 180;
  return vn * Math.cos(yaw) + ve * Math.sin(yaw);
};
const median = (v) => { const s = [...v].sort((a, b) => a - b); return s.length ? s[Math.floor(s.length / 2)] : NaN; };
const fmt = (x, d = 2) => (Number.isFinite(x) ? x.toFixed(d) : String(x));

async function post(serve, route, body) {
  const r = await serve.post(route, body);
  return { ok: r.status === 200, status: r.status, message: r.json?.message ?? r.json?.error?.message ?? r.text };
}

function writeKey(dir, name, key) {
  const file = path.join(dir, name);
  fs.writeFileSync(file, `${key.toString('hex')}\n`, { mode: 0o600 });
  return file;
}
const signingOf = (st) => st.health?.uav_link?.signing ?? {};
const countsText = (g) => ['signed_ok', 'unsigned_accepted', 'unsigned_rejected', 'bad_signature', 'old_timestamp', 'signed_out']
  .filter((k) => g[k]).map((k) => `${k} ${g[k]}`).join(', ') || 'none';

/**
 * --signed, before the flight: provisions a fresh random key with SETUP_SIGNING on the provisioning
 * port, tries the vehicle's channels with unsigned and wrong-key frames, and an unsigned console and
 * a wrong-key console on the console's port. Returns the arguments of the console that flies.
 */
async function signedChecks(kind, work, uav, row) {
  const key = crypto.randomBytes(32), wrong = crypto.randomBytes(32);
  const keyFile = writeKey(work, 'mavlink.key', key), wrongFile = writeKey(work, 'wrong.key', wrong);
  const provLink = kind === 'ardupilot' ? 'serial0 (channel 0)' : `the GCS port (${PORTS.px4.provision})`;
  const probe = await new MavlinkProbe(PORTS[kind].provision).open();
  let signs;
  try {
    await probe.waitVehicle(120000);
    const p = await probe.setupSigning(key, 20000);
    signs = p.signed;
    row('SETUP_SIGNING (fresh random key)', p.signed ? true : null, p.signed
      ? `the vehicle signs with the key ${fmt(p.afterMs / 1000, 1)} s after the first SETUP_SIGNING (${p.sent} sent on ${provLink}); its link id ${p.linkId}, its timestamp ${fmt(p.aheadS, 1)} s ahead of the clock`
      : `ignored: the vehicle still sends unsigned frames after ${p.sent} SETUP_SIGNING over ${fmt(p.afterMs / 1000, 0)} s (${p.unsignedAfter} unsigned frames in the last second)`);
    const u = await probe.command(REQUEST_MESSAGE, [AUTOPILOT_VERSION]);
    const w = await probe.command(REQUEST_MESSAGE, [AUTOPILOT_VERSION], { key: wrong });
    const g = await probe.command(REQUEST_MESSAGE, [AUTOPILOT_VERSION], { key });
    row(`commands on ${provLink}`, null, `REQUEST_MESSAGE unsigned: ${resultName(u)}; wrong key: ${resultName(w)}; right key: ${resultName(g)}`);
  } finally {
    probe.close();
  }

  // An unsigned console on the console's channel: it takes the vehicle's frames without checking
  // them (it has no key); does the vehicle obey it?
  {
    const serve = await startServe(uav);
    try {
      const up = await waitFor('the vehicle link', async () => (await serve.state()).uav.link_ok, 30000, 500).catch(() => false);
      const arm = await post(serve, '/api/uav/arm');
      const st = await serve.state();
      const ignored = !arm.ok && /does not answer|no answer|not answer/.test(arm.message);
      row(signs ? 'unsigned console vs the signed vehicle' : 'unsigned console (the vehicle does not sign)', signs ? ignored : null,
        `link ${up ? (signs ? 'up (it reads the signed frames unchecked)' : 'up') : 'down'}, ${st.health.uav_link.messages_in} frames in; arm: ${arm.ok ? 'ACCEPTED' : arm.message}`);
      if (arm.ok) await post(serve, '/api/uav/disarm');
    } finally {
      await serve.stop('SIGTERM').catch(() => {});
    }
  }
  // A console with the wrong key: it must not take the vehicle's frames.
  {
    const serve = await startServe([...uav, '--mavlink-key', wrongFile]);
    try {
      await sleep(10000);
      const st = await serve.state();
      const g = signingOf(st);
      const alarm = (st.alarms ?? []).some((a) => a.code === 'uav_signing');
      row('console with the wrong key', !st.uav.link_ok && g.signed_ok === 0,
        `link ${st.uav.link_ok ? 'UP' : 'down'} after 10 s, ${countsText(g)}${alarm ? ', alarm uav_signing' : ''}`);
    } finally {
      await serve.stop('SIGTERM').catch(() => {});
    }
  }
  // PX4 v1.15 never signs: a console that insists on signatures cannot hear it, so the flight goes
  // with --mavlink-accept-unsigned (signed frames out, unsigned in: no protection at all).
  if (!signs) {
    const serve = await startServe([...uav, '--mavlink-key', keyFile]);
    try {
      await sleep(10000);
      const st = await serve.state();
      row('signed console, unsigned policy reject', !st.uav.link_ok,
        `link ${st.uav.link_ok ? 'UP' : 'down'} after 10 s, ${countsText(signingOf(st))}; flying with --mavlink-accept-unsigned instead`);
    } finally {
      await serve.stop('SIGTERM').catch(() => {});
    }
    return [...uav, '--mavlink-key', keyFile, '--mavlink-accept-unsigned'];
  }
  return [...uav, '--mavlink-key', keyFile];
}

async function fly(kind, dir) {
  const rows = [];
  const row = (step, pass, figure) => {
    rows.push({ step, pass, figure });
    log(`${kind}: ${pass === null ? 'INFO' : pass ? 'PASS' : 'FAIL'} ${step}: ${figure}`);
  };
  const work = tempDir(`g2u-sitl-${kind}-`);
  const uav = ['--uav', `mavlink:udp://127.0.0.1:${PORTS[kind].console}`];
  let sitl = null, serve = null, glove = null, ws = null;
  try {
    let serveArgs = uav;
    if (SIGNED) {
      sitl = startSitl(kind, dir, work);
      log(`${kind}: SITL started (log ${sitl.logFile}); provisioning a signing key`);
      serveArgs = await signedChecks(kind, work, uav, row);
    }
    serve = await startServe(serveArgs);
    if (!sitl) sitl = startSitl(kind, dir, work);
    log(`${kind}: SITL started (log ${sitl.logFile}); console ${serve.base} ${serveArgs.slice(2).join(' ')}`);
    glove = await startGloveSim(serve.glovePort, { script: writeScript(work, 'still', STILL), scenario: 'still' });
    ws = await connectWs(serve.wsPort);
    await waitFor('the vehicle link', async () => (await serve.state()).uav.link_ok, 120000, 500);
    await waitFor('glove frames', async () => (await serve.state()).glove.frames > 100, 10000);
    const reset = await post(serve, '/api/pose/reset');
    if (!reset.ok && reset.status !== 202) throw new Error(`reset pose: ${reset.message}`);

    // Ready? Wait for the checklist, showing what the autopilot says meanwhile.
    let lastShown = 0, st;
    const ready = await waitFor('the vehicle to be ready (preflight go)', async () => {
      st = await serve.state();
      if (Date.now() - lastShown > 10000) {
        lastShown = Date.now();
        const bad = (st.preflight?.items ?? []).filter((i) => i.state !== 'ok' && i.state !== 'na').map((i) => `${i.label}: ${i.detail}`);
        log(`${kind}: waiting: ${bad.join('; ') || 'checking'}`);
      }
      // PX4 does not report its pre-arm state in SYS_STATUS (unknown): arming tells.
      return st.preflight?.go && st.preflight.items.find((i) => i.id === 'prearm')?.state !== 'fail' ? st : null;
    }, 240000, 500);
    const goS = (Date.now() - sitl.started) / 1000;
    const refusals = st.autopilot_messages.filter((m) => m.severity <= 4).map((m) => m.text);

    // Arm (retried: a real stack may still refuse for a moment), then take off at once.
    let arm;
    const armDeadline = Date.now() + 60000;
    for (;;) {
      arm = await post(serve, '/api/uav/arm');
      if (arm.ok || Date.now() > armDeadline) break;
      log(`${kind}: arm refused: ${arm.message}; retrying`);
      refusals.push(arm.message);
      await sleep(3000);
    }
    row('ready to arm', arm.ok, `checklist GO ${fmt(goS, 0)} s, armed ${fmt((Date.now() - sitl.started) / 1000, 0)} s after SITL start` +
      (refusals.length ? ` (refused before: ${[...new Set(refusals)].slice(-2).join(' | ')})` : ''));
    row('arm', arm.ok, arm.message);
    if (!arm.ok) throw new Error('not armed');
    // The HEARTBEAT shows the vehicle armed up to a second after the ACK.
    await waitFor('the vehicle armed', async () => (await serve.state()).uav.armed, 5000, 50);
    const t0 = Date.now();
    const takeoff = await post(serve, '/api/uav/takeoff', { alt_m: ALT_M });
    if (!takeoff.ok) throw new Error(`takeoff: ${takeoff.message}`);
    const done = await waitFor('the takeoff to end', async () => {
      const s = await serve.state();
      return ['complete', 'failed'].includes(s.uav.takeoff?.state) ? s : null;
    }, 60000, 200);
    const takeoffS = (Date.now() - t0) / 1000;
    row('takeoff to 2.5 m above home', done.uav.takeoff.state === 'complete',
      `${done.uav.takeoff.detail} in ${fmt(takeoffS, 1)} s`);
    if (done.uav.takeoff.state !== 'complete') throw new Error('takeoff failed');
    await waitFor('glove control (motion enabled)', async () => (await serve.state()).command.motion_enabled, 15000, 100);

    // The flight: the still glove hands over to the scripted one.
    await glove.stop();
    glove = await startGloveSim(serve.glovePort, { script: writeScript(work, 'flight', flightScript()), scenario: 'still' });
    const gloveT0 = Date.now();
    // The console obeys the glove at the address it first heard (docs/operator-guide.md): a new
    // glove process is a new address, taken over by a Reset pose once the old one is stale.
    await waitFor('the first glove stale', async () => (await serve.state()).glove.stale, 3000, 20);
    const repin = await post(serve, '/api/pose/reset');
    if (!repin.ok && repin.status !== 202) throw new Error(`reset pose for the new glove: ${repin.message}`);
    await waitFor('the new glove obeyed', async () => !(await serve.state()).glove.stale, 3000, 20);
    const from = ws.messages.length;
    await sleep(FLIGHT.end * 1000 + 1000);
    const samples = ws.messages.slice(from).filter((m) => m.msg.type === 'state').map((m) => ({ t: (m.at - gloveT0) / 1000, s: m.msg }));
    const events = ws.messages.slice(from).filter((m) => m.msg.type === 'event').map((m) => ({ t: (m.at - gloveT0) / 1000, e: m.msg }));
    const within = (a, b) => samples.filter((x) => x.t >= a && x.t < b);

    // Forward on tilt: the command's plateau and the vehicle's speed, and the lag at half of it.
    const plateau = median(within(7, 10).map((x) => x.s.command.forward_m_s));
    const vFwd = median(within(8, 10).map((x) => bodyForward(x.s)));
    const half = plateau / 2;
    const tCmd = samples.find((x) => x.t > FLIGHT.forward[0] - 0.5 && x.s.command.forward_m_s >= half)?.t;
    const tUav = samples.find((x) => x.t > FLIGHT.forward[0] - 0.5 && bodyForward(x.s) >= half)?.t;
    row('forward on a 20 deg tilt', plateau > 0.5 && vFwd > 0.5 * plateau,
      `commanded ${fmt(plateau)} m/s, flew ${fmt(vFwd)} m/s`);
    row('hand-to-vehicle velocity lag', Number.isFinite(tUav - tCmd), `${fmt((tUav - tCmd) * 1000, 0)} ms (command to vehicle at 50 % of ${fmt(plateau)} m/s)`);
    const stopSpeed = median(within(14.5, 16).map((x) => x.s.uav.ground_speed_m_s));
    row('stop when level', stopSpeed < 0.3, `${fmt(stopSpeed)} m/s 3.5 s after levelling`);
    const yawAt = (a, b) => median(within(a, b).map((x) => x.s.uav.yaw_deg));
    let dYaw = yawAt(23, 24) - yawAt(15.5, 16.5);
    dYaw = ((dYaw + 540) % 360) - 180;
    const yawCmd = median(within(18, 21).map((x) => x.s.command.yaw_rate_deg_s));
    row('yaw on a hand yaw', Math.abs(dYaw) > 10 && Math.sign(dYaw) === Math.sign(yawCmd),
      `yaw rate commanded ${fmt(yawCmd, 1)} deg/s, turned ${fmt(dYaw, 1)} deg`);
    const heldErr = Math.max(...within(1, 16).map((x) => Math.abs(x.s.uav.altitude_m - x.s.command.altitude_target_m)));
    row('height held', heldErr < 0.5, `within ${fmt(heldErr)} m of the target in level flight`);
    const tgtBefore = median(within(24, 26).map((x) => x.s.command.altitude_target_m));
    const tgtAfter = median(within(29, 31).map((x) => x.s.command.altitude_target_m));
    const altBefore = median(within(24, 26).map((x) => x.s.uav.altitude_m));
    const altAfter = median(within(30, 32).map((x) => x.s.uav.altitude_m));
    const gestures = events.filter((x) => x.e.kind === 'gesture').map((x) => `${x.e.gesture}@${fmt(x.t, 1)}s`);
    const locked = within(24, 32).filter((x) => x.s.hand.finger_lock).length / Math.max(1, within(24, 32).length);
    const stepOk = tgtAfter - tgtBefore > 0.1 && altAfter - altBefore > 0.6 * (tgtAfter - tgtBefore);
    row('altitude-step gesture', stepOk, `target +${fmt(tgtAfter - tgtBefore)} m, climbed ${fmt(altAfter - altBefore)} m` +
      (stepOk ? '' : ` (gestures: ${gestures.join(', ') || 'none'}; Finger Lock ${fmt(locked * 100, 0)} % of 24-32 s)`));
    const grip = events.find((x) => x.e.kind === 'uav' && x.e.action === 'gripper_close');
    row('gripper', grip !== undefined && (grip.e.result === 'accepted' || /has no gripper|probably has no gripper/.test(grip.e.message)),
      grip ? `${grip.e.result}: ${grip.e.message}` : 'no gripper command');

    // Land and disarm.
    const land = await post(serve, '/api/uav/land');
    const landed = await waitFor('landed and disarmed', async () => {
      const s = await serve.state();
      return s.uav.landed === 'on_ground' && !s.uav.armed ? s : null;
    }, 90000, 500).catch(() => null);
    row('land, disarmed on the ground', land.ok && landed !== null, landed ? 'landed, disarmed' : land.message);
    const p = (landed ?? (await serve.state())).uav.pos_ned_m;
    row('final position (NED)', true, `${p.map((x) => fmt(x, 1)).join(', ')} m`);
    if (refusals.length) log(`${kind}: the autopilot said before arming: ${[...new Set(refusals)].join(' | ')}`);
    if (SIGNED) {
      const st = await serve.state();
      const g = signingOf(st);
      const strict = g.unsigned_policy === 'reject';
      row('signing on the flight link', strict ? g.signed_ok > 0 && g.unsigned_accepted === 0 : null,
        `${strict ? 'policy reject' : 'policy accept (the vehicle does not sign)'}: ${countsText(g)}; detail "${st.health.uav_link.detail}"`);
    }
  } catch (e) {
    row('flight', false, e.message);
  } finally {
    ws?.close();
    await glove?.stop().catch(() => {});
    await serve?.stop('SIGTERM').catch(() => {});
    if (sitl) {
      sitl.proc.kill('SIGINT');
      await sleep(1000);
      sitl.proc.kill('SIGKILL');
    }
  }
  return rows;
}

const targets = [['ardupilot', opt('--ardupilot')], ['px4', opt('--px4')]].filter(([, d]) => d);
const report = {};
let failed = 0;
for (const [kind, dir] of targets) {
  log(`${kind}: flying ${dir}`);
  report[kind] = await fly(kind, dir);
}
console.log('\n| autopilot | step | result | figure |\n|---|---|---|---|');
for (const [kind, rows] of Object.entries(report)) {
  for (const r of rows) {
    failed += r.pass === false ? 1 : 0;
    console.log(`| ${kind} | ${r.step} | ${r.pass === null ? 'info' : r.pass ? 'pass' : 'FAIL'} | ${r.figure} |`);
  }
}
if (opt('--report')) fs.writeFileSync(opt('--report'), JSON.stringify(report, null, 2));
console.log(`\nsitl-flight: ${failed === 0 ? 'all steps passed' : `${failed} step(s) failed`}`);
process.exit(failed === 0 ? 0 : 1);
