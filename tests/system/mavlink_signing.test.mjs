// MAVLink 2 signing with real processes on loopback: g2u serve --mavlink-key and g2u drone-sim
// --mavlink-key with the same key fly (arm, takeoff, forward on a tilted hand); frames injected
// toward the console unsigned, with another key or with an old timestamp (a replay) are ignored and counted by reason and
// change nothing; a console with a key facing a drone-sim without one never takes its frames (the
// uav_signing alarm, link down, arming refused); a drone-sim with a key ignores an unsigned console.
// The frames injected here are built by this file (X.25 CRC, SHA-256 from node:crypto): a third
// implementation besides ours and node-mavlink's (tests/crosscheck).
import assert from 'node:assert/strict';
import { createHash, randomBytes } from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import { test } from 'node:test';
import { sleep, startGloveSim, startServe, tempDir, udpSocket, waitFor, writeScript } from './lib.mjs';
import { armAndTakeoff, bodyVelocity, droneLines, freeUdpPort, startDroneSim, timeline, waitConnected } from './mavlink_lib.mjs';

/** A key file (64 hex digits, mode 600) in dir. */
function keyFile(dir, name, key = randomBytes(32)) {
  const file = path.join(dir, name);
  fs.writeFileSync(file, key.toString('hex') + '\n', { mode: 0o600 });
  return { file, key };
}

function x25(bytes, crc = 0xffff) {
  for (const b of bytes) {
    let tmp = (b ^ (crc & 0xff)) & 0xff;
    tmp = (tmp ^ (tmp << 4)) & 0xff;
    crc = ((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4)) & 0xffff;
  }
  return crc;
}

const EPOCH_MS = Date.UTC(2015, 0, 1);
const CRC_EXTRA = { 0: 50, 32: 185 };

/**
 * A v2 frame from (sysid, compid) of msgid with payload; signed when key is given (link id,
 * timestamp in 10 us units: now unless given).
 */
function frame(msgid, payload, { seq = 0, sysid = 1, compid = 1, key = null, linkId = 0, ts = null } = {}) {
  const head = Buffer.from([0xfd, payload.length, key ? 1 : 0, 0, seq, sysid, compid, msgid & 0xff, (msgid >> 8) & 0xff, msgid >> 16]);
  const body = Buffer.concat([head, payload]);
  const crc = x25([CRC_EXTRA[msgid]], x25(body.subarray(1)));
  const crcBytes = Buffer.from([crc & 0xff, crc >> 8]);
  if (!key) return Buffer.concat([body, crcBytes]);
  const tail = Buffer.alloc(7);
  tail[0] = linkId;
  tail.writeUIntLE(ts ?? (Date.now() - EPOCH_MS) * 100, 1, 6);
  const sig = createHash('sha256').update(key).update(body).update(crcBytes).update(tail).digest().subarray(0, 6);
  return Buffer.concat([body, crcBytes, tail, sig]);
}

/** HEARTBEAT of a PX4 vehicle: disarmed, AUTO.LAND (main 4, sub 6). */
const landHeartbeat = () => Buffer.from([0, 0, 6, 4, 2, 12, 1, 4, 3]);
/** LOCAL_POSITION_NED 100 m up, 50 m north. */
function farPosition() {
  const b = Buffer.alloc(28);
  b.writeUInt32LE(1, 0);
  b.writeFloatLE(50, 4);
  b.writeFloatLE(0, 8);
  b.writeFloatLE(-100, 12);
  return b;
}

const signing = (st) => st.health.uav_link.signing;
const hasAlarm = (st, code) => st.alarms.some((a) => a.code === code);

async function signedConsole(dir, keyPath, droneArgs) {
  const mavPort = await freeUdpPort();
  const serve = await startServe(['--uav', `mavlink:udp://127.0.0.1:${mavPort}`, '--mavlink-key', keyPath]);
  const drone = await startDroneSim(mavPort, droneArgs);
  return { serve, drone, mavPort };
}

test('same key: console and drone-sim fly; injected unsigned, wrong-key and replayed frames are ignored and counted', { timeout: 120000 }, async () => {
  const dir = tempDir();
  const { file, key } = keyFile(dir, 'mavlink.key');
  const { serve, drone, mavPort } = await signedConsole(dir, file, ['--mavlink-key', file]);
  let glove;
  const intruder = await udpSocket();
  try {
    assert.match(drone.lines()[0], / signing=required$/);
    await waitConnected(serve, drone);
    // Neutral while arming and taking off, then a 15 deg forward tilt from 14 s on.
    const T0 = 14;
    glove = await startGloveSim(serve.glovePort, {
      scenario: writeScript(dir, 'fwd', timeline([[0, 0, 0, 10], [T0, 0, 0, 10], [T0 + 1, 15, 0, 10], [T0 + 60, 15, 0, 10]])),
      extra: ['--duration', '0'],
    });
    const t0 = Date.now();
    const ready = await armAndTakeoff(serve, drone, 2.5);
    assert.ok(Math.abs(ready.uav.altitude_m - 2.5) < 0.3, `altitude after takeoff ${ready.uav.altitude_m}`);
    assert.ok((Date.now() - t0) / 1000 < T0, 'took off after the tilt began');
    const moving = await waitFor('forward flight on the tilted hand', async () => {
      const st = await serve.state();
      return bodyVelocity(st).forward > 0.8 ? st : null;
    }, (T0 + 10) * 1000);
    const before = signing(moving);
    assert.equal(before.unsigned_policy, 'reject');
    assert.ok(before.signed_ok > 100 && before.signed_out > 50, JSON.stringify(before));
    assert.equal(before.unsigned_rejected + before.bad_signature + before.old_timestamp, 0, JSON.stringify(before));
    assert.match(moving.health.uav_link.detail, /PX4 sys 1, signed$/);
    assert.ok(!hasAlarm(moving, 'uav_signing'));

    // The intruder on the console's MAVLink port: 5 unsigned, 5 with another key, and 5 with the
    // right key as drone-sim's stream (sysid 1, compid 1, link 0) but 10 s old, as a frame recorded
    // earlier and replayed would be.
    const wrong = randomBytes(32);
    const n = 5;
    const oldTs = (Date.now() - EPOCH_MS) * 100 - 1_000_000;
    for (let i = 0; i < n; ++i) {
      await intruder.send(frame(0, landHeartbeat(), { seq: i }), mavPort);
      await intruder.send(frame(32, farPosition(), { seq: i, key: wrong }), mavPort);
      await intruder.send(frame(32, farPosition(), { seq: i, key, ts: oldTs + i }), mavPort);
    }
    const after = await waitFor('the injected frames counted', async () => {
      const st = await serve.state();
      const s = signing(st);
      return s.unsigned_rejected >= n && s.bad_signature >= n && s.old_timestamp >= n && hasAlarm(st, 'uav_signing') ? st : null;
    }, 5000);
    const s = signing(after);
    assert.equal(s.unsigned_rejected, n, JSON.stringify(s));
    assert.equal(s.bad_signature, n, JSON.stringify(s));
    assert.equal(s.old_timestamp, n, JSON.stringify(s));
    assert.match(after.health.uav_link.detail, /ignored 5 unsigned, 5 badly signed, 5 old-timestamp frames/);
    const alarm = after.alarms.find((a) => a.code === 'uav_signing');
    assert.ok(alarm, JSON.stringify(after.alarms));
    assert.match(alarm.message, /unsigned, signed with another key, replayed or old timestamp/);

    // Nothing they said took effect: still armed, in OFFBOARD, at 2.5 m, flying forward; the
    // console still talks to drone-sim (not to the intruder, which got nothing back).
    await sleep(1500);
    const later = await serve.state();
    assert.equal(later.uav.armed, true);
    assert.equal(later.uav.mode, 'OFFBOARD');
    assert.ok(Math.abs(later.uav.altitude_m - 2.5) < 0.5, `altitude ${later.uav.altitude_m}`);
    assert.ok(bodyVelocity(later).forward > 0.8, JSON.stringify(later.uav.vel_ned_m_s));
    assert.equal(later.uav.link_ok, true);
    assert.ok(signing(later).signed_ok > s.signed_ok, 'drone-sim frames still verified');
    assert.equal(intruder.received.length, 0, 'the console replied to the intruder');
    assert.ok(!droneLines(drone).some((l) => l.startsWith('ignoring ')), droneLines(drone).join('\n'));
  } finally {
    intruder.close();
    if (glove) await glove.stop();
    await drone.stop();
    await serve.stop();
  }
  const summary = droneLines(drone).find((l) => l.startsWith('done '));
  assert.match(summary, / signed_ok=[1-9]\d* unsigned_accepted=0 unsigned_rejected=0 bad_signature=0 old_timestamp=0/);
});

test('console with a key, drone-sim without: its frames are never taken, alarm and link down', { timeout: 60000 }, async () => {
  const dir = tempDir();
  const { file } = keyFile(dir, 'mavlink.key');
  const { serve, drone } = await signedConsole(dir, file, []);
  try {
    const st = await waitFor('the uav_signing alarm', async () => {
      const x = await serve.state();
      return hasAlarm(x, 'uav_signing') && signing(x).unsigned_rejected > 20 ? x : null;
    }, 10000);
    assert.equal(st.uav.link_ok, false);
    assert.equal(st.health.uav_link.messages_in, 0);
    assert.equal(signing(st).signed_ok, 0);
    assert.match(st.alarms.find((a) => a.code === 'uav_signing').message, /^ignoring MAVLink frames \(unsigned\)/);
    assert.match(st.health.uav_link.detail, /no autopilot yet, signed; ignored \d+ unsigned frames/);
    const arm = await serve.post('/api/uav/arm');
    assert.ok(arm.status >= 400 || arm.json?.ok === false, `arm: ${arm.status} ${arm.text}`);
    await sleep(1000);
    assert.ok(!droneLines(drone).includes('gcs connected'), droneLines(drone).join('\n'));
    assert.ok(!droneLines(drone).includes('armed'));
  } finally {
    await drone.stop();
    await serve.stop();
  }
});

test('drone-sim with a key ignores an unsigned console', { timeout: 60000 }, async () => {
  const dir = tempDir();
  const { file } = keyFile(dir, 'mavlink.key');
  const mavPort = await freeUdpPort();
  const serve = await startServe(['--uav', `mavlink:udp://127.0.0.1:${mavPort}`]);
  const drone = await startDroneSim(mavPort, ['--mavlink-key', file]);
  try {
    // The console (no key) reads drone-sim's signed frames unverified, as any ground station does;
    // drone-sim does not take the console's unsigned ones.
    await waitFor('the console to hear drone-sim', async () => (await serve.state()).uav.link_ok === true, 10000);
    await waitFor('drone-sim ignoring the console', () =>
      droneLines(drone).some((l) => /^ignoring unsigned_rejected frame from sysid 255 compid 190/.test(l)), 5000);
    const arm = await serve.post('/api/uav/arm');
    assert.ok(arm.status >= 400 || arm.json?.ok === false, `arm: ${arm.status} ${arm.text}`);
    assert.ok(!droneLines(drone).includes('gcs connected'), droneLines(drone).join('\n'));
    assert.ok(!droneLines(drone).includes('armed'));
    assert.equal((await serve.state()).uav.armed, false);
  } finally {
    await drone.stop();
    await serve.stop();
  }
  const summary = droneLines(drone).find((l) => l.startsWith('done '));
  assert.match(summary, / frames_in=0 .* unsigned_rejected=[1-9]/);
});

test('a key file others can read, or a malformed one, is refused at start', { timeout: 30000 }, async () => {
  const dir = tempDir();
  const open = path.join(dir, 'open.key');
  fs.writeFileSync(open, randomBytes(32).toString('hex'), { mode: 0o644 });
  fs.chmodSync(open, 0o644);
  const bad = path.join(dir, 'bad.key');
  fs.writeFileSync(bad, 'not a key', { mode: 0o600 });
  const { start } = await import('./lib.mjs');
  for (const [args, expect] of [
    [['serve', '--http', '127.0.0.1:0', '--uav', 'mavlink:udp://127.0.0.1:1', '--mavlink-key', open], /group or others may access it \(mode 0644\): chmod 600/],
    [['drone-sim', '--mavlink', 'udpout://127.0.0.1:1', '--mavlink-key', open], /group or others may access it/],
    [['drone-sim', '--mavlink', 'udpout://127.0.0.1:1', '--mavlink-key', bad], /expected 64 hex digits/],
  ]) {
    const p = await start(args);
    const { code } = await p.exited;
    assert.equal(code, 1, p.output());
    assert.match(p.output(), expect);
    assert.ok(!p.output().includes(fs.readFileSync(open, 'utf8').slice(0, 16)), 'the key was printed');
  }
});
