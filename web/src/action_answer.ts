// What the live page tells the operator after an action (POST /api/uav/..., /api/pose/reset):
// the console's answer (200 accepted once the vehicle said yes; 202 requested from older
// consoles, whose answer follows as a `uav` event; 409/422 with the refusal), and `uav` events.
import { asText } from './format';
import type { ActionAnswer, EventMessage } from './types';

export interface ActionOutcome {
  text: string;
  error: boolean;
  /** the vehicle's answer is in (false: sent, the answer comes as an event) */
  final: boolean;
}

export interface ErrorLike {
  status: number;
  code?: string;
  message: string;
}

/** A 2xx answer: "Arm: accepted — ..." or "Arm: sent" (202, the answer follows). */
export function answerOutcome(what: string, answer: unknown): ActionOutcome {
  const a = (answer && typeof answer === 'object' ? answer : {}) as ActionAnswer;
  let msg = typeof a.message === 'string' && a.message.trim() ? a.message.trim() : '';
  if (['accepted', `${what.toLowerCase()} accepted`].includes(msg.toLowerCase())) msg = ''; // nothing more to say
  if (a.status === 'accepted')
    return { text: `${what}: accepted${msg ? ` — ${msg}` : ''}`, error: false, final: true };
  return { text: `${what}: sent`, error: false, final: false };
}

/** An error answer: 409/422 are refusals ("Arm refused: PreArm: Need Position Estimate ..."),
 * anything else (504 no answer, network, 5xx) a failure to get the action through. */
export function errorOutcome(what: string, e: ErrorLike): ActionOutcome {
  let msg = String(e.message ?? '').trim() || `HTTP ${e.status}`;
  const verb = e.status === 409 || e.status === 422 ? 'refused' : 'failed';
  // the console's message often starts with the action: not said twice
  const lower = msg.toLowerCase();
  const name = what.toLowerCase();
  if (lower.startsWith(`${name}: `)) msg = msg.slice(name.length + 2);
  else if (lower.startsWith(`${name} refused`) || lower.startsWith(`${name} failed`))
    return { text: what + msg.slice(name.length), error: true, final: true };
  return { text: `${what} ${verb}: ${msg}`, error: true, final: true };
}

/** The route's action as events name it: "/api/uav/gripper/close" -> "gripper_close". */
export function actionKey(pathOrAction: string): string {
  return pathOrAction.replace(/^\/api\/(uav\/)?/, '').replace(/\//g, '_');
}

/** Results of a `uav` event that are progress, not news: the answer or the phase line shows them. */
const QUIET_RESULTS = ['accepted', 'requested', 'climbing', 'in_progress'];

/** A `uav` event for the operator: refusals and failures (error), takeoff complete and landed;
 * null for accepted (the answer said so) and progress (the phase line shows it). */
export function uavEventOutcome(e: EventMessage): ActionOutcome | null {
  if (e.kind !== 'uav' || !e.result || QUIET_RESULTS.includes(asText(e.result))) return null;
  const action = asText(e.action, '?');
  const msg = typeof e.message === 'string' && e.message ? ` — ${e.message}` : '';
  if (action === 'takeoff' && e.result === 'complete')
    return { text: `Takeoff complete${msg}`, error: false, final: true };
  if (action === 'takeoff' && e.result === 'failed')
    return { text: `Takeoff failed${msg}`, error: true, final: true };
  if (action === 'land' && e.result === 'landed') return { text: `Landed${msg}`, error: false, final: true };
  return { text: `UAV ${action}: ${asText(e.result)}${msg}`, error: true, final: true };
}

/** Remembers refusals the console answered, so the same refusal arriving as a `uav` event does
 * not replace the answer's words (it still does when the answer was only "sent"). */
export class RecentRefusals {
  private at = new Map<string, number>();

  constructor(readonly windowMs = 5000) {}

  note(action: string, nowMs: number): void {
    this.at.set(actionKey(action), nowMs);
  }

  /** True when the event repeats a refusal answered within the window. */
  covers(e: EventMessage, nowMs: number): boolean {
    if (
      e.kind !== 'uav' ||
      QUIET_RESULTS.includes(asText(e.result)) ||
      e.result === 'complete' ||
      e.result === 'landed'
    )
      return false;
    const t = this.at.get(actionKey(asText(e.action)));
    return t !== undefined && nowMs - t >= 0 && nowMs - t <= this.windowMs;
  }
}
