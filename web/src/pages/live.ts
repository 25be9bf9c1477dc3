// Live view: 3D hand, angles, fingers, gestures, command, UAV, speed gauge and haptic alert,
// glove health, controls with the flight phase and the go/no-go checklist, the autopilot's
// messages, and 20 s plots. Renders once per animation frame from the newest state.
import {
  actionKey,
  answerOutcome,
  errorOutcome,
  RecentRefusals,
  uavEventOutcome,
  type ActionOutcome,
} from '../action_answer';
import { api, ApiError } from '../api';
import { AutopilotLog, severityClass, severityLabel } from '../autopilot_log';
import { confirmDialog, el, setText, toast, toggleClass, typingOrModal } from '../dom';
import { asText, fmt, fmtClockMs, fmtDeg, fmtSigned } from '../format';
import { authCell } from '../glove_auth';
import { nedToBodyVelocity } from '../kinematics';
import type { Page } from '../page';
import { ITEM_LOOK, itemText, phaseLine, preflightSummary, takeoffGate } from '../preflight_model';
import { RingSeries } from '../ring_buffer';
import type { StateStore } from '../state_store';
import type { EventMessage, StateSnapshot, World } from '../types';
import { CommandArrow } from '../widgets/command_arrow';
import { SpeedGauge } from '../widgets/gauge';
import { Hand3D } from '../widgets/hand3d';
import { LiveMap } from '../widgets/live_map';
import { TimePlot } from '../widgets/plot';
import { FINGER_NAMES, liveLayout } from './live_layout';

const PLOT_WINDOW_S = 20;
const PLOT_CAPACITY = 20 * 60 + 120; // 20 s at up to 60 Hz, bounded whatever the stream rate
const PLOT_INTERVAL_MS = 100;

export class LivePage implements Page {
  private root!: HTMLElement;
  private hand: Hand3D | null = null;
  private gauge = new SpeedGauge();
  private arrow = new CommandArrow();
  private map = new LiveMap();
  private anglePlot: TimePlot | null = null;
  private ratePlot: TimePlot | null = null;
  private buf = new RingSeries(PLOT_CAPACITY, 9);
  private lastPlotMs = 0;
  private lastTMs = -1;
  private v = new Map<string, HTMLElement>();
  private keyHandler = (ev: KeyboardEvent) => this.onKey(ev);
  private lastGesture = '–';
  private log = new AutopilotLog();
  private logDrawn = -1;
  private checklistIds = '';
  private refusals = new RecentRefusals();
  private pending = new Set<string>(); // actions waiting for the console's answer

  constructor(private store: StateStore) {}

  mount(root: HTMLElement): void {
    this.root = root;
    root.append(this.layout());
    // the map beside the two plots (widgets/live_map.ts); its caption says the distance to the bounds
    this.q('.plots').append(
      el(
        'section',
        {
          class: 'panel live-map-panel',
          'data-testid': 'live-map-panel',
          title: 'north up · trail 30 s · green arrow: the command',
        },
        this.map.root,
      ),
    );
    void this.loadWorld();
    this.hand = new Hand3D(this.q('.hand3d'));
    this.anglePlot = new TimePlot(
      this.q('.plot-angles'),
      [
        { label: 'tilt fwd °', color: '#0b4f9c', scale: 'left' },
        { label: 'tilt right °', color: '#2e7d32', scale: 'left' },
        { label: 'yaw left °', color: '#6a1b9a', scale: 'left' },
        { label: 'UAV fwd m/s', color: '#c62828', scale: 'right', dash: [8, 4] },
        { label: 'UAV right m/s', color: '#ef6c00', scale: 'right', dash: [8, 4] },
      ],
      {
        title: 'Hand angles vs UAV velocity (last 20 s, t in s)',
        leftUnit: '°',
        rightUnit: 'm/s',
        height: 110,
        leftMinSpan: 10,
        xLabel: '',
        legendValues: false,
      },
    );
    this.ratePlot = new TimePlot(
      this.q('.plot-rates'),
      [
        { label: 'ωx °/s', color: '#0b4f9c', scale: 'left' },
        { label: 'ωy °/s', color: '#2e7d32', scale: 'left' },
        { label: 'ωz °/s', color: '#6a1b9a', scale: 'left' },
        { label: 'ground speed m/s', color: '#c62828', scale: 'right', dash: [8, 4] },
      ],
      {
        title: 'Hand angular rate vs UAV speed (last 20 s, t in s)',
        leftUnit: '°/s',
        rightUnit: 'm/s',
        height: 110,
        leftMinSpan: 10,
        xLabel: '',
        legendValues: false,
      },
    );
    window.addEventListener('keydown', this.keyHandler);
    const s = this.store.state();
    if (s) this.render(s);
  }

  /** The simulator's world for the map (404 without the simulator: the map shows home and the trail). */
  private async loadWorld(): Promise<void> {
    try {
      this.map.setWorld(await api<World>('GET', '/api/world'));
    } catch (e) {
      if (!(e instanceof ApiError && e.status === 404)) toast(`map: ${(e as Error).message}`, true);
    }
  }

  unmount(): void {
    window.removeEventListener('keydown', this.keyHandler);
    this.hand?.dispose();
    this.anglePlot?.destroy();
    this.ratePlot?.destroy();
  }

  private q(sel: string): HTMLElement {
    return this.root.querySelector(sel) as HTMLElement;
  }

  /** A value cell registered by test id. */
  private val(id: string, cls = 'num'): HTMLElement {
    const e = el('span', { class: cls, 'data-testid': id }, '–');
    this.v.set(id, e);
    return e;
  }

  private layout(): HTMLElement {
    return liveLayout({
      val: (id, cls) => this.val(id, cls),
      gauge: this.gauge.root,
      arrow: this.arrow.root,
      // each action reports its own failure (toast and action line): nothing to await here
      arm: () => void this.arm(),
      disarm: () => void this.disarm(),
      takeoff: (altText) => void this.takeoff(altText),
      post: (path, what) => void this.post(path, what),
    });
  }

  onFrame(state: StateSnapshot | null, nowMs: number, stale: boolean): void {
    const note = this.q('[data-testid=stale-note]');
    if (note && note.hidden === stale) note.hidden = !stale;
    if (state) {
      this.pushPlot(state);
      this.render(state);
    }
    this.renderLog();
    if (nowMs - this.lastPlotMs >= PLOT_INTERVAL_MS && this.buf.length > 0) {
      this.lastPlotMs = nowMs;
      const tEnd = this.buf.lastT();
      const w = this.buf.window(PLOT_WINDOW_S, tEnd);
      const range: [number, number] = [tEnd - PLOT_WINDOW_S, tEnd];
      this.anglePlot?.setData([w[0], w[1], w[2], w[3], w[4], w[5]], range);
      this.ratePlot?.setData([w[0], w[6], w[7], w[8], w[9]], range);
    }
  }

  onEvents(events: EventMessage[]): void {
    const now = performance.now();
    const autopilot: EventMessage[] = [];
    for (const e of events) {
      if (e.kind === 'gesture') this.lastGesture = asText(e.gesture, '?');
      if (e.kind === 'autopilot') autopilot.push(e);
      if (e.kind === 'uav') {
        const out = uavEventOutcome(e);
        // a refusal the console's answer already showed keeps the answer's words
        if (out && !this.refusals.covers(e, now)) this.tell(out);
      }
    }
    if (autopilot.length) this.log.add(autopilot);
  }

  private pushPlot(s: StateSnapshot): void {
    if (s.t_ms === this.lastTMs) return;
    this.lastTMs = s.t_ms;
    const body = nedToBodyVelocity(s.uav?.vel_ned_m_s, s.uav?.yaw_deg);
    const r = s.hand?.rate_deg_s ?? [NaN, NaN, NaN];
    this.buf.push(s.t_ms / 1000, [
      s.hand?.tilt_forward_deg,
      s.hand?.tilt_right_deg,
      s.hand?.yaw_left_deg,
      body.forward_m_s,
      body.right_m_s,
      r[0],
      r[1],
      r[2],
      s.uav?.ground_speed_m_s,
    ]);
  }

  private set(id: string, text: string, cls?: string): void {
    const e = this.v.get(id);
    if (!e) return;
    setText(e, text);
    if (cls !== undefined) {
      const want = `num ${cls}`.trim();
      if (e.className !== want && !e.classList.contains('big')) e.className = want;
    }
  }

  private render(s: StateSnapshot): void {
    const h = s.hand;
    if (h) {
      this.hand?.update(h.q_rel, h.fingers);
      this.set('tilt-forward', fmtDeg(h.tilt_forward_deg));
      this.set('tilt-right', fmtDeg(h.tilt_right_deg));
      this.set('yaw-left', fmtDeg(h.yaw_left_deg));
      this.set('abs-angles', `${fmt(h.roll_deg)}° / ${fmt(h.pitch_deg)}° / ${fmt(h.yaw_deg)}°`);
      for (const name of FINGER_NAMES) {
        const f = h.fingers?.[name];
        const bar = this.root.querySelector(`[data-finger=${name}]`);
        toggleClass(bar, 'absent', !f?.present);
        const fill = bar?.querySelector('.fill') as HTMLElement | null;
        const pct = f?.present ? Math.round(Math.max(0, Math.min(1, f.closure ?? 0)) * 100) : 0;
        if (fill && fill.style.width !== `${pct}%`) fill.style.width = `${pct}%`;
        this.set(`flex-${name}`, f?.present ? `${fmt(f.flex_deg, 0)}°` : 'absent');
      }
      this.set('finger-lock', h.finger_lock ? 'ENGAGED' : 'off', h.finger_lock ? 'warn' : '');
      // After a glove gap the estimate is re-acquired (about 50 ms, hovering): said beside the reference.
      if (h.reacquiring)
        this.set('reference-set', h.reference_set ? 'set · RE-ACQUIRING' : 'NOT SET · RE-ACQUIRING', 'warn');
      else this.set('reference-set', h.reference_set ? 'set' : 'NOT SET', h.reference_set ? 'ok' : 'bad');
      this.set('quasi-static', h.quasi_static ? 'yes' : 'moving');
    }
    const g = s.gesture;
    if (g) {
      this.set('gripper', String(g.gripper ?? '–'));
      const last = g.last?.kind ?? this.lastGesture;
      const t =
        g.last?.t_ms !== undefined && Number.isFinite(g.last.t_ms)
          ? ` (${fmt((s.t_ms - g.last.t_ms) / 1000, 1)} s ago)`
          : '';
      this.set('last-gesture', `${last}${t}`);
      const lg = this.v.get('last-gesture');
      if (lg && lg.title !== lg.textContent) lg.title = lg.textContent ?? ''; // the cell may cut it short
      this.set('recognising', g.recognising ? String(g.recognising) : '–');
    }
    const c = s.command;
    if (c) {
      this.arrow.update(c.forward_m_s, c.right_m_s, c.yaw_rate_deg_s);
      this.set('cmd-forward', fmtSigned(c.forward_m_s, 2, 'm/s'));
      this.set('cmd-right', fmtSigned(c.right_m_s, 2, 'm/s'));
      this.set('cmd-down', fmtSigned(c.down_m_s, 2, 'm/s'));
      this.set('cmd-yaw', fmtSigned(c.yaw_rate_deg_s, 1, '°/s'));
      this.set('cmd-alt', fmt(c.altitude_target_m, 1, 'm'));
      this.set('cmd-motion', c.motion_enabled ? 'enabled' : 'hover (zero)');
    }
    const u = s.uav;
    if (u) {
      this.set('uav-link', `${u.link} ${u.link_ok ? 'OK' : 'LOST'}`, u.link_ok ? 'ok' : 'bad');
      this.set('uav-armed', u.armed ? 'ARMED' : 'disarmed', u.armed ? 'bad' : '');
      this.set('uav-mode', String(u.mode ?? '–'));
      this.set('uav-landed', String(u.landed ?? '–'));
      this.set('uav-alt', fmt(u.altitude_m, 2, 'm'));
      this.set('uav-speed', fmt(u.ground_speed_m_s, 2, 'm/s'));
      this.set('uav-battery', `${fmt(u.battery_v, 2, 'V')}  ${fmt(u.battery_pct, 0, '%')}`);
      this.set('uav-gripper', u.gripper_closed ? 'closed' : 'open');
      this.renderPhase(u);
    }
    this.renderPreflight(s);
    this.map.update(s);
    this.log.syncClock(s.t_ms);
    if (Array.isArray(s.autopilot_messages)) this.log.add(s.autopilot_messages);
    const hp = s.haptic;
    if (hp) {
      this.gauge.update(u?.ground_speed_m_s ?? NaN, hp.speed_thresholds_m_s, hp.level ?? 0);
      const vib = (hp.level ?? 0) > 0;
      toggleClass(this.q('[data-testid=gauge-panel]'), 'vibrating', vib);
      const alert = this.q('[data-testid=haptic-alert]');
      if (alert.hidden === vib) alert.hidden = !vib;
      if (vib)
        setText(
          alert,
          `GLOVE VIBRATING — level ${hp.level} (${hp.pattern}, ${fmt((hp.intensity ?? 0) * 100, 0)} %)`,
        );
      const top = (hp.speed_thresholds_m_s ?? []).slice(-1)[0];
      if (top) this.arrow.setScale(top);
    }
    const gl = s.glove;
    if (gl) {
      this.set(
        'glove-id',
        `${gl.id ?? '–'} ${gl.connected ? '' : '(not connected)'}`.trim(),
        gl.connected && !gl.stale ? 'ok' : 'bad',
      );
      this.set('glove-rate', fmt(gl.rate_hz, 1, 'Hz'));
      this.set('glove-loss', fmt(gl.loss_pct, 1, '%'), (gl.loss_pct ?? 0) > 5 ? 'bad' : '');
      this.set('glove-age', fmt(gl.last_frame_age_ms, 0, 'ms'), gl.stale ? 'bad' : '');
      this.set('glove-battery', fmt(gl.battery_v, 2, 'V'));
      const rej = Object.entries(gl.rejected ?? {}).filter(([, n]) => n > 0);
      const total = rej.reduce((a, [, n]) => a + n, 0);
      this.set('glove-rejected', total ? `${total} (${rej.map(([k, n]) => `${k} ${n}`).join(', ')})` : '0');
      const rejEl = this.v.get('glove-rejected');
      if (rejEl && rejEl.title !== rejEl.textContent) rejEl.title = rejEl.textContent ?? ''; // the cell cuts it short
      const auth = authCell(gl.auth);
      this.set('glove-auth', auth.text, auth.cls);
      const authEl = this.v.get('glove-auth');
      if (authEl && authEl.title !== auth.title) authEl.title = auth.title;
    }
  }

  private renderPhase(u: StateSnapshot['uav']): void {
    const p = phaseLine(u);
    this.set('phase', p.phase, p.cls);
    setText(this.q('[data-testid=takeoff-detail]'), p.detail ? ` · ${p.detail}` : '');
    const bar = this.q('.phase-bar');
    const show = p.progress !== null;
    if (bar.hidden === show) bar.hidden = !show;
    const width = `${Math.round((p.progress ?? 0) * 100)}%`;
    if (show && bar.style.width !== width) bar.style.width = width;
  }

  private renderPreflight(s: StateSnapshot): void {
    const p = preflightSummary(s.preflight);
    const chip = this.q('[data-testid=preflight-go]');
    setText(chip, p.headline);
    for (const c of ['go', 'nogo']) toggleClass(chip, c, p.known && (c === 'go') === p.go);
    chip.title = p.firstFailing ? `first failing: ${itemText(p.firstFailing)}` : '';
    const list = this.q('[data-testid=preflight-items]');
    const ids = p.items.map((i) => i.id).join(',');
    if (p.known && ids !== this.checklistIds) {
      this.checklistIds = ids;
      list.replaceChildren(
        ...p.items.map((i) =>
          el(
            'li',
            { 'data-item': i.id },
            el('span', { class: 'icon' }),
            el('span', { class: 'label' }, i.label),
            el('span', { class: 'detail' }),
          ),
        ),
      );
    }
    p.items.forEach((i, n) => {
      const li = list.children[n] as HTMLElement | undefined;
      if (!li) return;
      const look = ITEM_LOOK[i.state];
      if (li.dataset.state !== i.state) {
        li.dataset.state = i.state;
        li.className = look.cls;
      }
      setText(li.children[0], look.icon);
      setText(li.children[1], i.label);
      setText(li.children[2], i.detail || look.text);
      const tip = `${look.text}: ${itemText(i)}`;
      if (li.title !== tip) li.title = tip;
    });
    const gate = takeoffGate(s);
    const btn = this.q('[data-testid=btn-takeoff]') as HTMLButtonElement;
    const disabled = !gate.enabled || this.pending.has('takeoff');
    if (btn.disabled !== disabled) btn.disabled = disabled;
    if (btn.title !== gate.reason) btn.title = gate.reason;
    // Arm waits for its answer (one dialog at a time); Disarm, Land and Hold never wait
    const arm = this.q('[data-testid=btn-arm]') as HTMLButtonElement;
    if (arm.disabled !== this.pending.has('arm')) arm.disabled = this.pending.has('arm');
  }

  /** The log, newest first; redrawn only when it changed. */
  private renderLog(): void {
    if (this.log.version === this.logDrawn) return;
    this.logDrawn = this.log.version;
    const box = this.q('[data-testid=autopilot-log]');
    const items = this.log.items();
    if (!items.length) {
      box.replaceChildren(el('div', { class: 'muted aplog-empty' }, 'no message from the autopilot'));
      return;
    }
    const lines = [];
    for (let i = items.length - 1; i >= 0; i--) {
      const m = items[i];
      const cls = severityClass(m.severity);
      lines.push(
        el(
          'div',
          { class: `aplog-line ${cls}`.trim(), 'data-severity': m.severity, title: m.severity_name ?? '' },
          el('span', { class: 't' }, fmtClockMs(m.t_ms)),
          el('span', { class: 'sev' }, severityLabel(m)),
          el('span', { class: 'text' }, m.text),
        ),
      );
    }
    box.replaceChildren(...lines);
  }

  /** An action's outcome: the toast, and the line under the buttons until the next action (the
   * toast also when the answer comes after the operator went to another page). */
  private tell(out: ActionOutcome): void {
    toast(out.text, out.error);
    this.actionLine(out.text, out.error ? 'bad' : '');
  }

  private actionLine(text: string, cls: string): void {
    const line = this.root.querySelector<HTMLElement>('[data-testid=action-result]');
    if (!line) return;
    setText(line, text);
    line.title = text; // one line on the page: the whole answer on hover (and in the toast)
    line.className = `action-result ${cls}`.trim();
  }

  private onKey(ev: KeyboardEvent): void {
    if (ev.ctrlKey || ev.altKey || ev.metaKey || typingOrModal(ev.target)) return;
    if (ev.code === 'Space' || ev.key === ' ') {
      ev.preventDefault();
      void this.post('/api/uav/hold', 'Hold');
    } else if (ev.key === 'r' || ev.key === 'R') {
      ev.preventDefault();
      void this.post('/api/pose/reset', 'Reset pose');
    }
  }

  /** POSTs an action. A console that waits for the vehicle answers 200 accepted or 409/422 with
   * the refusal (up to ~12 s later); an older one 202 at once, its answer follows as an event. */
  private async post(path: string, what: string, body?: unknown): Promise<void> {
    const key = actionKey(path);
    this.pending.add(key);
    this.actionLine(`${what}: waiting for the answer…`, 'muted');
    try {
      const answer = await api('POST', path, body ?? {});
      this.tell(answerOutcome(what, answer));
    } catch (e) {
      const err = e instanceof ApiError ? e : new ApiError(0, 'error', String(e));
      if (err.status === 409 || err.status === 422) this.refusals.note(key, performance.now());
      this.tell(errorOutcome(what, err));
    } finally {
      this.pending.delete(key);
    }
  }

  private async arm(): Promise<void> {
    if (await confirmDialog('Arm the UAV?', 'The motors will start. Keep clear of the propellers.', 'Arm'))
      await this.post('/api/uav/arm', 'Arm');
  }

  private async disarm(): Promise<void> {
    const airborne = this.store.state()?.uav?.landed === 'in_air';
    const body = airborne
      ? 'The UAV reports it is IN THE AIR: disarming stops the motors and it will fall.'
      : 'The motors will stop.';
    if (await confirmDialog('Disarm the UAV?', body, 'Disarm')) await this.post('/api/uav/disarm', 'Disarm');
  }

  private async takeoff(altText: string): Promise<void> {
    const gate = takeoffGate(this.store.state());
    if (!gate.enabled) {
      toast(`Takeoff: ${gate.reason}`, true);
      return;
    }
    const altM = Number(altText);
    if (!Number.isFinite(altM) || altM <= 0) {
      toast('Takeoff: enter an altitude in metres', true);
      return;
    }
    if (await confirmDialog('Take off?', `The UAV will climb to ${altM} m.`, `Take off to ${altM} m`)) {
      await this.post('/api/uav/takeoff', 'Takeoff', { alt_m: altM });
    }
  }
}
