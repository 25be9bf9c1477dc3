// Cross-check: `g2u estimate --filter madgwick --no-mag` against npm ahrs (Madgwick, IMU mode)
// on synthetic motion and on the BROAD trials. Same orientation within 0.05 deg RMS. Prints what
// ran (pass/fail per part); exit 1 on any failure, 77 (skip) only when no part ran.
// ahrs quirks handled here: sampleInterval is in ms; gyro in rad/s; earth frame NWU (we are ENU:
// q_enu = Rz(+90 deg) * q_nwu); IMU mode is selected by passing mag (0,0,0); an exactly zero
// gradient gives NaN, so synthetic acc carries a tiny offset.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const AHRS = require('ahrs');
const BIN = process.env.G2U_BINARY;
const BROAD = process.env.G2U_BROAD_DIR;
const TOL_DEG = 0.05;
if (!BIN || !fs.existsSync(BIN)) {
  console.error(`G2U_BINARY not set or missing: ${BIN}`);
  process.exit(1);
}
const D2R = Math.PI / 180;
const C = Math.SQRT1_2;

function readCsv(file) {
  const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
  return { header: lines[0], rows: lines.slice(1).map((l) => l.split(',').map(Number)) };
}

function runG2u(file, rate, beta) {
  const out = execFileSync(BIN, ['estimate', '--input', file, '--rate', String(rate), '--filter', 'madgwick',
    '--no-mag', '--beta', String(beta)], { maxBuffer: 1 << 28 }).toString();
  const lines = out.trim().split('\n');
  if (lines[0] !== 't_s,qw,qx,qy,qz') throw new Error(`unexpected header ${lines[0]}`);
  return lines.slice(1).map((l) => l.split(',').map(Number));
}

function runAhrs(rows, rate, beta) {
  const f = new AHRS({ sampleInterval: 1000 / rate, algorithm: 'Madgwick', beta });
  return rows.map((r) => {
    f.update(r[1] * D2R, r[2] * D2R, r[3] * D2R, r[4], r[5], r[6], 0, 0, 0);
    const q = f.getQuaternion();
    return [C * (q.w - q.z), C * (q.x - q.y), C * (q.y + q.x), C * (q.z + q.w)];  // Rz(90) * q
  });
}

/// RMS and max angle (deg) between our rows [t,w,x,y,z] and ahrs rows [w,x,y,z].
function compare(ours, theirs) {
  if (ours.length !== theirs.length) throw new Error(`row count ${ours.length} vs ${theirs.length}`);
  let sq = 0, max = 0;
  for (let i = 0; i < ours.length; i++) {
    const [, w, x, y, z] = ours[i];
    const [rw, rx, ry, rz] = theirs[i];
    // e = q * conj(r); angle = 2 atan2(|e_xyz|, |e_w|) (acos of a dot product near 1 would turn
    // the 1e-9 output rounding into ~3e-3 deg).
    const ew = w * rw + x * rx + y * ry + z * rz;
    const ex = -w * rx + x * rw - y * rz + z * ry;
    const ey = -w * ry + x * rz + y * rw - z * rx;
    const ez = -w * rz - x * ry + y * rx + z * rw;
    const a = 2 * Math.atan2(Math.hypot(ex, ey, ez), Math.abs(ew)) / D2R;
    if (!Number.isFinite(a)) throw new Error(`non-finite angle at row ${i}`);
    sq += a * a;
    max = Math.max(max, a);
  }
  return { rms: Math.sqrt(sq / ours.length), max };
}

function synthetic(dir, rate, seconds) {
  // A busy hand: incommensurate rotations, linear acceleration; acc/gyro follow the true motion.
  const lines = ['t_s,gx,gy,gz,ax,ay,az,mx,my,mz'];
  let q = [1, 0, 0, 0];
  const dt = 1 / rate;
  const mul = (a, b) => [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
    a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
    a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
    a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
  const rot = (qq, v) => mul(mul(qq, [0, ...v]), [qq[0], -qq[1], -qq[2], -qq[3]]).slice(1);
  for (let k = 0; k < rate * seconds; k++) {
    const t = (k + 1) * dt;
    const w = [120 * Math.sin(2 * Math.PI * 0.31 * t), 90 * Math.sin(2 * Math.PI * 0.53 * t + 1),
      150 * Math.sin(2 * Math.PI * 0.17 * t + 2)];
    const n = Math.hypot(...w) * D2R * dt;
    const s = n > 0 ? Math.sin(n / 2) / (Math.hypot(...w)) : 0;
    q = mul(q, [Math.cos(n / 2), w[0] * s, w[1] * s, w[2] * s]);
    const qn = Math.hypot(...q);
    q = q.map((v) => v / qn);
    const lin = [0.3 * Math.sin(2 * Math.PI * 1.1 * t), 0.2 * Math.cos(2 * Math.PI * 0.7 * t), 0];
    const a = rot([q[0], -q[1], -q[2], -q[3]], [lin[0] + 1e-4, lin[1], 1 + lin[2]]);
    lines.push([t.toFixed(6), ...w.map((v) => v.toFixed(6)), ...a.map((v) => v.toFixed(9)), '', '', ''].join(','));
  }
  const file = path.join(dir, `synthetic_${rate}.csv`);
  fs.writeFileSync(file, lines.join('\n') + '\n');
  return file;
}

// Each part: 'pass', 'fail' or 'skip' with why. The process skips (77) only when no part ran.
const parts = [];
function check(name, rows, file, rate, beta) {
  const r = compare(runG2u(file, rate, beta), runAhrs(rows, rate, beta));
  const ok = r.rms <= TOL_DEG;
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${name} beta ${beta}: rms ${r.rms.toExponential(2)} deg, max ${r.max.toExponential(2)} deg`);
  return ok;
}
function part(name, run) {
  let result;
  try {
    result = run();
  } catch (e) {
    console.log(`FAIL ${name}: ${e.message}`);
    result = { status: 'fail' };
  }
  parts.push({ name, ...result });
}

part('synthetic', () => {
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'g2u-ahrs-'));
  try {
    const ok = [[100, 0.1], [285.714, 0.12], [1000, 0.5], [50, 0.033]].map(([rate, beta]) => {
      const file = synthetic(tmp, rate, 20);
      return check(`synthetic ${rate} Hz`, readCsv(file).rows, file, rate, beta);
    });
    return { status: ok.every(Boolean) ? 'pass' : 'fail' };
  } finally {
    fs.rmSync(tmp, { recursive: true, force: true });
  }
});

// An existing BROAD folder must hold trials: an empty or unreadable one fails, only an absent one skips.
part('BROAD', () => {
  if (!BROAD || !fs.existsSync(BROAD)) return { status: 'skip', why: `BROAD data absent at ${BROAD || '(G2U_BROAD_DIR unset)'}` };
  const trials = fs.readdirSync(BROAD).filter((f) => f.endsWith('.imu.csv')).sort();
  if (trials.length === 0) throw new Error(`no *.imu.csv trial in ${BROAD}`);
  const ok = trials.map((t) => check(t, readCsv(path.join(BROAD, t)).rows, path.join(BROAD, t), 285.714, 0.12));
  return { status: ok.every(Boolean) ? 'pass' : 'fail' };
});

console.log(`parts: ${parts.map((p) => `${p.name} ${p.status}${p.why ? ` (${p.why})` : ''}`).join(', ')}; tolerance ${TOL_DEG} deg RMS`);
if (parts.some((p) => p.status === 'fail')) process.exit(1);
if (parts.every((p) => p.status === 'skip')) {
  console.log(`SKIP: ${parts.map((p) => p.why).join('; ')}`);
  process.exit(77);
}
