// The WebSocket state stream of a real g2u serve: its rate, its shape, its events, and a client
// that never reads, which must not delay the other clients or control. Every message received is
// checked against docs/openapi.json by lib.mjs's connectWs.
import assert from 'node:assert/strict';
import { after, before, test } from 'node:test';
import {
  connectWs, percentile, sleep, snapshotProblems, stalledWsClient, startConsoleWithGlove, startGloveSim, stopConsoleWithGlove, udpSocket, waitFor,
} from './lib.mjs';

let serve;
let glove;

before(async () => ({ serve, glove } = await startConsoleWithGlove()));

after(async () => {
  const r = await stopConsoleWithGlove(serve, glove);
  assert.equal(r?.code, 0, serve?.output());
});

const states = (client, fromMs = 0) => client.messages.filter((m) => m.msg.type === 'state' && m.at >= fromMs);

/** Messages per second over [fromMs, toMs] and the largest gap between consecutive ones. */
function rateOf(list, fromMs, toMs) {
  const inWindow = list.filter((m) => m.at >= fromMs && m.at < toMs);
  let maxGap = 0;
  for (let i = 1; i < inWindow.length; ++i) maxGap = Math.max(maxGap, inWindow[i].at - inWindow[i - 1].at);
  return { hz: inWindow.length / ((toMs - fromMs) / 1000), maxGapMs: maxGap, n: inWindow.length };
}

test('state messages at 30 Hz +-15 % over 3 s, each a StateSnapshot of docs/openapi.json', async () => {
  const client = await connectWs(serve.wsPort);
  try {
    await sleep(300);  // settle after the handshake
    const from = Date.now();
    await sleep(3000);
    const to = Date.now();
    const r = rateOf(states(client), from, to);
    assert.ok(r.hz >= 30 * 0.85 && r.hz <= 30 * 1.15, `state rate ${r.hz.toFixed(1)} Hz (${r.n} messages)`);
    assert.ok(r.maxGapMs < 150, `largest gap ${r.maxGapMs} ms`);
    const all = states(client, from);
    for (const m of [all[0], all[Math.floor(all.length / 2)], all.at(-1)]) assert.deepEqual(snapshotProblems(m.msg), []);
    // The stream is live: t_ms advances and the glove keeps counting.
    assert.ok(all.at(-1).msg.t_ms - all[0].msg.t_ms >= 2500, `t_ms ${all[0].msg.t_ms}..${all.at(-1).msg.t_ms}`);
    assert.ok(all.at(-1).msg.glove.frames > all[0].msg.glove.frames);
    assert.ok(all.at(-1).msg.health.ws_clients >= 1);
  } finally {
    client.close();
  }
});

test('events arrive as they happen: pose, uav, config, alarm glove_stale raised and cleared', async () => {
  const client = await connectWs(serve.wsPort);
  const events = (kind) => client.messages.filter((m) => m.msg.type === 'event' && m.msg.kind === kind).map((m) => m.msg);
  try {
    let sent = Date.now();
    assert.equal((await serve.post('/api/pose/reset')).status, 202);
    const pose = await waitFor('pose event', () => events('pose')[0], 2000);
    assert.equal(pose.action, 'reset');
    assert.equal(typeof pose.t_ms, 'number');
    assert.ok(Date.now() - sent < 1000);

    assert.equal((await serve.post('/api/uav/arm')).status, 200);
    const uav = await waitFor('uav event', () => events('uav').find((e) => e.action === 'arm'), 2000);
    assert.equal(uav.result, 'accepted', JSON.stringify(uav));
    assert.equal((await serve.post('/api/uav/disarm')).status, 200);
    await waitFor('disarm event', () => events('uav').find((e) => e.action === 'disarm'), 2000);

    assert.equal((await serve.put('/api/config', { haptics: { min_on_ms: 400 } })).status, 200);
    const cfg = await waitFor('config event', () => events('config')[0], 2000);
    assert.deepEqual(cfg.changed, { haptics: { min_on_ms: 400 } });

    await glove.stop();
    sent = Date.now();
    const raised = await waitFor('glove_stale alarm', () => events('alarm').find((e) => e.code === 'glove_stale' && e.active), 3000);
    assert.equal(typeof raised.message, 'string');
    const s = await serve.state();
    assert.ok(s.alarms.some((a) => a.code === 'glove_stale'), JSON.stringify(s.alarms));
    assert.equal(s.glove.stale, true);

    glove = await startGloveSim(serve.glovePort, { scenario: 'still' });
    await waitFor('glove_stale cleared', () => events('alarm').find((e) => e.code === 'glove_stale' && !e.active), 3000);
    await waitFor('no alarm in the snapshot', async () => !(await serve.state()).alarms.some((a) => a.code === 'glove_stale'));
  } finally {
    client.close();
  }
});

test('a client that never reads does not delay other clients or control; its skipped messages are counted', async () => {
  // Other gloves streaming too (valid frames, foreign ids): the console lists at most 16 of them,
  // so a flood of ids cannot blow up the snapshot. The stalled client fills its small kernel
  // buffers (the hub sets 64 kB send buffers) and then the hub's 128 kB queue within seconds.
  const udp = await udpSocket();
  let seq = 0;
  const flood = async () => {
    for (let i = 0; i < 3000; ++i) {
      const f = { v: 1, glove: `FLOOD-${String(i).padStart(6, '0')}`, seq, t_us: 1000000 + seq * 5000,
        imu: { wrist: { acc: [0, 0, 1], gyr: [0, 0, 0] } } };
      await udp.send(Buffer.from(JSON.stringify(f)), serve.glovePort);
    }
    ++seq;
  };
  const stalled = await stalledWsClient(serve.wsPort);
  const good = await connectWs(serve.wsPort);
  try {
    const initial = await serve.state();
    assert.equal(initial.health.ws_clients, 2);
    const skipped0 = initial.health.ws_messages_skipped;
    const from = Date.now();
    const controlMs = [];
    while (Date.now() - from < 9000) {
      await flood();
      const t = Date.now();
      const r = await serve.post('/api/pose/reset');  // control path through the loop
      controlMs.push(Date.now() - t);
      assert.equal(r.status, 202);
      await sleep(300);
    }
    const to = Date.now();
    const after = await serve.state();
    assert.equal(after.glove.other_gloves.length, 16, 'the other gloves listed are capped');
    assert.ok(after.glove.other_gloves_unlisted_frames > 0);
    assert.ok(after.health.ws_messages_skipped > skipped0,
      `ws_messages_skipped ${skipped0} -> ${after.health.ws_messages_skipped}: the stalled client was never skipped`);
    const r = rateOf(states(good), from, to);
    assert.ok(r.hz >= 30 * 0.85, `the reading client got ${r.hz.toFixed(1)} Hz while the other stalled`);
    assert.ok(r.maxGapMs < 250, `the reading client waited ${r.maxGapMs} ms between two states`);
    assert.ok(after.health.glove_to_setpoint_us.p99 < 2000, `glove_to_setpoint p99 ${after.health.glove_to_setpoint_us.p99} us`);
    assert.ok(after.glove.rate_hz > 180, `obeyed glove rate ${after.glove.rate_hz} Hz`);
    assert.ok(percentile(controlMs, 99) < 250, `POST /api/pose/reset took up to ${Math.max(...controlMs)} ms`);
    // After enough consecutive skips the hub gives the stalled client up.
    await waitFor('the stalled client dropped', async () => (await serve.state()).health.ws_clients === 1, 15000, 200);
  } finally {
    stalled.close();
    good.close();
    udp.close();
  }
});
