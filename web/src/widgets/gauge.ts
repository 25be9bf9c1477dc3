// The speed gauge (SVG): zones between the haptic thresholds, threshold ticks, the ground speed
// needle, and the glove's current haptic level.
import { gaugeModel } from '../gauge_model';

const NS = 'http://www.w3.org/2000/svg';
const ZONE_COLORS = ['#c8e6c9', '#fff59d', '#ffcc80', '#ef9a9a', '#e57373'];
const W = 560;
const H = 92;
const X0 = 20;
const X1 = W - 20;
const BAR_Y = 30;
const BAR_H = 26;

function svg<K extends keyof SVGElementTagNameMap>(
  tag: K,
  attrs: Record<string, string | number>,
): SVGElementTagNameMap[K] {
  const e = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, String(v));
  return e;
}

export class SpeedGauge {
  readonly root: SVGSVGElement;
  private scaleKey = '';
  private scale = svg('g', {});
  private needle = svg('g', {});
  private label = svg('text', {
    x: W / 2,
    y: 20,
    'text-anchor': 'middle',
    'font-size': 18,
    'font-weight': 800,
  });

  constructor() {
    this.root = svg('svg', {
      viewBox: `0 0 ${W} ${H}`,
      width: '100%',
      role: 'img',
      'aria-label': 'speed gauge',
    });
    this.needle.append(
      svg('polygon', { points: '0,-6 -9,-20 9,-20', fill: '#111' }),
      svg('rect', { x: -2, y: -4, width: 4, height: BAR_H + 8, fill: '#111' }),
    );
    this.root.append(this.scale, this.needle, this.label);
  }

  update(speedMps: number, thresholds: number[] | undefined, level: number): void {
    const m = gaugeModel(speedMps, thresholds);
    const key = `${m.max_m_s}|${m.ticks.map((t) => t.value).join(',')}`;
    if (key !== this.scaleKey) {
      this.scaleKey = key;
      this.drawScale(m.max_m_s, m.ticks);
    }
    const x = X0 + (X1 - X0) * m.needle_frac;
    this.needle.setAttribute('transform', `translate(${x.toFixed(1)},${BAR_Y - 4})`);
    const txt = `${Number.isFinite(speedMps) ? speedMps.toFixed(2) : '–'} m/s   ·   haptic level ${level}/${m.ticks.length}`;
    if (this.label.textContent !== txt) this.label.textContent = txt;
    // the label beside the needle, on the side with room, never under it
    const rightOfNeedle = x < W / 2;
    const lx = (rightOfNeedle ? x + 16 : x - 16).toFixed(0);
    if (this.label.getAttribute('x') !== lx) this.label.setAttribute('x', lx);
    const anchor = rightOfNeedle ? 'start' : 'end';
    if (this.label.getAttribute('text-anchor') !== anchor) this.label.setAttribute('text-anchor', anchor);
  }

  private drawScale(max: number, ticks: { value: number; frac: number; level: number }[]): void {
    this.scale.replaceChildren();
    const bounds = [0, ...ticks.map((t) => t.frac), 1];
    for (let i = 0; i + 1 < bounds.length; i++) {
      const a = X0 + (X1 - X0) * bounds[i];
      const b = X0 + (X1 - X0) * bounds[i + 1];
      this.scale.append(
        svg('rect', {
          x: a,
          y: BAR_Y,
          width: Math.max(0, b - a),
          height: BAR_H,
          fill: ZONE_COLORS[Math.min(i, ZONE_COLORS.length - 1)],
        }),
      );
    }
    this.scale.append(
      svg('rect', {
        x: X0,
        y: BAR_Y,
        width: X1 - X0,
        height: BAR_H,
        fill: 'none',
        stroke: '#111',
        'stroke-width': 2,
      }),
    );
    for (const t of ticks) {
      const x = X0 + (X1 - X0) * t.frac;
      this.scale.append(
        svg('line', {
          x1: x,
          x2: x,
          y1: BAR_Y - 2,
          y2: BAR_Y + BAR_H + 6,
          stroke: '#b71c1c',
          'stroke-width': 3,
        }),
      );
      const tx = svg('text', {
        x,
        y: BAR_Y + BAR_H + 22,
        'text-anchor': 'middle',
        'font-size': 14,
        'font-weight': 700,
        fill: '#b71c1c',
      });
      tx.textContent = `L${t.level} ${t.value} m/s`;
      this.scale.append(tx);
    }
    for (const v of [0, max]) {
      const tx = svg('text', {
        x: v === 0 ? X0 : X1,
        y: BAR_Y + BAR_H + 22,
        'text-anchor': v === 0 ? 'start' : 'end',
        'font-size': 13,
        fill: '#333',
      });
      tx.textContent = `${v}`;
      this.scale.append(tx);
    }
  }
}
