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
  height?: number;
  sync_key?: string;
  x_label?: string;
}

export class TimePlot {
  readonly plot: uPlot;
  marks: EventMark[] = [];
  cursor_t: number | null = null;
  private ro: ResizeObserver;

  constructor(private container: HTMLElement, defs: SeriesDef[], o: PlotOptions) {
    const opts: uPlot.Options = {
      title: o.title,
      width: plot_width(container),
      height: o.height ?? 200,
      scales: { x: { time: false }, left: { auto: true }, right: { auto: true } },
      cursor: o.sync_key ? { sync: { key: o.sync_key } } : {},
      legend: { live: true },
      axes: [
        { label: o.x_label ?? 't (s)', stroke: '#111', grid: { stroke: '#ddd' } },
        { scale: 'left', label: o.left_unit, stroke: '#111', grid: { stroke: '#ddd' } },
        { scale: 'right', label: o.right_unit, side: 1, stroke: '#111', grid: { show: false } },
      ],
      series: [
        { label: 't' },
        ...defs.map((d) => ({ label: d.label, stroke: d.color, width: 2, scale: d.scale, dash: d.dash, spanGaps: false })),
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
    for (const m of this.marks) {
      const x = u.valToPos(m.t_s, 'x', true);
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
      ctx.fillText(m.label, x + 3, top + 12 * devicePixelRatio);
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

/** Inner width of the container (content box), so the plot never pushes its container wider. */
function plot_width(container: HTMLElement): number {
  const cs = getComputedStyle(container);
  const pad = parseFloat(cs.paddingLeft || '0') + parseFloat(cs.paddingRight || '0');
  return Math.max(280, Math.floor((container.clientWidth || 600) - pad));
}
