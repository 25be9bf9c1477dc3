// Alarms heard and seen from a background tab (dashboard_e2e.mjs): the page records its calls to
// speechSynthesis.speak and OscillatorNode.start (an init script), sound is enabled by a click as
// browsers require, the toggle is kept across a reload; then the glove goes silent (its glove-sim
// is stopped) and the page must speak each glove alarm raised ("glove stale"; "glove lost" too where
// the console raises it) once, beep, and put the alarm count in its title and a red favicon.
import { join } from 'node:path';
import { ART, check, get, sleep, start_glove_sim, wait_until, watch_console } from './e2e_lib.mjs';

const RECORDER = () => {
  window.__g2u_audio = { speak: [], osc: 0 };
  const synth = window.speechSynthesis;
  if (synth) {
    const speak = synth.speak.bind(synth);
    synth.speak = (u) => {
      window.__g2u_audio.speak.push(u.text);
      speak(u);
    };
  }
  if (window.OscillatorNode) {
    const start = OscillatorNode.prototype.start;
    OscillatorNode.prototype.start = function (...a) {
      window.__g2u_audio.osc++;
      return start.apply(this, a);
    };
  }
};

const audio = (p) => p.evaluate(() => ({ ...window.__g2u_audio, title: document.title, icon: document.querySelector('link[rel=icon]')?.href ?? '' }));
const sound_state = (p) => p.getAttribute('[data-testid=sound-toggle]', 'data-state');
const glove_alarms = (st) => (st.alarms ?? []).filter((a) => /^glove_(stale|lost)$/.test(a.code)).map((a) => a.code);

export async function alarm_sound_checks(page, base, glove_port) {
  const p = await page.context().newPage();
  watch_console(p, 'alarm page');
  await p.addInitScript(RECORDER);
  const glove = start_glove_sim(glove_port, 'tilts');
  try {
    const fresh = await wait_until(async () => { const st = await get(base, '/api/state'); return !st.glove.stale && glove_alarms(st).length === 0; }, 10000);
    check(!!fresh, 'alarms: a glove-sim feeds the console, no glove alarm');
    await p.goto(`${base}/#/live`);
    await p.waitForSelector('[data-testid=sound-toggle]');
    await sleep(500);
    const locked = await sound_state(p);
    const idle = await audio(p);
    check(locked === 'locked' && idle.speak.length === 0, `alarms: before any click sound waits for one (${locked}, ${idle.speak.length} spoken; title "${idle.title}")`);
    // the first click unlocks sound (and leaves it on); the next ones toggle it, kept across a reload
    await p.click('[data-testid=sound-toggle]');
    const on = await sound_state(p);
    await p.click('[data-testid=sound-toggle]');
    const off = await sound_state(p);
    const stored = await p.evaluate(() => localStorage.getItem('g2u.alarm_sound'));
    await p.reload();
    await p.waitForSelector('[data-testid=sound-toggle]');
    const after_reload = await sound_state(p);
    await p.click('[data-testid=sound-toggle]');
    const on_again = await sound_state(p);
    check(on === 'on' && off === 'off' && stored === 'off' && after_reload === 'off' && on_again === 'on',
      `alarms: the sound toggle unlocks, switches and is kept (${on}, ${off}, stored ${stored}, after reload ${after_reload}, ${on_again})`);
    const before = await audio(p);
    // the glove goes silent: glove_stale at once; glove_lost after safety.stale_action_after_ms (3 s)
    // where the console asks for the stale action (a flying UAV); each alarm raised is spoken once
    // however many snapshots (30 Hz) carry it
    glove.proc.kill('SIGINT');
    const raised = new Set();
    const t_end = Date.now() + 5000;
    while (Date.now() < t_end) {
      glove_alarms(await get(base, '/api/state')).forEach((c) => raised.add(c));
      await sleep(100);
    }
    await sleep(300);
    const heard = await audio(p);
    const spoken = heard.speak.slice(before.speak.length);
    const times = (code) => spoken.filter((t) => t.toLowerCase().includes(code.replace(/_/g, ' '))).length;
    const each = [...raised].map((c) => `${c} ${times(c)}x`);
    check(raised.has('glove_stale') && [...raised].every((c) => times(c) === 1) && spoken.length === raised.size,
      `alarms: each glove alarm raised is spoken once in 5 s (${each.join(', ') || 'none raised'}: ${spoken.map((t) => JSON.stringify(t)).join(', ') || 'nothing spoken'})`);
    check(heard.osc > before.osc, `alarms: a WebAudio tone sounds with them (${heard.osc - before.osc} oscillator starts)`);
    check(/^⚠ \d+ alarms? · Glove2UAV$/.test(heard.title) && before.title === 'Glove2UAV console',
      `alarms: the title shows the alarm state ("${before.title}" -> "${heard.title}")`);
    check(heard.icon.startsWith('data:image/png') && heard.icon !== before.icon, 'alarms: the favicon changes with the alarms (a canvas drawing)');
    await p.screenshot({ path: join(ART, 'alarms_live.png') });
  } finally {
    if (glove.proc.exitCode === null) glove.proc.kill('SIGINT');
    await p.close();
  }
}
