// Authenticated glove frames with real processes (docs/protocol.md, "Authenticated frames";
// docs/security.md): `g2u glove pair` makes the key, `g2u serve` for that operator obeys only frames
// signed with it. The frames this test signs itself use node's own HMAC (OpenSSL), a third
// implementation beside the firmware's (mbedTLS, through g2u glove-sim) and the console's (libsodium).
// Unsigned, forged, replayed and old frames, from the pinned address and from another, never move
// the drone; the same frames signed correctly do (so the attacks were potent).
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { G2U, sleep, startGloveSim, startServe, tempDir, udpSocket, waitFor } from './lib.mjs';
import { flySim, hasAlarm } from './fault_lib.mjs';

const ID = 'G2U-01';
const DEG = Math.PI / 180;

/** A protocol v1 frame (unsigned) with the hand pitched by pitchDeg (0: flat, palm down). */
function frame(seq, tUs, pitchDeg = 0) {
  const p = pitchDeg * DEG;
  const acc = [Math.sin(p), 0, Math.cos(p)].map((x) => Number(x.toFixed(4)));
  return JSON.stringify({ v: 1, glove: ID, seq, t_us: tUs, imu: { wrist: { acc, gyr: [0, 0, 0] } }, btn: 0 });
}

/** docs/protocol.md: M = frame with `,"boot":B` before its brace; tag = HMAC-SHA256(key, M)[0..16). */
function sign(keyHex, unsignedFrame, boot) {
  const m = `${unsignedFrame.slice(0, -1)},"boot":${boot}}`;
  const tag = crypto.createHmac('sha256', Buffer.from(keyHex, 'hex')).update(m).digest('hex').slice(0, 32);
  return Buffer.from(`${m.slice(0, -1)},"mac":"${tag}"}`);
}

function g2u(args) {
  return execFileSync(G2U, args, { encoding: 'utf8' });
}

/** A glove of this test's own: signed frames at 100 Hz from one socket, pitch settable. */
async function signedGlove(port, keyHex, boot) {
  const sock = await udpSocket();
  const g = { sock, seq: 0, tUs: 1_000_000, pitch: 0, boot, key: keyHex, sent: [], running: true };
  const loop = (async () => {
    while (g.running) {
      const d = sign(g.key, frame(g.seq, g.tUs, g.pitch), g.boot);
      g.sent.push(d);
      await sock.send(d, port);
      g.seq += 1;
      g.tUs += 10_000;
      await sleep(10);
    }
  })();
  g.stop = async () => { g.running = false; await loop; sock.close(); };
  return g;
}

const speed = (st) => Math.hypot(st.command.forward_m_s, st.command.right_m_s);

test('a paired console obeys only signed fresh frames: unsigned, forged, replayed and old frames never move the drone', async () => {
  const dataDir = tempDir('g2u-auth-');
  const keyFile = path.join(dataDir, 'glove.key');
  const paired = g2u(['glove', 'pair', '--glove', ID, '--data-dir', dataDir, '--key-out', keyFile]);
  const key = fs.readFileSync(keyFile, 'utf8').trim();
  assert.match(key, /^[0-9a-f]{64}$/);
  assert.ok(paired.includes(key), 'pair prints the key once, for the firmware');
  assert.equal(fs.statSync(keyFile).mode & 0o777, 0o600);
  assert.equal(fs.statSync(path.join(dataDir, 'pairing-default.json')).mode & 0o777, 0o600);
  assert.ok(!g2u(['glove', 'status', '--data-dir', dataDir]).includes(key), 'status never shows the key');

  const serve = await startServe(['--no-record'], { dataDir });
  const attacker = await udpSocket();
  let glove = null;
  try {
    // The firmware core's signer (mbedTLS, in g2u glove-sim) is accepted.
    const sim = await startGloveSim(serve.glovePort, { extra: ['--glove-id', ID, '--key-file', keyFile, '--duration', '1'] });
    const simBoot = Number(/auth=signed boot=(\d+)/.exec(sim.output())[1]);
    await sim.exited;
    let st = await serve.state();
    assert.ok(st.glove.frames >= 150, `glove-sim's signed frames: ${st.glove.frames} used; ${JSON.stringify(st.glove)}`);
    assert.deepEqual(st.glove.auth, { required: true, paired_glove: ID, boot: simBoot, refused: 0 });

    // This test's glove (node's HMAC) takes over after a later boot, once glove-sim is stale (a glove
    // that reboots comes back from a new address), then the drone flies on it.
    await sleep(400);
    glove = await signedGlove(serve.glovePort, key, simBoot + 1);
    await waitFor('the node glove is obeyed', async () => {
      const s = await serve.state();
      return s.glove.auth.boot === simBoot + 1 && !s.glove.stale;
    }, 5000);
    await flySim(serve);
    const captured = glove.sent.slice(-150, -50);  // frames the console accepted a second ago
    const boot = glove.boot;
    const wrongKey = crypto.randomBytes(32).toString('hex');
    const before = await serve.state();
    const pos0 = before.uav.pos_ned_m;

    // Attacks, each for ~1 s at 100 Hz, tilted 30 deg (a real frame like this flies forward), from
    // the pinned address (the glove's own socket) and from another one.
    const attacks = {
      unauthenticated: (s) => Buffer.from(frame(glove.seq + 1000 + s, glove.tUs + 10_000_000, 30)),
      bad_mac: (s) => sign(wrongKey, frame(glove.seq + 1000 + s, glove.tUs + 10_000_000, 30), boot),
      replayed_old_boot: (s) => sign(key, frame(glove.seq + 1000 + s, glove.tUs + 10_000_000, 30), boot - 1),
      replayed_old_seq: (s) => sign(key, frame(Math.max(0, glove.seq - 500) + (s % 50), glove.tUs, 30), boot),
      replayed_captured: (s) => captured[s % captured.length],
    };
    let sent = 0;
    let maxSpeed = 0;
    for (const [name, make] of Object.entries(attacks)) {
      for (let s = 0; s < 100; ++s) {
        await glove.sock.send(make(s), serve.glovePort);
        await attacker.send(make(s + 100), serve.glovePort);
        sent += 2;
        if (s % 20 === 0) maxSpeed = Math.max(maxSpeed, speed(await serve.state()));
        await sleep(10);
      }
      console.log(`attack ${name}: sent 200; max commanded speed so far ${maxSpeed.toFixed(3)} m/s`);
    }
    await sleep(200);
    st = await serve.state();
    const r = st.glove.rejected;
    console.log(`rejected ${JSON.stringify(r)}; auth ${JSON.stringify(st.glove.auth)}`);
    assert.ok(maxSpeed < 0.05, `an attack moved the command: ${maxSpeed} m/s`);
    assert.ok(speed(st) < 0.05, JSON.stringify(st.command));
    const drift = Math.hypot(st.uav.pos_ned_m[0] - pos0[0], st.uav.pos_ned_m[1] - pos0[1]);
    assert.ok(drift < 0.3, `the drone moved ${drift.toFixed(2)} m`);
    assert.equal(r.unauthenticated, 200);
    assert.equal(r.bad_mac, 200);
    assert.equal(r.replayed, 600, 'old boot, old seq and the captured frames, all refused as replayed');
    assert.equal(st.glove.auth.refused, sent);
    assert.equal(st.glove.stale, false, 'the real glove kept control');
    assert.ok(hasAlarm(st, 'glove_auth'), JSON.stringify(st.alarms));
    const message = st.alarms.find((a) => a.code === 'glove_auth').message;
    for (const kind of ['without an authentication tag', 'forged', 'replayed']) assert.ok(message.includes(kind), message);
    assert.ok(!JSON.stringify(st).includes(key), 'the key is never served');

    // The positive control: the same tilt from the real glove, correctly signed, flies.
    glove.pitch = 30;
    const moved = await waitFor('the signed tilt moves the command', async () => {
      const s = await serve.state();
      return speed(s) > 0.2 ? s : null;
    }, 8000);
    console.log(`signed tilt: ${speed(moved).toFixed(2)} m/s`);
    glove.pitch = 0;
    const accepted = glove.sent.slice(-100);  // tilted frames the console obeyed
    await waitFor('the glove_auth alarm clears after 5 s of quiet', async () => !hasAlarm(await serve.state(), 'glove_auth'), 9000);
    await glove.stop();
    glove = null;
    assert.equal((await serve.stop()).code, 0, serve.output());
    assert.ok(!serve.output().includes(key), 'the key is never logged');

    // The resume mark survives the restart: frames accepted before it are replays after it.
    const pairing = JSON.parse(fs.readFileSync(path.join(dataDir, 'pairing-default.json'), 'utf8'));
    assert.equal(pairing.resume.boot, boot);
    const again = await startServe(['--no-record'], { dataDir });
    try {
      for (const d of accepted) await attacker.send(d, again.glovePort);
      await sleep(300);
      const s2 = await again.state();
      assert.equal(s2.glove.rejected.replayed, accepted.length, JSON.stringify(s2.glove));
      assert.equal(s2.glove.frames, 0, 'no frame from before the restart was used');
    } finally {
      assert.equal((await again.stop()).code, 0, again.output());
    }
  } finally {
    attacker.close();
    if (glove) await glove.stop();
    if (serve.proc.exitCode === null) await serve.stop();
  }
});

test('an unpaired console takes unsigned and signed frames and says they are not authenticated', async () => {
  const serve = await startServe(['--no-record']);
  const glove = await signedGlove(serve.glovePort, crypto.randomBytes(32).toString('hex'), 5);
  try {
    const st = await waitFor('signed frames used', async () => {
      const s = await serve.state();
      return s.glove.frames > 50 ? s : null;
    }, 5000);
    assert.deepEqual(st.glove.auth, { required: false, paired_glove: null, boot: null, refused: 0 });
    assert.ok(!('unauthenticated' in st.glove.rejected), JSON.stringify(st.glove.rejected));
  } finally {
    await glove.stop();
    assert.equal((await serve.stop()).code, 0, serve.output());
  }
});

test('a pairing others can read, or a broken one, stops the console at start with a clear error', async () => {
  const dataDir = tempDir('g2u-auth-bad-');
  g2u(['glove', 'pair', '--glove', ID, '--data-dir', dataDir]);
  const file = path.join(dataDir, 'pairing-default.json');
  assert.throws(() => g2u(['glove', 'pair', '--glove', ID, '--data-dir', dataDir]), /already paired/s);
  fs.chmodSync(file, 0o644);
  await assert.rejects(startServe(['--no-record'], { dataDir }), /chmod 600/);
  fs.writeFileSync(file, '{"glove":"G2U-01","key":"nothex"}', { mode: 0o600 });
  fs.chmodSync(file, 0o600);
  await assert.rejects(startServe(['--no-record'], { dataDir }), /64 hex digits/);
  // Unpairing returns to unauthenticated frames.
  assert.match(g2u(['glove', 'unpair', '--data-dir', dataDir]), /unpaired/);
  assert.match(g2u(['glove', 'status', '--data-dir', dataDir]), /not paired/);
});
