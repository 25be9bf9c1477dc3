// Calibration wizard: the steps the API offers, each with instruction, pose drawing, live
// progress (WS calibration events, with a 1 s poll as a fallback), quality, retry, and save.
import { api, ApiError } from '../api';
import {
  applyCalibrationEvent,
  allDone,
  currentStepIndex,
  optionalStep,
  refusalText,
} from '../calibration_model';
import { el, setText, toast } from '../dom';
import { fmt } from '../format';
import { poseSvg } from '../illustrations';
import type { Page } from '../page';
import type { CalibrationInfo, CalibrationSaved, CalibrationStep, EventMessage } from '../types';

export class CalibrationPage implements Page {
  private root!: HTMLElement;
  private info: CalibrationInfo | null = null;
  private selected = 0;
  private userSelected = false;
  private poll: ReturnType<typeof setInterval> | null = null;
  private alive = true;
  private renderedKey = '';
  private savedTo = '';

  mount(root: HTMLElement): void {
    this.root = root;
    root.append(
      el('h2', {}, 'Calibration'),
      el('div', { class: 'wizard-host' }, 'Loading the calibration steps…'),
    );
    void this.load();
    this.poll = setInterval(() => {
      if (this.info?.steps.some((s) => s.status === 'running')) void this.load();
    }, 1000);
  }

  unmount(): void {
    this.alive = false;
    if (this.poll) clearInterval(this.poll);
  }

  onEvents(events: EventMessage[]): void {
    if (!this.info) return;
    let steps = this.info.steps;
    let finished = false;
    for (const e of events) {
      if (e.kind !== 'calibration') continue;
      steps = applyCalibrationEvent(steps, e);
      if (e.status === 'done' || e.status === 'refused') finished = true;
    }
    if (steps !== this.info.steps) {
      this.info = { ...this.info, steps };
      this.render();
    }
    if (finished) void this.load();
  }

  private async load(): Promise<void> {
    try {
      const info = await api<CalibrationInfo>('GET', '/api/calibration');
      if (!this.alive) return;
      this.info = { ...info, steps: Array.isArray(info?.steps) ? info.steps : [] };
      if (!this.userSelected) this.selected = currentStepIndex(this.info.steps);
      this.render();
    } catch (e) {
      if (!this.alive) return;
      this.host().replaceChildren(
        el('p', { class: 'form-error' }, `Cannot load the calibration: ${(e as Error).message}`),
      );
    }
  }

  private host(): HTMLElement {
    return this.root.querySelector('.wizard-host') as HTMLElement;
  }

  private render(): void {
    const info = this.info;
    if (!info) return;
    const key = JSON.stringify([info, this.selected]);
    if (key === this.renderedKey) return;
    // a running step only moves its progress bar: update in place, no rebuild
    const step = info.steps[this.selected];
    const bar = this.root.querySelector<HTMLElement>('[data-testid=cal-progress] .fill');
    const prev = this.renderedKey ? (JSON.parse(this.renderedKey) as [CalibrationInfo, number]) : null;
    this.renderedKey = key;
    if (bar && prev && step && prev[1] === this.selected && sameButProgress(prev[0], info)) {
      bar.style.width = `${Math.round((step.progress ?? 0) * 100)}%`;
      setText(
        this.root.querySelector('[data-testid=cal-progress-text]'),
        `${Math.round((step.progress ?? 0) * 100)} %`,
      );
      return;
    }
    if (!info.steps.length) {
      this.host().replaceChildren(el('p', {}, 'The console offers no calibration steps.'));
      return;
    }
    const list = el('ol', { class: 'steps-list', 'data-testid': 'cal-steps' });
    info.steps.forEach((s, i) => {
      list.append(
        el(
          'li',
          {
            class: i === this.selected ? 'current' : '',
            'data-step': s.id,
            onclick: () => {
              this.selected = i;
              this.userSelected = true;
              this.render();
            },
          },
          el('span', {}, `${i + 1}. ${s.title}${optionalStep(s) ? ' (optional)' : ''}`),
          el('span', { class: `status ${s.status}` }, s.status),
        ),
      );
    });
    const done = allDone(info);
    const missing = info.steps.filter((s) => !optionalStep(s) && s.status !== 'done').map((s) => s.title);
    const save = el(
      'section',
      { class: 'panel', style: 'margin-top:10px' },
      el('h3', {}, 'Operator profile'),
      el(
        'p',
        { 'data-testid': 'cal-saved-to' },
        this.savedTo ? `Saved to ${this.savedTo}` : 'Not saved in this visit.',
      ),
      el(
        'button',
        { class: 'primary', 'data-testid': 'cal-save', disabled: !done, onclick: () => void this.save() },
        'Save calibration',
      ),
      done ? null : el('p', { class: 'muted' }, `To do before saving: ${missing.join(', ')}.`),
    );
    this.host().replaceChildren(
      el(
        'div',
        { class: 'wizard' },
        el('div', {}, list, save),
        this.stepView(step, this.selected, info.steps.length),
      ),
    );
  }

  private stepView(s: CalibrationStep, i: number, n: number): HTMLElement {
    const pct = Math.round((s.progress ?? (s.status === 'done' ? 1 : 0)) * 100);
    const pose = el('div', { class: 'pose' });
    pose.innerHTML = poseSvg(s.pose, s.id);
    const canStart = s.status !== 'running';
    const startLabel = s.status === 'refused' ? 'Retry' : s.status === 'done' ? 'Redo' : 'Start';
    const skip = optionalStep(s) && s.status !== 'done' && s.status !== 'running';
    return el(
      'section',
      { class: 'panel', 'data-testid': 'cal-step', 'data-step': s.id, 'data-status': s.status },
      el('h2', {}, `Step ${i + 1} of ${n}: ${s.title}`),
      el(
        'div',
        { style: 'display:flex;gap:16px;align-items:flex-start' },
        pose,
        el(
          'div',
          {},
          el('p', { style: 'font-size:17px' }, s.instruction),
          el(
            'p',
            { class: 'muted' },
            `Takes about ${fmt(s.duration_s, 0)} s. Status: `,
            el('span', { class: `status ${s.status}`, 'data-testid': 'cal-status' }, s.status),
          ),
        ),
      ),
      el(
        'div',
        { class: 'progress', 'data-testid': 'cal-progress' },
        el('div', { class: 'fill', style: `width:${pct}%` }),
      ),
      el(
        'p',
        {},
        el('span', { 'data-testid': 'cal-progress-text', class: 'num' }, `${pct} %`),
        ' · quality: ',
        el(
          'span',
          { class: 'num', 'data-testid': 'cal-quality' },
          s.quality === null || s.quality === undefined ? '–' : fmt(s.quality, 3),
        ),
        s.quality_unit && s.quality !== null && s.quality !== undefined ? ` ${s.quality_unit}` : '',
        s.status === 'done' && s.detail ? el('span', { class: 'muted' }, ` (${s.detail})`) : '',
      ),
      s.status === 'refused'
        ? el(
            'div',
            { class: 'refusal', 'data-testid': 'cal-reason' },
            `Refused: ${refusalText(s)}. Put the hand in the pose and retry.`,
          )
        : null,
      el(
        'div',
        { class: 'controls' },
        el('button', { 'data-testid': 'cal-back', disabled: i === 0, onclick: () => this.go(i - 1) }, 'Back'),
        el(
          'button',
          {
            class: 'primary',
            'data-testid': 'cal-start',
            disabled: !canStart,
            onclick: () => void this.start(s.id),
          },
          startLabel,
        ),
        el(
          'button',
          {
            'data-testid': 'cal-next',
            disabled: i + 1 >= n || !(s.status === 'done' || skip),
            onclick: () => this.go(i + 1),
          },
          skip ? 'Skip' : 'Next',
        ),
      ),
    );
  }

  private go(i: number): void {
    this.selected = i;
    this.userSelected = true;
    this.render();
  }

  private async start(id: string): Promise<void> {
    try {
      await api('POST', `/api/calibration/${encodeURIComponent(id)}/start`, {});
      this.userSelected = true; // stay on this step to show its result; Next moves on
      if (this.info)
        this.info = {
          ...this.info,
          steps: this.info.steps.map((s) =>
            s.id === id ? { ...s, status: 'running', progress: 0, reason: null } : s,
          ),
        };
      this.render();
    } catch (e) {
      toast(`Cannot start ${id}: ${e instanceof ApiError ? e.message : String(e)}`, true);
    }
  }

  private async save(): Promise<void> {
    try {
      const r = await api<CalibrationSaved>('POST', '/api/calibration/save', {});
      this.savedTo = r?.saved_to ?? 'the operator profile';
      this.userSelected = false;
      toast(`Calibration saved${r?.operator ? ` for operator '${r.operator}'` : ''}`);
      await this.load();
    } catch (e) {
      toast(`Save failed: ${e instanceof ApiError ? e.message : String(e)}`, true);
    }
  }
}

function sameButProgress(a: CalibrationInfo, b: CalibrationInfo): boolean {
  const strip = (i: CalibrationInfo) =>
    JSON.stringify({ ...i, steps: i.steps.map((s) => ({ ...s, progress: 0 })) });
  return strip(a) === strip(b);
}
