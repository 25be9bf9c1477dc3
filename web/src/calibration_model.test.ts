import { describe, expect, it } from 'vitest';
import { allDone, applyCalibrationEvent, currentStepIndex, refusalText } from './calibration_model';
import type { CalibrationStep, EventMessage } from './types';

// Steps as GET /api/calibration gives them (server/app/calibration_wizard.cpp).
const step = (id: string, status: CalibrationStep['status'], required = true): CalibrationStep => ({
  id,
  title: id,
  instruction: '',
  duration_s: 2,
  required,
  status,
  progress: 0,
});
const ev = (fields: Record<string, unknown>): EventMessage => ({
  type: 'event',
  kind: 'calibration',
  t_ms: 0,
  ...fields,
});

describe('applyCalibrationEvent', () => {
  it('takes progress, then a refusal with its code and sentence', () => {
    let steps = [step('gyro_bias', 'running'), step('neutral_pose', 'pending')];
    steps = applyCalibrationEvent(steps, ev({ step: 'gyro_bias', status: 'running', progress: 0.4 }));
    expect(steps[0].progress).toBe(0.4);
    steps = applyCalibrationEvent(
      steps,
      ev({
        step: 'gyro_bias',
        status: 'refused',
        progress: 1,
        reason: 'moving',
        detail: 'index: the hand moved',
      }),
    );
    expect(steps[0]).toMatchObject({ status: 'refused', reason: 'moving', detail: 'index: the hand moved' });
    expect(steps[1].status).toBe('pending');
  });
  it('clears the refusal when the step runs again, and sets quality when done', () => {
    let steps: CalibrationStep[] = [{ ...step('gyro_bias', 'refused'), reason: 'moving', detail: 'moved' }];
    steps = applyCalibrationEvent(steps, ev({ step: 'gyro_bias', status: 'running', progress: 0 }));
    expect(steps[0]).toMatchObject({ status: 'running', reason: null, detail: null });
    steps = applyCalibrationEvent(
      steps,
      ev({ step: 'gyro_bias', status: 'done', progress: 0.99, quality: 0.012 }),
    );
    expect(steps[0]).toMatchObject({ status: 'done', progress: 1, quality: 0.012 });
  });
  it('ignores the save event and other kinds', () => {
    const steps = [step('gyro_bias', 'done')];
    expect(applyCalibrationEvent(steps, ev({ step: 'save', status: 'done' }))).toEqual(steps);
    expect(
      applyCalibrationEvent(steps, { ...ev({ step: 'gyro_bias', status: 'refused' }), kind: 'gesture' }),
    ).toBe(steps);
  });
});

describe('allDone', () => {
  it('needs every required step done, not the optional one', () => {
    expect(
      allDone({ steps: [step('a', 'done'), step('magnetometer', 'pending', false), step('b', 'done')] }),
    ).toBe(true);
    expect(
      allDone({ steps: [step('a', 'done'), step('magnetometer', 'done', false), step('b', 'refused')] }),
    ).toBe(false);
    expect(allDone({ steps: [] })).toBe(false);
  });
  it('treats a step without the flag as required', () => {
    const s = step('a', 'pending');
    delete s.required;
    expect(allDone({ steps: [s, step('b', 'done')] })).toBe(false);
  });
});

describe('currentStepIndex and refusalText', () => {
  it('points at the first step not done', () => {
    expect(currentStepIndex([step('a', 'done'), step('b', 'refused'), step('c', 'pending')])).toBe(1);
    expect(currentStepIndex([step('a', 'done'), step('b', 'done')])).toBe(1);
  });
  it.each([
    [
      'no glove frames arrived during the step',
      'no_data',
      'no glove frames arrived during the step (no_data)',
    ],
    [null, 'moving', 'moving'],
    ['only the sentence', '', 'only the sentence'],
    [null, null, 'no reason given'],
  ])('detail %s, reason %s -> %s', (detail, reason, text) => {
    expect(refusalText({ ...step('a', 'refused'), detail, reason })).toBe(text);
  });
});
