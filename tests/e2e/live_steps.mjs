// The dashboard's live view and settings pages, driven in the browser (dashboard_e2e.mjs): the
// go/no-go checklist, the autopilot log, orientation, Reset pose, Arm (refused, then accepted),
// Takeoff and its progress, Hold; the settings form shows the API's validation message.
import { join } from 'node:path';
import { ART, DEV_URL, check, get, num, report, sleep } from './e2e_lib.mjs';

// The checklist as the page shows it: the headline, the failing items, the Takeoff button.
async function checklist_shown(page) {
  return page.evaluate(() => {
    const btn = document.querySelector('[data-testid=btn-takeoff]');
    return {
      headline: document.querySelector('[data-testid=preflight-go]')?.textContent ?? '',
      failing: [...document.querySelectorAll('[data-testid=preflight-items] li[data-state=fail]')].map((li) => li.title),
      takeoff_disabled: !!btn?.disabled,
      takeoff_title: btn?.title ?? '',
    };
  });
}
// The live view fits the 1280x720 window without scrolling (noted at each step, checked at the end).
const layout_misfits = [];
async function note_fit(page, step) {
  const d = await page.evaluate(() => ({ w: document.documentElement.scrollWidth, h: document.documentElement.scrollHeight }));
  if (d.w > 1280 || d.h > 720) layout_misfits.push(`${step} ${d.w}x${d.h}`);
}

const headline_is = (page, want, timeout = 5000) =>
  page.waitForFunction((w) => document.querySelector('[data-testid=preflight-go]')?.textContent === w, want, { timeout }).catch(() => {});

// Arm through its confirmation dialog; 'armed', 'refused' (the page shows an error answer) or 'timeout'.
async function arm_through_dialog(page, base, shot) {
  await page.click('[data-testid=btn-arm]');
  await page.waitForSelector('[data-testid=confirm-dialog]');
  if (shot) await page.screenshot({ path: join(ART, shot) });
  report.expected_http_errors = 1; // a console that waits for the vehicle answers a refusal with 409
  await page.click('[data-testid=confirm-ok]');
  let outcome = 'timeout';
  for (let i = 0; i < 150 && outcome === 'timeout'; i++) {
    if ((await get(base, '/api/state')).uav.armed) outcome = 'armed';
    else if (await page.$('[data-testid=action-result].bad')) outcome = 'refused';
    else await sleep(100);
  }
  await sleep(100);
  report.expected_http_errors = 0;
  return outcome;
}

export async function live_checks(page, base) {
  await page.goto(`${base}/#/live`);
  await page.waitForFunction(() => document.querySelector('[data-testid=tilt-forward]')?.textContent !== '–', null, { timeout: 10000 });
  // before Reset pose and arming: the checklist (a console that sends one) says NO-GO
  const s0 = await get(base, '/api/state');
  const has_checklist = Array.isArray(s0.preflight?.items);
  // the dev mock must show all of it, unless it plays an older console (MOCK_OLD_CONSOLE)
  const dev_strict = !!DEV_URL && !(await get(base, '/api/info')).mock_old_console;
  if (dev_strict) check(has_checklist && s0.uav.flight_phase !== undefined, 'live: the dev mock sends the preflight checklist and the flight phase');
  if (has_checklist) {
    await headline_is(page, 'NO-GO');
    const c = await checklist_shown(page);
    check(c.headline === 'NO-GO' && c.failing.length > 0, `live: the checklist says NO-GO before Reset pose and arming (${c.headline}: ${c.failing.join('; ')})`);
    check(c.takeoff_disabled && /^Not ready: \S/.test(c.takeoff_title), `live: Takeoff is disabled, its tooltip names the first failing item (${c.takeoff_title})`);
    await page.screenshot({ path: join(ART, 'live_nogo.png') });
    await note_fit(page, 'NO-GO');
  } else {
    console.log('# the console sends no preflight checklist (older console): the NO-GO/GO checks are skipped');
  }
  // the glove panel says whether glove frames are authenticated (docs/security.md)
  await page.waitForFunction(() => document.querySelector('[data-testid=glove-auth]')?.textContent !== '–', null, { timeout: 5000 }).catch(() => {});
  const auth = await page.evaluate(() => {
    const e = document.querySelector('[data-testid=glove-auth]');
    return { text: e?.textContent ?? '', cls: e?.className ?? '', title: e?.getAttribute('title') ?? '' };
  });
  if (s0.glove?.auth?.required)
    check(auth.text.startsWith(`signed (${s0.glove.auth.paired_glove}`), `live: the glove panel names the paired glove (${auth.text})`);
  else
    check(auth.text === 'NOT AUTHENTICATED' && /\bbad\b/.test(auth.cls) && auth.title.includes('g2u glove pair'),
      `live: the glove panel warns that frames are not authenticated (${auth.text}, ${auth.cls})`);
  // the autopilot's messages: warning and worse highlighted (the mock boots with a pre-arm warning)
  const warned = (s0.autopilot_messages ?? []).filter((m) => m.severity <= 4);
  if (warned.length || dev_strict) {
    await page.waitForSelector('[data-testid=autopilot-log] .aplog-line.warn, [data-testid=autopilot-log] .aplog-line.bad', { timeout: 5000 }).catch(() => {});
    const hl = await page.evaluate(() => [...document.querySelectorAll('[data-testid=autopilot-log] .aplog-line')]
      .map((e) => ({ cls: e.className, sev: Number(e.getAttribute('data-severity')), text: e.textContent, bg: getComputedStyle(e).backgroundColor })));
    const warn = hl.find((l) => l.sev === 4);
    const all_marked = hl.every((l) => (l.sev <= 3) === /\bbad\b/.test(l.cls) && (l.sev === 4) === /\bwarn\b/.test(l.cls));
    check(!!warn && /\bwarn\b/.test(warn.cls) && warn.bg !== 'rgba(0, 0, 0, 0)' && all_marked,
      `live: the autopilot log highlights a warning (${warn ? `${warn.text}, ${warn.bg}` : `none of ${hl.length} lines`})`);
  } else {
    console.log('# the autopilot sent no warning: the log highlight check is skipped');
  }

  // relative angles exist once a reference pose is set: press R (the shortcut) first
  await page.keyboard.press('r');
  await sleep(300);
  const samples = [];
  for (let i = 0; i < 20; i++) {
    samples.push([num(await page.textContent('[data-testid=tilt-forward]')), num(await page.textContent('[data-testid=tilt-right]'))]);
    await sleep(200);
  }
  const span = (k) => Math.max(...samples.map((s) => s[k])) - Math.min(...samples.map((s) => s[k]));
  check(Math.max(span(0), span(1)) > 5, `live: orientation changes as the hand tilts (span fwd ${span(0).toFixed(1)}°, right ${span(1).toFixed(1)}°)`);
  const gl = await page.evaluate(() => !!document.querySelector('[data-testid=hand3d] canvas'));
  check(gl, 'live: the 3D hand is drawn (WebGL canvas)');
  // the hand in skin colour (palm, fingers), its ghost at the reference pose in translucent blue,
  // and how far apart they are in words
  const hand = await page.evaluate(() => {
    const c = document.querySelector('[data-testid=hand3d] canvas');
    const k = document.createElement('canvas');
    k.width = c.width;
    k.height = c.height;
    const g = k.getContext('2d');
    g.drawImage(c, 0, 0);
    const d = g.getImageData(0, 0, k.width, k.height).data;
    let skin = 0, ghost = 0;
    for (let i = 0; i < d.length; i += 4) {
      const [r, gr, b] = [d[i], d[i + 1], d[i + 2]];
      if (r > 150 && gr > 90 && gr < r - 30 && b < gr - 20) skin++;
      else if (b > r + 40 && b > gr + 10 && r < 200) ghost++;
    }
    return { share: skin / (k.width * k.height), ghost, label: document.querySelector('[data-testid=hand-from-reference]')?.textContent ?? '' };
  });
  check(hand.share > 0.03 && /^\d+° from the reference \(ghost\)$/.test(hand.label),
    `live: the hand is drawn in skin colour (${(hand.share * 100).toFixed(1)} % of the view) with its distance to the reference ghost (${hand.label}; ${hand.ghost} bluish px)`);
  await page.screenshot({ path: join(ART, 'live.png') });

  // Reset pose (button): the angles right after are small, relative to the new reference
  const t_click = Date.now();
  await page.click('[data-testid=btn-reset-pose]');
  await page.waitForSelector('[data-testid=toast]', { timeout: 3000 });
  const toast = await page.textContent('[data-testid=toast]');
  check(/Reset pose: sent/.test(toast ?? ''), `live: Reset pose accepted (${toast})`);
  const s = await get(base, '/api/state');
  // the hand keeps moving: right after the reset q_rel may differ from identity by at most what it
  // turned since the click (its angular rate times the elapsed time), plus a margin
  const elapsed_s = (Date.now() - t_click) / 1000;
  const w = Math.min(1, Math.abs(s.hand.q_rel[0]) / Math.hypot(...s.hand.q_rel));
  const angle_deg = (2 * Math.acos(w) * 180) / Math.PI;
  const bound_deg = Math.hypot(...s.hand.rate_deg_s) * elapsed_s * 1.5 + 3;
  check(s.hand.reference_set && angle_deg < bound_deg,
    `live: after Reset pose q_rel is near identity (${angle_deg.toFixed(1)}° < ${bound_deg.toFixed(1)}° after ${elapsed_s.toFixed(2)} s)`);

  // Arm and Takeoff through their confirmation dialogs, then Hold with the space key. A refused
  // arm (the mock refuses the first one) shows the autopilot's reason; once ready, arm again.
  let arm = await arm_through_dialog(page, base, 'live_confirm_arm.png');
  if (arm === 'refused') {
    const line = await page.textContent('[data-testid=action-result]');
    const toast_text = await page.textContent('[data-testid=toast]').catch(() => '');
    const reason = dev_strict ? /^Arm refused: PreArm: Need Position Estimate/ : /^Arm refused: \S/;
    check(reason.test(line ?? '') && toast_text === line, `live: a refused Arm shows the autopilot's reason (${line})`);
    await page.screenshot({ path: join(ART, 'live_arm_refused.png') });
    await note_fit(page, 'arm refused');
    const logged = await page.textContent('[data-testid=autopilot-log]');
    if (dev_strict) check(/PreArm: Need Position Estimate/.test(logged ?? ''), 'live: the refusal is in the autopilot log too');
    // the autopilot gets ready (the mock: 3 s after the refusal): nothing fails but the arming itself
    let blocking = [];
    for (let i = 0; i < 100; i++) {
      blocking = ((await get(base, '/api/state')).preflight?.items ?? []).filter((it) => it.state === 'fail' && it.id !== 'armed');
      if (!blocking.length) break;
      await sleep(200);
    }
    if (blocking.length) console.log(`# still failing before the second arm: ${blocking.map((it) => `${it.label}: ${it.detail}`).join('; ')}`);
    if (has_checklist && !blocking.length) {
      // ready but not armed: GO, and Takeoff still waits for Arm
      await headline_is(page, 'GO');
      const c = await checklist_shown(page);
      check(c.headline === 'GO' && c.takeoff_disabled && /arm first/i.test(c.takeoff_title), `live: ready but disarmed, Takeoff waits for Arm (${c.headline}, ${c.takeoff_title})`);
    }
    arm = await arm_through_dialog(page, base, null);
  } else if (dev_strict) {
    check(false, `live: the dev mock refuses the first Arm (${arm})`);
  }
  check(arm === 'armed', `live: Arm through the confirmation dialog arms the UAV (${arm})`);
  const answer = await page.textContent('[data-testid=action-result]');
  check(/^Arm: (accepted|sent)/.test(answer ?? ''), `live: the arm's answer is shown (${answer})`);
  if (has_checklist) {
    await headline_is(page, 'GO');
    const c = await checklist_shown(page);
    check(c.headline === 'GO' && !c.takeoff_disabled, `live: the checklist says GO once reset, ready and armed, Takeoff enabled (${c.headline}${c.failing.length ? `: ${c.failing.join('; ')}` : ''})`);
    await page.screenshot({ path: join(ART, 'live_go.png') });
    await note_fit(page, 'GO');
  }
  await page.fill('[data-testid=takeoff-alt]', '2');
  await page.click('[data-testid=btn-takeoff]');
  await page.waitForSelector('[data-testid=confirm-dialog]');
  await page.click('[data-testid=confirm-ok]');
  // the hand's tilts fly the UAV once it is up: wait for it to move, so the session has a track;
  // meanwhile the page shows the flight phase and the takeoff's progress (consoles that send them)
  let moved = 0;
  const phases = [];
  let climb_shot = false;
  for (let i = 0; i < 150 && moved < 1.0; i++) {
    const u = (await get(base, '/api/state')).uav;
    moved = u.landed === 'in_air' ? Math.hypot(u.pos_ned_m[0], u.pos_ned_m[1]) : 0;
    const shown = (await page.textContent('[data-testid=flight-phase]'))?.trim().replace(/\s+/g, ' ');
    if (shown && phases[phases.length - 1] !== shown && phases.length < 200) phases.push(shown);
    if (!climb_shot && /climbing/.test(shown ?? '')) {
      climb_shot = true;
      await page.screenshot({ path: join(ART, 'live_takeoff.png') });
      await note_fit(page, 'climbing');
    }
    await sleep(100);
  }
  check(moved >= 1.0, `live: after Takeoff the hand's tilt flies the UAV (${moved.toFixed(2)} m from home)`);
  if (s0.uav.flight_phase !== undefined) {
    const climbing = phases.find((p) => /TAKING OFF · \S/.test(p));
    check(!!climbing && phases.some((p) => /FLYING/.test(p)), `live: the takeoff's progress shows beside the buttons (${climbing ?? phases[0]} ... ${phases[phases.length - 1]})`);
  }
  await page.screenshot({ path: join(ART, 'live_flying.png') });
  await note_fit(page, 'flying');
  check(layout_misfits.length === 0, `live: the view fits 1280x720 without scrolling${layout_misfits.length ? ` (not at: ${layout_misfits.join(', ')})` : ''}`);
  // the shortcut acts when no field has the focus (the takeoff altitude had it)
  await page.evaluate(() => { if (document.activeElement instanceof HTMLElement) document.activeElement.blur(); });
  await page.keyboard.press('Space');
  let held = false;
  for (let i = 0; i < 20 && !held; i++) {
    await sleep(100);
    const c = (await get(base, '/api/state')).command;
    held = c.motion_enabled === false || Math.hypot(c.forward_m_s, c.right_m_s) < 0.01;
  }
  check(held, 'live: space (Hold) zeroes the commanded velocity');
  await page.screenshot({ path: join(ART, 'live_after_hold.png') });
  return s.session_id;
}

export async function settings_checks(page, base) {
  await page.goto(`${base}/#/settings`);
  await page.waitForSelector('[data-testid=settings-form]', { timeout: 5000 });
  const path = await page.evaluate(() => [...document.querySelectorAll('[data-field]')].map((e) => e.getAttribute('data-field')).find((p) => p.endsWith('speed_thresholds_m_s')));
  const field = `[data-field="${path}"]`;
  const has = path ? await page.$(field) : null;
  check(!!has, 'settings: the haptic speed thresholds are in the form');
  if (has) {
    const before = await page.inputValue(field);
    await page.fill(field, '3, 2, 1');
    report.expected_http_errors = 1;
    await page.click('[data-testid=settings-save]');
    await page.waitForFunction((p) => (document.querySelector(`[data-error-for="${p}"]`)?.textContent ?? '') !== '', path, { timeout: 3000 }).catch(() => {});
    const msg = await page.textContent(`[data-error-for="${path}"]`);
    check(!!msg, `settings: the API's validation message shows beside the field (${msg})`);
    await page.screenshot({ path: join(ART, 'settings_error.png') });
    report.expected_http_errors = 0;
    await page.fill(field, before);
  }
  // the schema's choices are selects, numbers carry their range; an edit is marked until saved and
  // a field goes back to its default with its reset button
  const shape = await page.evaluate(() => {
    const opts = (p) => [...(document.querySelector(`select[data-field="${p}"]`)?.options ?? [])].map((o) => o.value).join('|');
    const n = document.querySelector('input[data-field="safety.stale_after_ms"]');
    return { filter: opts('wrist.filter'), action: opts('safety.stale_action'), type: n?.type, min: n?.min, max: n?.max };
  });
  check(shape.filter === 'robust|madgwick' && shape.action === 'hold|land',
    `settings: the choices are selects of the schema's values (wrist.filter ${shape.filter}, safety.stale_action ${shape.action})`);
  check(shape.type === 'number' && shape.min === '50' && shape.max === '2000',
    `settings: a number field carries the schema's range (safety.stale_after_ms ${shape.type} ${shape.min}..${shape.max})`);
  const row = '[data-field-row="safety.stale_after_ms"]';
  const stale_before = await page.inputValue('[data-field="safety.stale_after_ms"]');
  await page.fill('[data-field="safety.stale_after_ms"]', String(Number(stale_before) + 50));
  const marked = await page.evaluate((r) => ({ row: document.querySelector(r)?.classList.contains('changed'), count: document.querySelector('[data-testid=settings-changed]')?.textContent ?? '',
    others: document.querySelectorAll('.field.changed').length }), row);
  check(marked.row && marked.others === 1 && /^1 changed/.test(marked.count), `settings: the edited field is highlighted before Save (${marked.count}, ${marked.others} marked)`);
  await page.screenshot({ path: join(ART, 'settings_changed.png') });
  await page.click('[data-reset-for="safety.stale_after_ms"]');
  const after_reset = await page.inputValue('[data-field="safety.stale_after_ms"]');
  const still = await page.evaluate((r) => document.querySelector(r)?.classList.contains('changed'), row);
  check(after_reset === '250' && still === (stale_before !== '250'), `settings: reset puts the default back (${after_reset}; was ${stale_before})`);
  await page.screenshot({ path: join(ART, 'settings.png'), fullPage: true });
}
