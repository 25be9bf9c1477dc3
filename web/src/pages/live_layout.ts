// The live view's panels as elements: the value cells (registered through `val` by test id), the
// widgets' roots and the control buttons, which call back into the page. Layout only: no state.
import { el } from '../dom';

export const FINGER_NAMES = ['thumb', 'index', 'middle', 'ring', 'little'];

export interface LiveLayoutParts {
  /** A value cell with this test id (and class), registered by the page to be filled. */
  val: (id: string, cls?: string) => HTMLElement;
  /** the speed gauge's and the command arrow's drawings */
  gauge: SVGSVGElement;
  arrow: SVGSVGElement;
  arm: () => void;
  disarm: () => void;
  takeoff: (altText: string) => void;
  post: (path: string, what: string) => void;
}

export function liveLayout(parts: LiveLayoutParts): HTMLElement {
  const val = parts.val;
  const row = (label: string, id: string) => el('tr', {}, el('td', {}, label), el('td', {}, val(id)));
  const angle = (label: string, id: string) =>
    el('div', {}, el('div', { class: 'label' }, label), val(id, 'big'));
  const fingers = el('div', { class: 'flexbars' });
  for (const name of FINGER_NAMES) {
    fingers.append(
      el(
        'div',
        { class: 'flexbar', 'data-finger': name },
        el('span', {}, name),
        el('div', { class: 'track' }, el('div', { class: 'fill' })),
        val(`flex-${name}`),
      ),
    );
  }
  const left = el(
    'section',
    { class: 'panel' },
    el('h3', {}, 'Hand (vs the reference pose)'),
    el('div', { class: 'hand3d', 'data-testid': 'hand3d' }),
    el(
      'div',
      { class: 'angles' },
      angle('tilt forward', 'tilt-forward'),
      angle('tilt right', 'tilt-right'),
      angle('yaw left', 'yaw-left'),
    ),
    el('div', { class: 'muted abs-angles' }, 'absolute roll / pitch / yaw (ENU): ', val('abs-angles')),
    fingers,
  );
  const log = el(
    'section',
    { class: 'panel aplog' },
    el('h3', {}, 'Autopilot messages ', el('span', { class: 'muted h3-note' }, 'newest first')),
    el(
      'div',
      { class: 'aplog-lines', 'data-testid': 'autopilot-log' },
      el('div', { class: 'muted aplog-empty' }, 'no message from the autopilot'),
    ),
  );
  const leftCol = el('div', { class: 'live-left' }, left, log);

  const gaugePanel = el(
    'section',
    { class: 'panel gauge-panel wide', 'data-testid': 'gauge-panel' },
    el('div', { class: 'haptic-alert', 'data-testid': 'haptic-alert', hidden: true }),
    el('h3', {}, 'Speed vs haptic thresholds'),
    parts.gauge,
  );
  const command = el(
    'section',
    { class: 'panel' },
    el('h3', {}, 'Command (body frame)'),
    el(
      'div',
      { class: 'command-body' },
      parts.arrow,
      el(
        'table',
        { class: 'kv' },
        row('forward', 'cmd-forward'),
        row('right', 'cmd-right'),
        row('down', 'cmd-down'),
        row('yaw rate', 'cmd-yaw'),
        row('alt target', 'cmd-alt'),
        row('motion', 'cmd-motion'),
      ),
    ),
  );
  const gesture = el(
    'section',
    { class: 'panel' },
    el('h3', {}, 'Gestures'),
    el(
      'table',
      { class: 'kv fixed' },
      row('gripper', 'gripper'),
      row('last gesture', 'last-gesture'),
      row('recognising', 'recognising'),
      row('Finger Lock', 'finger-lock'),
      row('reference pose', 'reference-set'),
      row('hand still', 'quasi-static'),
    ),
  );
  const mid = el('div', { class: 'mid' }, gaugePanel, command, gesture);

  const alt = el('input', {
    type: 'number',
    min: 0.5,
    max: 20,
    step: 0.5,
    value: 1.5,
    'data-testid': 'takeoff-alt',
    'aria-label': 'takeoff altitude (m)',
  });
  const b = (label: string, id: string, cls: string, fn: () => void) =>
    el('button', { class: cls, 'data-testid': id, onclick: fn }, label);
  const controls = el(
    'section',
    { class: 'panel' },
    el('h3', {}, 'Controls'),
    el(
      'div',
      { class: 'controls' },
      b('Arm', 'btn-arm', 'danger', parts.arm),
      b('Disarm', 'btn-disarm', '', parts.disarm),
      b('Takeoff', 'btn-takeoff', 'primary', () => parts.takeoff(alt.value)),
      alt,
      el('span', {}, 'm'),
    ),
    el(
      'div',
      { class: 'controls', style: 'margin-top:6px' },
      b('Land', 'btn-land', '', () => parts.post('/api/uav/land', 'Land')),
      b('Hold (space)', 'btn-hold', '', () => parts.post('/api/uav/hold', 'Hold')),
      b('Reset pose (R)', 'btn-reset-pose', '', () => parts.post('/api/pose/reset', 'Reset pose')),
    ),
    el(
      'div',
      { class: 'phase', 'data-testid': 'flight-phase' },
      el('div', { class: 'phase-bar', hidden: true }),
      el('span', { class: 'muted' }, 'phase '),
      val('phase'),
      el('span', { class: 'phase-detail', 'data-testid': 'takeoff-detail' }),
    ),
    el('div', { class: 'action-result muted', 'data-testid': 'action-result' }, 'no action yet'),
  );
  const preflight = el(
    'section',
    { class: 'panel preflight', 'data-testid': 'preflight' },
    el('h3', {}, 'Preflight ', el('span', { class: 'go-chip', 'data-testid': 'preflight-go' }, '–')),
    el(
      'ul',
      { class: 'checklist', 'data-testid': 'preflight-items' },
      el('li', { class: 'muted empty' }, 'the console sends no checklist'),
    ),
  );
  const cell = (label: string, id: string) => el('div', { class: 'cell' }, el('span', {}, label), val(id));
  const uav = el(
    'section',
    { class: 'panel uav' },
    el('h3', {}, 'UAV'),
    el(
      'div',
      { class: 'cells two' },
      cell('link', 'uav-link'),
      cell('armed', 'uav-armed'),
      cell('mode', 'uav-mode'),
      cell('state', 'uav-landed'),
      cell('altitude', 'uav-alt'),
      cell('speed', 'uav-speed'),
      cell('battery', 'uav-battery'),
      cell('gripper', 'uav-gripper'),
    ),
  );
  const glove = el(
    'section',
    { class: 'panel wide' },
    el('h3', {}, 'Glove'),
    el(
      'div',
      { class: 'cells' },
      cell('glove', 'glove-id'),
      cell('rate', 'glove-rate'),
      cell('loss', 'glove-loss'),
      cell('last frame', 'glove-age'),
      cell('battery', 'glove-battery'),
      cell('rejected', 'glove-rejected'),
      cell('authentication', 'glove-auth'),
    ),
  );
  mid.append(glove);
  const right = el('div', { class: 'live-right' }, controls, preflight, uav);

  return el(
    'div',
    {},
    el(
      'div',
      { class: 'stale-note', 'data-testid': 'stale-note', hidden: true },
      'Data stale: the values below are not live.',
    ),
    el('div', { class: 'live', 'data-testid': 'live' }, leftCol, mid, right),
    el(
      'div',
      { class: 'plots' },
      el('div', { class: 'panel plot-angles' }),
      el('div', { class: 'panel plot-rates' }),
    ),
  );
}
