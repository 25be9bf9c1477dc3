// The go/no-go checklist, the Takeoff button's gate and the flight phase line of the live page
// (pure). Reads the snapshot's preflight and uav.flight_phase / uav.takeoff; an older console
// sends neither, and then nothing is gated here (the console still refuses what it must).
import type {
  FlightPhase,
  Preflight,
  PreflightItem,
  PreflightItemState,
  StateSnapshot,
  TakeoffProgress,
} from './types';

export const PREFLIGHT_IDS = [
  'glove_fresh',
  'glove_calibrated',
  'reference_set',
  'uav_link',
  'prearm',
  'estimator',
  'home',
  'gps',
  'battery',
  'armed',
];
const STATES: PreflightItemState[] = ['ok', 'fail', 'unknown', 'na'];

/** Icon and colour class of an item's state. */
export const ITEM_LOOK: Record<PreflightItemState, { icon: string; cls: string; text: string }> = {
  ok: { icon: '✓', cls: 'ok', text: 'ok' },
  fail: { icon: '✗', cls: 'bad', text: 'fail' },
  unknown: { icon: '?', cls: 'warn', text: 'unknown' },
  na: { icon: '–', cls: 'muted', text: 'n/a' },
};

export interface PreflightSummary {
  /** the console sends a checklist (false: an older console) */
  known: boolean;
  go: boolean;
  headline: 'GO' | 'NO-GO' | '–';
  items: PreflightItem[];
  /** the first item that fails, in the console's order */
  firstFailing: PreflightItem | null;
  failing: number;
}

function itemState(v: unknown): PreflightItemState {
  return STATES.includes(v as PreflightItemState) ? (v as PreflightItemState) : 'unknown';
}

export function preflightSummary(p: Preflight | null | undefined): PreflightSummary {
  if (!p || typeof p !== 'object' || !Array.isArray(p.items)) {
    return { known: false, go: false, headline: '–', items: [], firstFailing: null, failing: 0 };
  }
  const items = p.items
    .filter((i) => i && typeof i === 'object' && typeof i.id === 'string')
    .map((i) => ({
      id: i.id,
      label: typeof i.label === 'string' && i.label ? i.label : i.id.replace(/_/g, ' '),
      state: itemState(i.state),
      detail: typeof i.detail === 'string' ? i.detail : null,
    }));
  const fails = items.filter((i) => i.state === 'fail');
  // the console decides; without its flag: every item ok or na (unknown does not block)
  const go = typeof p.go === 'boolean' ? p.go : fails.length === 0;
  return {
    known: true,
    go,
    headline: go ? 'GO' : 'NO-GO',
    items,
    firstFailing: fails[0] ?? null,
    failing: fails.length,
  };
}

/** "Home position: no home position yet" (the words the console's refusal uses). */
export function itemText(i: PreflightItem): string {
  return i.detail ? `${i.label}: ${i.detail}` : i.label;
}

export interface TakeoffGate {
  enabled: boolean;
  /** the tooltip: why not, or what it does */
  reason: string;
}

/** Takeoff is offered when the checklist says GO and the UAV is armed; an older console without a
 * checklist is not gated (its own refusal answers). */
export function takeoffGate(s: StateSnapshot | null): TakeoffGate {
  if (!s) return { enabled: false, reason: 'No state from the console yet' };
  const p = preflightSummary(s.preflight);
  if (!p.known) return { enabled: true, reason: 'Take off to the altitude given' };
  if (!p.go) {
    const f = p.firstFailing;
    return {
      enabled: false,
      reason: f ? `Not ready: ${itemText(f)}` : 'Not ready (the console says NO-GO)',
    };
  }
  if (!s.uav?.armed) return { enabled: false, reason: 'Not ready: arm first' };
  return { enabled: true, reason: 'Take off to the altitude given' };
}

const PHASE_TEXT: Record<FlightPhase, string> = {
  ground: 'on the ground',
  taking_off: 'TAKING OFF',
  flying: 'FLYING',
  landing: 'LANDING',
};

export interface PhaseLine {
  known: boolean;
  phase: string; // words for the phase, or '–'
  cls: string; // '', 'warn', 'bad', 'ok'
  /** takeoff progress words (the console's detail), '' when none */
  detail: string;
  /** 0..1 while the takeoff climbs, null otherwise */
  progress: number | null;
}

/** The phase and the takeoff's progress as the page shows them beside the buttons. */
export function phaseLine(uav: StateSnapshot['uav'] | null | undefined): PhaseLine {
  const phase = uav?.flight_phase;
  const t: TakeoffProgress | null | undefined = uav?.takeoff;
  const known = typeof phase === 'string' || (!!t && typeof t.state === 'string');
  const words = typeof phase === 'string' ? (PHASE_TEXT[phase] ?? String(phase)) : '–';
  let cls = phase === 'taking_off' || phase === 'landing' ? 'warn' : phase === 'flying' ? 'bad' : '';
  let detail = '';
  let progress: number | null = null;
  const target =
    typeof t?.target_m === 'number' && Number.isFinite(t.target_m) && t.target_m > 0 ? t.target_m : null;
  switch (t?.state) {
    case 'requested':
      detail = t.detail || (target ? `takeoff to ${target.toFixed(1)} m requested` : 'takeoff requested');
      progress = 0;
      break;
    case 'climbing': {
      detail = t.detail || (target ? `climbing to ${target.toFixed(1)} m` : 'climbing');
      const alt = uav?.altitude_m;
      progress =
        target && typeof alt === 'number' && Number.isFinite(alt)
          ? Math.max(0, Math.min(1, alt / target))
          : null;
      break;
    }
    case 'complete':
      if (phase === 'taking_off' || phase === 'flying') detail = t.detail || 'takeoff complete';
      break;
    case 'failed':
      detail = `takeoff failed${t.detail ? `: ${t.detail}` : ''}`;
      cls = 'bad';
      break;
    default:
      break;
  }
  return { known, phase: words, cls, detail, progress };
}
