// Fault matrix, the glove rows (docs/operator-guide.md "What happens when ..."): the glove silent
// for 0.2 s, 2 s and 30 s while flying, each time back with the hand moved, and a glove whose
// clock starts over (a rebooted glove: a new glove-sim process). Real processes: g2u serve (sim)
// and g2u glove-sim, paused with SIGSTOP/SIGCONT as a Wi-Fi dropout or a stalled glove would be.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { connectWs, sleep, startGloveSim, startServe, waitFor } from './lib.mjs';
import { flySim, hasAlarm, recordedCommands, startScriptedGlove } from './fault_lib.mjs';

// [t_s, pitch_deg, roll_deg, fingers]: forward, then right, the hand moving left while silent,
// level, back, and level again while silent for 30 s, then forward.
const FRAMES = [
  [0, 0, 0, 10], [9, 0, 0, 10], [10, 15, 0, 10], [20, 15, 0, 10], [21, 0, 15, 10], [27, 0, 15, 10],
  [27.5, 0, -15, 10], [35, 0, -15, 10], [36, 0, 0, 10], [40, 0, 0, 10], [41, -15, 0, 10], [50, -15, 0, 10],
  [51, 0, 0, 10], [78, 0, 0, 10], [79, 15, 0, 10], [200, 15, 0, 10],
];
const GAPS = [{ at: 14, s: 0.2 }, { at: 26, s: 2 }, { at: 44, s: 30 }];

/**
 * The gaps in the console's own record: commands come with every frame (200 Hz) and every 50 Hz
 * tick, so a run of 5+ commands 15 ms or more apart is the glove silent (only ticks decide). For
 * each: the last command before (the last frame, t_a) and the first zero command after it (t_z).
 */
function gapResponses(cmds) {
  const out = [];
  for (let i = 1; i + 5 < cmds.length; ++i) {
    const spaced = [0, 1, 2, 3, 4].every((k) => cmds[i + k].t_us - cmds[i + k - 1].t_us >= 15000);
    if (!spaced || Math.hypot(cmds[i - 1].forward, cmds[i - 1].right) < 0.3) continue;
    const z = cmds.slice(i).find((c) => c.forward === 0 && c.right === 0);
    out.push({ t_a: cmds[i - 1].t_us, t_z: z ? z.t_us : NaN });
    while (i + 1 < cmds.length && cmds[i + 1].t_us - cmds[i].t_us >= 15000) ++i;
  }
  return out;
}

test('glove silent 0.2 s / 2 s / 30 s while flying, back with the hand moved', { timeout: 150000 }, async () => {
  const serve = await startServe(['--uav', 'sim']);
  const glove = await startScriptedGlove(serve.glovePort, 'gaps', FRAMES);
  const t0 = Date.now();
  const ws = await connectWs(serve.wsPort);
  const at = (s) => sleep(Math.max(0, t0 + s * 1000 - Date.now()));
  try {
    await flySim(serve);
    assert.ok(Date.now() - t0 < 9000, 'flying before the first tilt');
    const session = (await serve.state()).session_id;

    // 0.2 s: a dropout shorter than the stale limit. Ramped to zero, no alarm; back at once.
    await at(GAPS[0].at);
    glove.proc.kill('SIGSTOP');
    await sleep(GAPS[0].s * 1000);
    glove.proc.kill('SIGCONT');
    let st = await waitFor('forward again', async () => {
      const s = await serve.state();
      return s.command.forward_m_s > 0.5 ? s : null;
    }, 1000, 10);
    assert.ok(!ws.messages.some((m) => m.msg.kind === 'alarm' && m.msg.code === 'glove_stale' && m.msg.active),
      'no glove_stale alarm for 0.2 s');

    // 2 s: hover, glove_stale; back with the hand rolled left instead of right.
    await at(GAPS[1].at);
    glove.proc.kill('SIGSTOP');
    await waitFor('the glove_stale alarm', async () => hasAlarm(await serve.state(), 'glove_stale'), 1500, 20);
    st = await serve.state();
    assert.equal(st.command.forward_m_s, 0);
    assert.equal(st.command.right_m_s, 0);
    assert.equal(st.command.motion_enabled, false);
    await sleep(GAPS[1].s * 1000 - 400);
    glove.proc.kill('SIGCONT');
    const back = Date.now();
    st = await waitFor('left, as the moved hand says', async () => {
      const s = await serve.state();
      return s.command.right_m_s < -0.5 ? s : null;
    }, 1500, 10);
    const followMs = Date.now() - back;
    assert.ok(followMs < 600, `the command followed the moved hand ${followMs} ms after frames returned`);
    await waitFor('glove_stale cleared', async () => !hasAlarm(await serve.state(), 'glove_stale'), 1000);

    // 30 s: hover, then the stale action (hold) after 3 s; the session goes on (in the air);
    // back with the hand level after it was tilted back: nothing moves until the hand says so.
    await at(GAPS[2].at);
    glove.proc.kill('SIGSTOP');
    await waitFor('the glove_lost hold', async () => hasAlarm(await serve.state(), 'glove_lost'), 5000, 50);
    st = await serve.state();
    assert.match(st.alarms.find((a) => a.code === 'glove_lost').message, /holding/);
    assert.equal(st.uav.landed, 'in_air');
    await sleep(GAPS[2].s * 1000 - 3500);
    st = await serve.state();
    assert.equal(st.session_id, session, 'no session ends while in the air');
    assert.ok(st.uav.ground_speed_m_s < 0.3, `hovering: ${st.uav.ground_speed_m_s} m/s`);
    glove.proc.kill('SIGCONT');
    await waitFor('alarms cleared', async () => {
      const s = await serve.state();
      return !hasAlarm(s, 'glove_stale') && !hasAlarm(s, 'glove_lost');
    }, 2000, 20);
    st = await serve.state();
    assert.ok(Math.abs(st.command.forward_m_s) < 0.2, `level hand after the gap: ${st.command.forward_m_s} m/s`);
    await waitFor('forward on the next tilt', async () => (await serve.state()).command.forward_m_s > 0.5, 12000, 50);

    // The console's own record: every gap ramped to zero by 150 ms after the last frame.
    await serve.post(`/api/sessions/${session}/stop`);
    await waitFor('session closed', async () => (await serve.get(`/api/sessions/${session}`)).json.live === false, 3000);
    await sleep(400);
    const gaps = gapResponses(await recordedCommands(serve, session));
    assert.ok(gaps.length >= 3, JSON.stringify(gaps));
    for (const g of gaps) assert.ok(g.t_z - g.t_a <= 151000, `zero ${(g.t_z - g.t_a) / 1000} ms after the last frame`);
  } finally {
    ws.close();
    try { glove.proc.kill('SIGCONT'); } catch { /* gone */ }
    await glove.stop();
    await serve.stop('SIGTERM');
  }
});

test('a glove whose clock starts over (rebooted) is obeyed once the old one is stale, and its gestures work', { timeout: 60000 }, async () => {
  const serve = await startServe(['--uav', 'sim']);
  let glove = await startGloveSim(serve.glovePort);
  try {
    await flySim(serve);
    const before = (await serve.state()).glove;
    await glove.stop();
    // A reboot takes longer than the stale limit: the new address is taken once the old is stale.
    await waitFor('the old glove stale', async () => (await serve.state()).glove.stale, 2000, 20);
    // The new process: seq and t_us start over, from another source port.
    glove = await startScriptedGlove(serve.glovePort, 'grip', [[0, 0, 0, 10], [2, 0, 0, 10], [2.5, 0, 0, 95], [6, 0, 0, 95]]);
    await waitFor('the new glove obeyed', async () => {
      const s = await serve.state();
      return !s.glove.stale && s.glove.frames > before.frames + 100 ? s : null;
    }, 3000, 20);
    await waitFor('the grip closes the gripper', async () => (await serve.state()).uav.gripper_closed, 6000, 50);
    const st = await serve.state();
    assert.equal(st.hand.reference_set, true);
    assert.ok(!hasAlarm(st, 'glove_intruder'), JSON.stringify(st.alarms));
  } finally {
    await glove.stop();
    await serve.stop('SIGTERM');
  }
});
