import { describe, expect, it } from 'vitest';
import { actionKey, answerOutcome, errorOutcome, RecentRefusals, uavEventOutcome } from './action_answer';
import type { EventMessage } from './types';

const uavEv = (fields: Record<string, unknown>): EventMessage => ({
  type: 'event',
  kind: 'uav',
  t_ms: 0,
  ...fields,
});

describe('answerOutcome', () => {
  it('200 accepted (the console waited for the vehicle)', () => {
    expect(answerOutcome('Arm', { action: 'arm', status: 'accepted', message: 'armed' })).toEqual({
      text: 'Arm: accepted — armed',
      error: false,
      final: true,
    });
    expect(answerOutcome('Land', { action: 'land', status: 'accepted' }).text).toBe('Land: accepted');
    expect(
      answerOutcome('Takeoff', { action: 'takeoff', status: 'accepted', message: 'takeoff accepted' }).text,
    ).toBe('Takeoff: accepted');
  });
  it('202 requested (an older console): sent, the answer follows', () => {
    expect(answerOutcome('Arm', { action: 'arm', status: 'requested' })).toEqual({
      text: 'Arm: sent',
      error: false,
      final: false,
    });
    expect(answerOutcome('Reset pose', null).text).toBe('Reset pose: sent');
  });
});

describe('errorOutcome', () => {
  it('409 from the autopilot: its reason, the action not said twice', () => {
    expect(
      errorOutcome('Arm', {
        status: 409,
        code: 'arm_refused',
        message: 'arm refused: PreArm: Need Position Estimate (MAV_RESULT_FAILED)',
      }),
    ).toEqual({
      text: 'Arm refused: PreArm: Need Position Estimate (MAV_RESULT_FAILED)',
      error: true,
      final: true,
    });
  });
  it('422 from the console names the failing item', () => {
    expect(
      errorOutcome('Takeoff', {
        status: 422,
        code: 'takeoff_refused',
        message: 'not ready: Home position: no home position yet',
      }).text,
    ).toBe('Takeoff refused: not ready: Home position: no home position yet');
  });
  it('a refusal or failure message in other words keeps them', () => {
    expect(errorOutcome('Arm', { status: 409, message: 'Arm failed: link lost' }).text).toBe(
      'Arm failed: link lost',
    );
    expect(errorOutcome('Disarm', { status: 409, message: 'PreArm: Need Position Estimate' }).text).toBe(
      'Disarm refused: PreArm: Need Position Estimate',
    );
  });
  it('504: no answer from the vehicle, the action not said twice', () => {
    expect(
      errorOutcome('Arm', {
        status: 504,
        code: 'arm_no_answer',
        message: 'arm: no answer from the vehicle within 15 s',
      }).text,
    ).toBe('Arm failed: no answer from the vehicle within 15 s');
  });
  it('other errors are failures', () => {
    expect(
      errorOutcome('Hold', {
        status: 0,
        code: 'network',
        message: 'cannot reach the console (Failed to fetch)',
      }).text,
    ).toBe('Hold failed: cannot reach the console (Failed to fetch)');
    expect(errorOutcome('Arm', { status: 503, message: '' }).text).toBe('Arm failed: HTTP 503');
  });
});

describe('uavEventOutcome', () => {
  it('silent for accepted, says takeoff progress and refusals', () => {
    expect(uavEventOutcome(uavEv({ action: 'arm', result: 'accepted' }))).toBeNull();
    expect(uavEventOutcome(uavEv({ action: 'takeoff', result: 'complete', message: 'at 2.0 m' }))).toEqual({
      text: 'Takeoff complete — at 2.0 m',
      error: false,
      final: true,
    });
    expect(
      uavEventOutcome(uavEv({ action: 'takeoff', result: 'failed', message: 'no climb' })),
    ).toMatchObject({ text: 'Takeoff failed — no climb', error: true });
    expect(
      uavEventOutcome(uavEv({ action: 'arm', result: 'denied', message: 'PreArm: Need Position Estimate' })),
    ).toMatchObject({ text: 'UAV arm: denied — PreArm: Need Position Estimate', error: true });
    expect(uavEventOutcome({ ...uavEv({ result: 'x' }), kind: 'gesture' })).toBeNull();
  });
  it('progress is not news, landing is', () => {
    expect(
      uavEventOutcome(uavEv({ action: 'takeoff', result: 'climbing', message: 'climbing: 1.2 of 2.0 m' })),
    ).toBeNull();
    expect(uavEventOutcome(uavEv({ action: 'land', result: 'landed', message: 'landed' }))).toEqual({
      text: 'Landed — landed',
      error: false,
      final: true,
    });
  });
});

describe('RecentRefusals', () => {
  it('covers the event of a refusal the answer already said, for a while', () => {
    const r = new RecentRefusals(5000);
    r.note('/api/uav/arm', 1000);
    expect(r.covers(uavEv({ action: 'arm', result: 'denied' }), 1500)).toBe(true);
    expect(r.covers(uavEv({ action: 'arm', result: 'denied' }), 7000)).toBe(false);
    expect(r.covers(uavEv({ action: 'takeoff', result: 'failed' }), 1500)).toBe(false);
    expect(r.covers(uavEv({ action: 'arm', result: 'accepted' }), 1500)).toBe(false);
  });
  it('names gripper actions as events do', () => {
    expect(actionKey('/api/uav/gripper/close')).toBe('gripper_close');
    expect(actionKey('gripper_close')).toBe('gripper_close');
    const r = new RecentRefusals();
    r.note('/api/uav/gripper/close', 0);
    expect(r.covers(uavEv({ action: 'gripper_close', result: 'denied' }), 10)).toBe(true);
  });
});
