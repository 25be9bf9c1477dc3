import { describe, expect, it } from 'vitest';
import { itemText, phaseLine, preflightSummary, PREFLIGHT_IDS, takeoffGate } from './preflight_model';
import type { Preflight, PreflightItem, StateSnapshot } from './types';

const LABELS: Record<string, string> = {
  glove_fresh: 'Glove streaming',
  glove_calibrated: 'Glove calibrated',
  reference_set: 'Reference pose',
  uav_link: 'UAV link',
  prearm: 'Pre-arm checks',
  estimator: 'Estimator',
  home: 'Home position',
  gps: 'GPS',
  battery: 'Battery',
  armed: 'Armed',
};
// A checklist as the console sends it: every id in order, all ok but the ones given.
function checklist(over: Record<string, [PreflightItem['state'], string?]> = {}, go?: boolean): Preflight {
  const items = PREFLIGHT_IDS.map((id) => ({
    id,
    label: LABELS[id],
    state: over[id]?.[0] ?? 'ok',
    detail: over[id]?.[1] ?? '',
  }));
  return {
    go: go ?? items.every((i) => i.state === 'ok' || i.state === 'na' || i.state === 'unknown'),
    items,
  };
}
const snap = (preflight: Preflight | undefined, armed: boolean, uav: Partial<StateSnapshot['uav']> = {}) =>
  ({ t_ms: 0, preflight, uav: { armed, altitude_m: 0, ...uav } }) as unknown as StateSnapshot;

describe('preflightSummary', () => {
  it('NO-GO names the first failing item in the console order', () => {
    const s = preflightSummary(
      checklist({ home: ['fail', 'no home position yet'], armed: ['fail', 'disarmed'], gps: ['unknown'] }),
    );
    expect(s).toMatchObject({ known: true, go: false, headline: 'NO-GO', failing: 2 });
    expect(s.firstFailing?.id).toBe('home');
    expect(itemText(s.firstFailing!)).toBe('Home position: no home position yet');
  });
  it('GO with na and unknown items', () => {
    const s = preflightSummary(checklist({ gps: ['na', 'simulator'], estimator: ['unknown'] }));
    expect(s).toMatchObject({ go: true, headline: 'GO', failing: 0, firstFailing: null });
  });
  it('the console flag decides', () => {
    expect(preflightSummary(checklist({}, false)).headline).toBe('NO-GO');
    const noFlag = { items: checklist({ battery: ['fail', '13.1 V'] }).items } as Preflight;
    expect(preflightSummary(noFlag).go).toBe(false);
    expect(preflightSummary({ items: checklist().items } as Preflight).go).toBe(true);
  });
  it('an older console without a checklist', () => {
    expect(preflightSummary(undefined)).toMatchObject({ known: false, headline: '–', items: [] });
    expect(preflightSummary({ go: true } as unknown as Preflight).known).toBe(false);
  });
  it('reads an unknown state as unknown and a missing label from the id', () => {
    const s = preflightSummary({
      go: false,
      items: [{ id: 'new_check', state: 'weird' } as unknown as PreflightItem],
    });
    expect(s.items[0]).toMatchObject({ label: 'new check', state: 'unknown', detail: null });
  });
});

describe('takeoffGate', () => {
  it('disabled with the first failing item while NO-GO', () => {
    const g = takeoffGate(
      snap(checklist({ reference_set: ['fail', 'press Reset pose'], armed: ['fail', 'disarmed'] }), false),
    );
    expect(g).toEqual({ enabled: false, reason: 'Not ready: Reference pose: press Reset pose' });
  });
  it('disabled while not armed even when the checklist says GO', () => {
    expect(takeoffGate(snap(checklist(), false))).toMatchObject({
      enabled: false,
      reason: 'Not ready: arm first',
    });
  });
  it('enabled on GO and armed', () => {
    expect(takeoffGate(snap(checklist(), true)).enabled).toBe(true);
  });
  it('NO-GO without a failing item still says not ready', () => {
    expect(takeoffGate(snap(checklist({}, false), true))).toMatchObject({
      enabled: false,
      reason: 'Not ready (the console says NO-GO)',
    });
  });
  it('not gated by an older console, off before any state', () => {
    expect(takeoffGate(snap(undefined, false)).enabled).toBe(true);
    expect(takeoffGate(null).enabled).toBe(false);
  });
});

describe('phaseLine', () => {
  it('climbing: the console detail and progress from the altitude', () => {
    const p = phaseLine({
      flight_phase: 'taking_off',
      altitude_m: 1.2,
      takeoff: { state: 'climbing', target_m: 2, detail: 'climbing: 1.2 of 2.0 m' },
    } as StateSnapshot['uav']);
    expect(p).toMatchObject({
      known: true,
      phase: 'TAKING OFF',
      cls: 'warn',
      detail: 'climbing: 1.2 of 2.0 m',
    });
    expect(p.progress).toBeCloseTo(0.6);
  });
  it('requested without a detail, then complete while flying', () => {
    expect(
      phaseLine({
        flight_phase: 'ground',
        takeoff: { state: 'requested', target_m: 2 },
      } as StateSnapshot['uav']),
    ).toMatchObject({ phase: 'on the ground', detail: 'takeoff to 2.0 m requested', progress: 0 });
    expect(
      phaseLine({
        flight_phase: 'flying',
        takeoff: { state: 'complete', target_m: 2, detail: '' },
      } as StateSnapshot['uav']),
    ).toMatchObject({ phase: 'FLYING', cls: 'bad', detail: 'takeoff complete', progress: null });
  });
  it('an old complete takeoff says nothing once landed; a failure is shown', () => {
    expect(
      phaseLine({
        flight_phase: 'ground',
        takeoff: { state: 'complete', target_m: 2 },
      } as StateSnapshot['uav']).detail,
    ).toBe('');
    expect(
      phaseLine({
        flight_phase: 'ground',
        takeoff: { state: 'failed', detail: 'no climb within 10 s' },
      } as StateSnapshot['uav']),
    ).toMatchObject({ cls: 'bad', detail: 'takeoff failed: no climb within 10 s' });
  });
  it('an older console: unknown', () => {
    expect(phaseLine({ armed: false } as StateSnapshot['uav'])).toMatchObject({
      known: false,
      phase: '–',
      detail: '',
      progress: null,
    });
    expect(phaseLine(undefined).known).toBe(false);
  });
});
