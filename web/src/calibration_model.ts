// Calibration wizard state: steps from GET /api/calibration merged with WS calibration events.
import { asText } from './format';
import type { CalibrationInfo, CalibrationStep, EventMessage, StepStatus } from './types';

const STATUSES: StepStatus[] = ['pending', 'running', 'done', 'refused'];

/** Applies a `calibration` event to the matching step (returns a new list; unknown steps ignored). */
export function applyCalibrationEvent(steps: CalibrationStep[], ev: EventMessage): CalibrationStep[] {
  if (ev.kind !== 'calibration') return steps;
  return steps.map((s) => {
    if (s.id !== ev.step) return s;
    const out: CalibrationStep = { ...s };
    if (typeof ev.status === 'string' && STATUSES.includes(ev.status as StepStatus))
      out.status = ev.status as StepStatus;
    if (typeof ev.progress === 'number' && Number.isFinite(ev.progress))
      out.progress = Math.max(0, Math.min(1, ev.progress));
    if (out.status === 'done') out.progress = 1;
    if (ev.quality !== undefined) out.quality = typeof ev.quality === 'number' ? ev.quality : null;
    if (ev.reason !== undefined) out.reason = ev.reason === null ? null : asText(ev.reason);
    if (ev.detail !== undefined) out.detail = ev.detail === null ? null : asText(ev.detail);
    if (out.status === 'running') {
      out.reason = null;
      out.detail = null;
    }
    return out;
  });
}

/** Index of the first step that is not done (or the last one when all are). */
export function currentStepIndex(steps: CalibrationStep[]): number {
  const i = steps.findIndex((s) => s.status !== 'done');
  return i < 0 ? Math.max(0, steps.length - 1) : i;
}

/** A step the operator may skip (the API marks it required: false). */
export function optionalStep(s: CalibrationStep): boolean {
  return s.required === false;
}

/** Every required step done (what the save needs); the steps decide, `complete` is only a hint. */
export function allDone(info: CalibrationInfo): boolean {
  const required = info.steps.filter((s) => !optionalStep(s));
  return required.length > 0 && required.every((s) => s.status === 'done');
}

/** The refusal as the page shows it: the sentence, then the reason code. */
export function refusalText(s: CalibrationStep): string {
  const detail = s.detail?.trim();
  const code = s.reason?.trim();
  if (detail && code) return `${detail} (${code})`;
  return detail || code || 'no reason given';
}
