// Bounded time-series buffers for the live plots: fixed capacity, oldest dropped, a time window
// view in uPlot's column layout ([t, s1, s2, ...]).

export class RingSeries {
  private t: Float64Array;
  private cols: Float64Array[];
  private head = 0; // next write index
  private n = 0;

  constructor(
    readonly capacity: number,
    readonly columns: number,
  ) {
    this.t = new Float64Array(capacity);
    this.cols = Array.from({ length: columns }, () => new Float64Array(capacity));
  }

  get length(): number {
    return this.n;
  }

  /** Appends one row; a time not after the last one restarts the buffer (clock reset). */
  push(t: number, values: ArrayLike<number>): void {
    if (this.n > 0 && !(t > this.lastT())) {
      if (t < this.lastT()) this.clear();
      else return; // same timestamp: keep the first
    }
    this.t[this.head] = t;
    for (let c = 0; c < this.columns; c++) {
      const v = values[c];
      this.cols[c][this.head] = typeof v === 'number' && Number.isFinite(v) ? v : NaN;
    }
    this.head = (this.head + 1) % this.capacity;
    if (this.n < this.capacity) this.n++;
  }

  lastT(): number {
    return this.t[(this.head - 1 + this.capacity) % this.capacity];
  }

  clear(): void {
    this.head = 0;
    this.n = 0;
  }

  /** Rows with t >= tEnd - windowS, oldest first, as uPlot data; NaN becomes null. */
  window(windowS: number, tEnd = this.lastT()): (number | null)[][] {
    const start = (this.head - this.n + this.capacity) % this.capacity;
    const out: (number | null)[][] = Array.from({ length: this.columns + 1 }, () => []);
    for (let i = 0; i < this.n; i++) {
      const k = (start + i) % this.capacity;
      const t = this.t[k];
      if (t < tEnd - windowS || t > tEnd) continue;
      out[0].push(t);
      for (let c = 0; c < this.columns; c++) {
        const v = this.cols[c][k];
        out[c + 1].push(Number.isNaN(v) ? null : v);
      }
    }
    return out;
  }
}
