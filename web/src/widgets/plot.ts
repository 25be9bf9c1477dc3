// A uPlot time plot with two y scales (deg or deg/s on the left, m/s on the right), optional
// vertical event marks and a cursor line, sized to its container.
import uPlot from 'uplot';
import { interiorNulls, type EventMark } from '../series';

export interface SeriesDef {
  label: string;
  color: string;
  scale: 'left' | 'right';
  dash?: number[];
}

export interface PlotOptions {
  title: string;
  leftUnit: string;
  rightUnit: string;
  /** smallest span shown on each y scale (a flat 0 line is not blown up to 0..100) */
  leftMinSpan?: number;
  rightMinSpan?: number;
  height?: number;
  syncKey?: string;
  /** x axis title; '' for none (saves its height) */
  xLabel?: string;
  /** the legend shows the values under the cursor (default true); false: names only */
  legendValues?: boolean;
  /**
   * after each setData, the container's data-line-breaks says, per series label, how many nulls
   * lie between its first and last sample (each breaks the drawn line): what the e2e test reads
   */
  reportLineBreaks?: boolean;
}

export class TimePlot {
  readonly plot: uPlot;
  marks: EventMark[] = [];
  cursorT: number | null = null;
  private ro: ResizeObserver;

  constructor(
    private container: HTMLElement,
    private defs: SeriesDef[],
    private o: PlotOptions,
  ) {
    const opts: uPlot.Options = {
      title: o.title,
      width: plotWidth(container),
      height: o.height ?? 200,
      scales: {
        x: { time: false },
        left: { auto: true, range: (_u, min, max) => paddedRange(min, max, o.leftMinSpan ?? 2) },
        right: { auto: true, range: (_u, min, max) => paddedRange(min, max, o.rightMinSpan ?? 1) },
      },
      cursor: o.syncKey ? { sync: { key: o.syncKey } } : {},
      legend: { live: o.legendValues ?? true },
      axes: [
        {
          label: o.xLabel === '' ? undefined : (o.xLabel ?? 't (s)'),
          stroke: '#111',
          grid: { stroke: '#ddd' },
        },
        // fixed axis widths: plots stacked on one time axis line up whatever their tick labels
        { scale: 'left', label: o.leftUnit, stroke: '#111', grid: { stroke: '#ddd' }, size: 56 },
        { scale: 'right', label: o.rightUnit, side: 1, stroke: '#111', grid: { show: false }, size: 56 },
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
      hooks: { draw: [(u: uPlot) => this.drawMarks(u)] },
    };
    const empty: uPlot.AlignedData = [[], ...defs.map(() => [])] as unknown as uPlot.AlignedData;
    this.plot = new uPlot(opts, empty, container);
    this.ro = new ResizeObserver(() => {
      const w = plotWidth(this.container);
      if (Math.abs(w - this.plot.width) > 4) this.plot.setSize({ width: w, height: this.plot.height });
    });
    this.ro.observe(container);
  }

  setData(data: (number | null)[][], xRange?: [number, number]): void {
    this.plot.setData(data as unknown as uPlot.AlignedData, !xRange);
    if (xRange) this.plot.setScale('x', { min: xRange[0], max: xRange[1] });
    if (this.o.reportLineBreaks)
      this.container.dataset.lineBreaks = JSON.stringify(lineBreaks(this.defs, data));
  }

  redraw(): void {
    this.plot.redraw(false, false);
  }

  private drawMarks(u: uPlot): void {
    const ctx = u.ctx;
    const { top, height } = u.bbox;
    ctx.save();
    let row = 0;
    let lastX = -Infinity;
    for (const m of this.marks) {
      const x = u.valToPos(m.t_s, 'x', true);
      // labels of marks close together go on successive lines instead of over each other
      row = x - lastX < 70 * devicePixelRatio ? (row + 1) % 3 : 0;
      lastX = x;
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
    if (this.cursorT !== null) {
      const x = u.valToPos(this.cursorT, 'x', true);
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

/** Per series label, the nulls between its first and last sample in uPlot columns [t, ...series]. */
export function lineBreaks(defs: SeriesDef[], data: (number | null)[][]): Record<string, number> {
  const out: Record<string, number> = {};
  defs.forEach((d, k) => (out[d.label] = interiorNulls(data[k + 1] ?? [])));
  return out;
}

/**
 * A y range covering [min, max] with 5 % headroom and at least `minSpan` wide (centred on the
 * data); an empty scale (no finite value) gets [-minSpan/2, minSpan/2].
 */
export function paddedRange(min: number | null, max: number | null, minSpan: number): [number, number] {
  if (min === null || max === null || !Number.isFinite(min) || !Number.isFinite(max))
    return [-minSpan / 2, minSpan / 2];
  const pad = (max - min) * 0.05;
  let lo = min - pad,
    hi = max + pad;
  if (hi - lo < minSpan) {
    const c = (min + max) / 2;
    lo = c - minSpan / 2;
    hi = c + minSpan / 2;
  }
  return [lo, hi];
}

/** Inner width of the container (content box), so the plot never pushes its container wider. */
function plotWidth(container: HTMLElement): number {
  const cs = getComputedStyle(container);
  const pad = parseFloat(cs.paddingLeft || '0') + parseFloat(cs.paddingRight || '0');
  return Math.max(280, Math.floor((container.clientWidth || 600) - pad));
}
