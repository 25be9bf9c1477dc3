// Inline SVG illustrations of the calibration poses (side view of a right hand), by pose key.
// Unknown keys fall back on the step id, then on a generic hand.

const HAND_FLAT = `<rect x="60" y="88" width="120" height="26" rx="10" fill="#d9a066" stroke="#111" stroke-width="3"/>
  <rect x="176" y="92" width="60" height="16" rx="7" fill="#d9a066" stroke="#111" stroke-width="3"/>
  <rect x="20" y="92" width="44" height="20" rx="6" fill="#9e9e9e" stroke="#111" stroke-width="3"/>`;
const TABLE = `<rect x="10" y="116" width="240" height="10" fill="#795548"/>`;
const FIST = `<rect x="60" y="70" width="110" height="44" rx="16" fill="#d9a066" stroke="#111" stroke-width="3"/>
  <path d="M170 76 q34 6 26 34 q-6 14 -30 8" fill="#d9a066" stroke="#111" stroke-width="3"/>
  <rect x="20" y="82" width="44" height="22" rx="6" fill="#9e9e9e" stroke="#111" stroke-width="3"/>`;
const SPREAD = `<rect x="60" y="80" width="110" height="26" rx="10" fill="#d9a066" stroke="#111" stroke-width="3"/>
  <g stroke="#111" stroke-width="3" fill="#d9a066">
   <rect x="168" y="60" width="62" height="13" rx="6" transform="rotate(-18 168 66)"/>
   <rect x="168" y="82" width="68" height="13" rx="6"/>
   <rect x="168" y="102" width="60" height="13" rx="6" transform="rotate(14 168 108)"/></g>
  <rect x="20" y="84" width="44" height="20" rx="6" fill="#9e9e9e" stroke="#111" stroke-width="3"/>`;
const ARROWS_ROT = `<path d="M200 40 a60 30 0 1 1 -140 0" fill="none" stroke="#0b4f9c" stroke-width="5" marker-end="url(#ah)"/>`;
const STILL = `<text x="130" y="40" text-anchor="middle" font-size="20" font-weight="800" fill="#0b4f9c">HOLD STILL</text>`;
const TILT = `<g transform="rotate(20 120 100)">${HAND_FLAT}</g><path d="M230 60 q20 30 0 60" fill="none" stroke="#0b4f9c" stroke-width="5" marker-end="url(#ah)"/>`;
const DEFS = `<defs><marker id="ah" viewBox="0 0 10 10" refX="5" refY="5" markerWidth="5" markerHeight="5" orient="auto-start-reverse"><path d="M0 0 L10 5 L0 10 z" fill="#0b4f9c"/></marker></defs>`;

const POSES: Record<string, string> = {
  still: `${STILL}${HAND_FLAT}${TABLE}`,
  flat: `${HAND_FLAT}${TABLE}<text x="130" y="40" text-anchor="middle" font-size="18" font-weight="800" fill="#0b4f9c">FLAT, PALM DOWN</text>`,
  open: `${SPREAD}<text x="130" y="36" text-anchor="middle" font-size="18" font-weight="800" fill="#0b4f9c">FINGERS OPEN</text>`,
  fist: `${FIST}<text x="130" y="36" text-anchor="middle" font-size="18" font-weight="800" fill="#0b4f9c">CLOSE THE FIST</text>`,
  rotate: `${ARROWS_ROT}${HAND_FLAT}<text x="130" y="150" text-anchor="middle" font-size="16" font-weight="800" fill="#0b4f9c">TURN SLOWLY IN ALL DIRECTIONS</text>`,
  tilt: TILT,
};

const ALIASES: Record<string, string> = {
  gyro_bias: 'still',
  hold_still: 'still',
  reference: 'flat',
  reference_pose: 'flat',
  flat: 'flat',
  zero_back: 'flat',
  fingers_open: 'open',
  open_hand: 'open',
  fingers_closed: 'fist',
  fist: 'fist',
  mag: 'rotate',
  magnetometer: 'rotate',
  mag_hard_iron: 'rotate',
  accel: 'rotate',
  tilt: 'tilt',
};

/** Pose key used for a step (for tests and to pick the drawing). */
export function poseKey(pose: string | undefined, stepId: string): string {
  for (const k of [pose, stepId]) {
    if (!k) continue;
    if (POSES[k]) return k;
    if (ALIASES[k]) return ALIASES[k];
  }
  return 'flat';
}

export function poseSvg(pose: string | undefined, stepId: string): string {
  const key = poseKey(pose, stepId);
  return `<svg viewBox="0 0 260 170" xmlns="http://www.w3.org/2000/svg" role="img" aria-label="pose: ${key}">${DEFS}${POSES[key]}</svg>`;
}
