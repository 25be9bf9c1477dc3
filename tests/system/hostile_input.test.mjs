// Hostile input on the console's UDP ports: random bytes, truncated and wrong-shape JSON,
// oversized datagrams and floods are counted by reason and never crash the console or stop it
// from obeying the real glove; complete, valid frames with the obeyed glove's id from another
// address change nothing (the glove is pinned to its address: docs/operator-guide.md, "Faults").
import assert from 'node:assert/strict';
import crypto from 'node:crypto';
import { test } from 'node:test';
import { startGloveSim, startServe, udpSocket, sleep, waitFor } from './lib.mjs';
import { flySim, hasAlarm } from './fault_lib.mjs';

const VALID = JSON.stringify({
  v: 1, glove: 'ATTACKER', seq: 1, t_us: 1000,
  imu: { wrist: { acc: [0, 0, 1], gyr: [0, 0, 0] } },
});

function hostileDatagrams() {
  const out = [];
  for (let i = 0; i < 300; ++i) out.push({ why: 'random', buf: crypto.randomBytes(1 + (i % 200)) });
  for (let i = 1; i < VALID.length; i += 7) out.push({ why: 'truncated', buf: Buffer.from(VALID.slice(0, i)) });
  const shapes = [
    { v: 1, glove: 'X', seq: 'one', t_us: 1, imu: { wrist: { acc: [0, 0, 1], gyr: [0, 0, 0] } } },
    { v: 1, glove: 'X', seq: 1, t_us: 1, imu: { index: { acc: [0, 0, 1], gyr: [0, 0, 0] } } },
    { v: 1, glove: 'X', seq: 1, t_us: 1, imu: { wrist: { acc: [0, 0], gyr: [0, 0, 0] } } },
    { v: 2, glove: 'X', seq: 1, t_us: 1, imu: { wrist: { acc: [0, 0, 1], gyr: [0, 0, 0] } } },
    { v: 1, glove: 'X', seq: 1, t_us: 1, imu: { wrist: { acc: [0, 0, 99], gyr: [0, 0, 0] } } },
    { v: 1, glove: 'X', seq: 1, t_us: 1, imu: { pinky: { acc: [0, 0, 1], gyr: [0, 0, 0] } } },
    [1, 2, 3], 'a string', 42, null,
  ];
  for (const s of shapes) for (let k = 0; k < 20; ++k) out.push({ why: 'shape', buf: Buffer.from(JSON.stringify(s)) });
  for (let k = 0; k < 50; ++k) out.push({ why: 'oversized', buf: Buffer.from(VALID.replace('"ATTACKER"', `"${'A'.repeat(1500)}"`)) });
  return out;
}

test('hostile glove datagrams are rejected by reason while the real glove keeps control', async () => {
  const serve = await startServe(['--no-record']);
  const glove = await startGloveSim(serve.glovePort, { scenario: 'still' });
  const attacker = await udpSocket();
  try {
    await waitFor('the glove streams', async () => (await serve.state()).glove.frames > 200);
    await serve.post('/api/pose/reset');
    const before = await serve.state();
    const datagrams = hostileDatagrams();
    // Three rounds, the last one as a burst (a flood), with the real glove streaming throughout.
    for (let round = 0; round < 3; ++round) {
      for (const d of datagrams) {
        await attacker.send(d.buf, serve.glovePort);
        if (round < 2) await sleep(0);
      }
    }
    await sleep(300);
    const after = await serve.state();
    const rejected = after.glove.rejected;
    for (const reason of ['malformed_json', 'oversized', 'wrong_type', 'missing_wrist', 'wrong_array_length',
      'wrong_version', 'out_of_range', 'unknown_imu']) {
      assert.ok((rejected[reason] ?? 0) > 0, `no ${reason} counted: ${JSON.stringify(rejected)}`);
    }
    const total = Object.values(rejected).reduce((a, b) => a + b, 0);
    assert.ok(total <= 3 * datagrams.length, `more rejects (${total}) than hostile datagrams sent`);
    // The real glove is still obeyed, fresh, and control latency stayed small.
    assert.equal(after.glove.id, 'G2U-SIM');
    assert.equal(after.glove.stale, false);
    assert.ok(after.glove.frames > before.glove.frames + 50, 'the real glove stopped being processed');
    assert.ok(after.health.glove_to_setpoint_us.p99 < 5000, `p99 ${after.health.glove_to_setpoint_us.p99} us`);
    assert.ok(!after.alarms.some((a) => a.code === 'glove_stale'), JSON.stringify(after.alarms));
    // The attacker's one valid-looking glove id is listed among the others, not obeyed.
    assert.ok(after.glove.other_gloves.length <= 16);
  } finally {
    attacker.close();
    await glove.stop();
    const { code } = await serve.stop();
    assert.equal(code, 0, serve.output());
  }
});

test('an intruder with the obeyed glove\'s id and complete valid frames from another address changes nothing', async () => {
  const serve = await startServe(['--no-record']);
  const glove = await startGloveSim(serve.glovePort, { scenario: 'still' });
  const intruder = await udpSocket();
  try {
    const flying = await flySim(serve);
    const gripper0 = flying.uav.gripper_closed;
    const q0 = flying.hand.q;
    const pos0 = flying.uav.pos_ned_m;
    // 2 s at 200 Hz of what a real glove would send to fly forward and right, close the gripper
    // and set a new reference pose: wrist pitched and rolled 30 deg, fingers bent 90 deg, the Reset
    // button held; seq and t_us running ahead of the real glove's.
    const s30 = Math.sin(Math.PI / 6), c30 = Math.cos(Math.PI / 6);
    const finger = { acc: [1, 0, 0], gyr: [0, 0, 0] };
    let maxSpeed = 0;
    const sent = 400;
    for (let k = 0; k < sent; ++k) {
      const f = {
        v: 1, glove: 'G2U-SIM', seq: 1_000_000 + k, t_us: 100_000_000_000 + k * 5000,
        imu: { wrist: { acc: [s30, -s30 * c30, c30 * c30], gyr: [0, 0, 0] }, thumb: finger, index: finger, middle: finger },
        bat_v: 3.9, btn: 1,
      };
      await intruder.send(Buffer.from(JSON.stringify(f)), serve.glovePort);
      if (k % 40 === 0) {
        const st = await serve.state();
        maxSpeed = Math.max(maxSpeed, Math.hypot(st.command.forward_m_s, st.command.right_m_s));
      }
      await sleep(5);
    }
    await sleep(200);
    const st = await serve.state();
    console.log(`intruder: sent ${sent}; wrong_source ${st.glove.rejected.wrong_source}; max speed ${maxSpeed}`);
    assert.equal(st.glove.rejected.wrong_source, sent, 'every intruder frame refused for its source');
    assert.ok(maxSpeed < 0.05, `the intruder moved the command: ${maxSpeed} m/s`);
    assert.ok(Math.hypot(st.command.forward_m_s, st.command.right_m_s) < 0.05, JSON.stringify(st.command));
    assert.equal(st.uav.gripper_closed, gripper0, 'the gripper did not move');
    assert.ok(q0.every((x, i) => Math.abs(x - st.hand.q[i]) < 0.02), `the hand estimate moved: ${q0} -> ${st.hand.q}`);
    const drift = Math.hypot(st.uav.pos_ned_m[0] - pos0[0], st.uav.pos_ned_m[1] - pos0[1]);
    assert.ok(drift < 0.3, `the drone moved ${drift.toFixed(2)} m`);
    assert.equal(st.glove.stale, false, 'the real glove kept control');
    assert.ok(hasAlarm(st, 'glove_intruder'), JSON.stringify(st.alarms));
  } finally {
    intruder.close();
    await glove.stop();
    const { code } = await serve.stop();
    assert.equal(code, 0, serve.output());
  }
});

test('garbage on the MAVLink port never makes a link, and the console keeps serving', async () => {
  const probe = await udpSocket();
  const port = probe.port;
  probe.close();
  const serve = await startServe(['--no-record', '--uav', `mavlink:udp://127.0.0.1:${port}`]);
  const attacker = await udpSocket();
  try {
    for (let i = 0; i < 2000; ++i) {
      const buf = crypto.randomBytes(1 + (i % 280));
      if (i % 3 === 0) buf[0] = 0xfd;  // looks like a MAVLink v2 start: exercises the frame checks
      await attacker.send(buf, port);
    }
    await sleep(300);
    const s = await serve.state();
    assert.equal(s.uav.link, 'mavlink');
    assert.equal(s.uav.link_ok, false, 'garbage must never look like an autopilot');
    assert.equal(s.health.uav_link.reconnects, 0);
    const info = await serve.get('/api/info');
    assert.equal(info.status, 200);
  } finally {
    attacker.close();
    const { code } = await serve.stop();
    assert.equal(code, 0, serve.output());
  }
});
