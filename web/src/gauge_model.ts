// The speed gauge's scale: range from the haptic thresholds, zone boundaries, needle position.

export interface GaugeModel {
  max_m_s: number;
  /** fraction 0..1 of each threshold along the scale */
  ticks: { value: number; frac: number; level: number }[];
  needle_frac: number;
  /** the level the speed is in: 0 below the first threshold, i after the i-th */
  zone: number;
}

export function gaugeModel(speedMps: number, thresholds: number[] | undefined): GaugeModel {
  const th = (thresholds ?? []).filter((v) => Number.isFinite(v) && v > 0).sort((a, b) => a - b);
  const top = th.length ? th[th.length - 1] : 3;
  const speed = Number.isFinite(speedMps) ? Math.max(0, speedMps) : 0;
  const maxMps = Math.max(Math.ceil(top * 1.3 * 2) / 2, Math.ceil(speed), 1);
  const ticks = th.map((value, i) => ({ value, frac: value / maxMps, level: i + 1 }));
  const zone = th.filter((v) => speed >= v).length;
  return { max_m_s: maxMps, ticks, needle_frac: Math.min(1, speed / maxMps), zone };
}
