// A uPlot time plot with two y scales (deg or deg/s on the left, m/s on the right), optional
// vertical event marks and a cursor line, sized to its container.
import uPlot from 'uplot';
import type { EventMark } from '../series';

export interface SeriesDef {
  label: string;
  color: string;
  scale: 'left' | 'right';
  dash?: number[];
}

export interface PlotOptions {
  title: string;
  left_unit: string;
  right_unit: string;
  /** smallest span shown on each y scale (a flat 0 line is not blown up to 0..100) */
  left_min_span?: number;
  right_min_span?: number;
  height?: number;
  sync_key?: string;
  /** x axis title; '' for none (saves its height) */
  x_label?: string;
  /** the legend shows the values under the cursor (default true); false: names only */
  legend_values?: boolean;
}

export class TimePlot {
  readonly plot: uPlot;
  marks: EventMark[] = [];
  cursor_t: number | null = null;
  private ro: ResizeObserver;

  constructor(
    private container: HTMLElement,
    defs: SeriesDef[],
    o: PlotOptions,
  ) {
    const opts: uPlot.Options = {
      title: o.title,
      width: plot_width(container),
      height: o.height ?? 200,
      scales: {
        x: { time: false },
        left: { auto: true, range: (_u, min, max) => padded_range(min, max, o.left_min_span ?? 2) },
        right: { auto: true, range: (_u, min, max) => padded_range(min, max, o.right_min_span ?? 1) },
      },
      cursor: o.sync_key ? { sync: { key: o.sync_key } } : {},
      legend: { live: o.legend_values ?? true },
      axes: [
        {
          label: o.x_label === '' ? undefined : (o.x_label ?? 't (s)'),
          stroke: '#111',
          grid: { stroke: '#ddd' },
        },
        // fixed axis widths: plots stacked on one time axis line up whatever their tick labels
        { scale: 'left', label: o.left_unit, stroke: '#111', grid: { stroke: '#ddd' }, size: 56 },
        { scale: 'right', label: o.right_unit, side: 1, stroke: '#111', grid: { show: false }, size: 56 },
      ],
      series: [
        { label: 't' },
        ...defs.map((d) => ({
          label: d.label,
          stroke: d.color,
          width: 2,
          scale: d.scale,
          dash: d.dash,
          spanGaps: false,
        })),
      ],
      hooks: { draw: [(u: uPlot) => this.draw_marks(u)] },
    };
    const empty: uPlot.AlignedData = [[], ...defs.map(() => [])] as unknown as uPlot.AlignedData;
    this.plot = new uPlot(opts, empty, container);
    this.ro = new ResizeObserver(() => {
      const w = plot_width(this.container);
      if (Math.abs(w - this.plot.width) > 4) this.plot.setSize({ width: w, height: this.plot.height });
    });
    this.ro.observe(container);
  }

  set_data(data: (number | null)[][], x_range?: [number, number]): void {
    this.plot.setData(data as unknown as uPlot.AlignedData, !x_range);
    if (x_range) this.plot.setScale('x', { min: x_range[0], max: x_range[1] });
  }

  redraw(): void {
    this.plot.redraw(false, false);
  }

  private draw_marks(u: uPlot): void {
    const ctx = u.ctx;
    const { top, height } = u.bbox;
    ctx.save();
    let row = 0;
    let last_x = -Infinity;
    for (const m of this.marks) {
      const x = u.valToPos(m.t_s, 'x', true);
      // labels of marks close together go on successive lines instead of over each other
      row = x - last_x < 70 * devicePixelRatio ? (row + 1) % 3 : 0;
      last_x = x;
      if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) continue;
      ctx.strokeStyle = m.color;
      ctx.lineWidth = 2 * devicePixelRatio;
      ctx.setLineDash([6, 4]);
      ctx.beginPath();
      ctx.moveTo(x, top);
      ctx.lineTo(x, top + height);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.fillStyle = m.color;
      ctx.font = `${11 * devicePixelRatio}px sans-serif`;
      ctx.fillText(m.label, x + 3, top + (12 + 12 * row) * devicePixelRatio);
    }
    if (this.cursor_t !== null) {
      const x = u.valToPos(this.cursor_t, 'x', true);
      ctx.strokeStyle = '#000';
      ctx.lineWidth = 2 * devicePixelRatio;
      ctx.beginPath();
      ctx.moveTo(x, top);
      ctx.lineTo(x, top + height);
      ctx.stroke();
    }
    ctx.restore();
  }

  destroy(): void {
    this.ro.disconnect();
    this.plot.destroy();
  }
}

/**
 * A y range covering [min, max] with 5 % headroom and at least `min_span` wide (centred on the
 * data); an empty scale (no finite value) gets [-min_span/2, min_span/2].
 */
export function padded_range(min: number | null, max: number | null, min_span: number): [number, number] {
  if (min === null || max === null || !Number.isFinite(min) || !Number.isFinite(max))
    return [-min_span / 2, min_span / 2];
  const pad = (max - min) * 0.05;
  let lo = min - pad,
    hi = max + pad;
  if (hi - lo < min_span) {
    const c = (min + max) / 2;
    lo = c - min_span / 2;
    hi = c + min_span / 2;
  }
  return [lo, hi];
}

/** Inner width of the container (content box), so the plot never pushes its container wider. */
function plot_width(container: HTMLElement): number {
  const cs = getComputedStyle(container);
  const pad = parseFloat(cs.paddingLeft || '0') + parseFloat(cs.paddingRight || '0');
  return Math.max(280, Math.floor((container.clientWidth || 600) - pad));
}
