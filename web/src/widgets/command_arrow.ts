// Top-down view of the commanded velocity (body frame: forward up the widget, right to the right)
// and the yaw rate as an arc (clockwise + , as the command's sign).
const NS = 'http://www.w3.org/2000/svg';
const R = 70; // px for the full scale

function svg<K extends keyof SVGElementTagNameMap>(
  tag: K,
  attrs: Record<string, string | number>,
): SVGElementTagNameMap[K] {
  const e = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  return e;
}

/** Arrow tip in widget px (origin at the centre, y down) for a body-frame velocity. */
export function arrowTip(forwardMps: number, rightMps: number, fullScaleMps: number): [number, number] {
  const f = Number.isFinite(forwardMps) ? forwardMps : 0;
  const r = Number.isFinite(rightMps) ? rightMps : 0;
  const s = fullScaleMps > 0 ? R / fullScaleMps : 0;
  let x = r * s;
  let y = -f * s;
  const len = Math.hypot(x, y);
  if (len > R) {
    x = (x * R) / len;
    y = (y * R) / len;
  }
  return [x, y];
}

export class CommandArrow {
  readonly root: SVGSVGElement;
  private shaft = svg('line', {
    x1: 0,
    y1: 0,
    x2: 0,
    y2: 0,
    stroke: '#0b4f9c',
    'stroke-width': 7,
    'stroke-linecap': 'round',
  });
  private head = svg('circle', { cx: 0, cy: 0, r: 8, fill: '#0b4f9c' });
  private yaw = svg('path', { d: '', fill: 'none', stroke: '#6a1b9a', 'stroke-width': 6 });

  constructor(
    private fullScaleMps = 3,
    private fullYawDps = 60,
  ) {
    this.root = svg('svg', {
      viewBox: '-95 -95 190 190',
      width: 160,
      height: 160,
      role: 'img',
      'aria-label': 'commanded velocity',
    });
    this.root.append(
      svg('circle', { cx: 0, cy: 0, r: R, fill: '#fafafa', stroke: '#555', 'stroke-width': 2 }),
      svg('circle', { cx: 0, cy: 0, r: R / 2, fill: 'none', stroke: '#bbb', 'stroke-width': 1 }),
      svg('line', { x1: -R, y1: 0, x2: R, y2: 0, stroke: '#bbb' }),
      svg('line', { x1: 0, y1: -R, x2: 0, y2: R, stroke: '#bbb' }),
      this.yaw,
      this.shaft,
      this.head,
      svg('polygon', { points: '0,-12 -8,8 8,8', fill: '#111' }),
    );
    const fwd = svg('text', {
      x: 0,
      y: -R - 8,
      'text-anchor': 'middle',
      'font-size': 13,
      'font-weight': 700,
    });
    fwd.textContent = 'forward';
    this.root.append(fwd);
  }

  setScale(fullScaleMps: number): void {
    if (fullScaleMps > 0) this.fullScaleMps = fullScaleMps;
  }

  update(forwardMps: number, rightMps: number, yawRateDps: number): void {
    const [x, y] = arrowTip(forwardMps, rightMps, this.fullScaleMps);
    this.shaft.setAttribute('x2', x.toFixed(1));
    this.shaft.setAttribute('y2', y.toFixed(1));
    this.head.setAttribute('cx', x.toFixed(1));
    this.head.setAttribute('cy', y.toFixed(1));
    const yr = Number.isFinite(yawRateDps) ? yawRateDps : 0;
    const frac = Math.max(-1, Math.min(1, yr / this.fullYawDps));
    if (Math.abs(frac) < 0.01) {
      this.yaw.setAttribute('d', '');
      return;
    }
    // arc on the rim from the top, clockwise for positive (screen y down: clockwise = +angle)
    const r = R + 10;
    const a = frac * Math.PI * 0.9;
    const ex = r * Math.sin(a);
    const ey = -r * Math.cos(a);
    const large = Math.abs(a) > Math.PI ? 1 : 0;
    const sweep = frac > 0 ? 1 : 0;
    this.yaw.setAttribute('d', `M 0 ${-r} A ${r} ${r} 0 ${large} ${sweep} ${ex.toFixed(1)} ${ey.toFixed(1)}`);
  }
}
