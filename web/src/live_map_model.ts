// The live map's model (widgets/live_map.ts draws it): the fading trail, the view that follows the
// UAV, the commanded velocity in the world frame, and the words for the geofence distance. Pure.
import type { StateSnapshot, Vec3, World } from './types';

/** One trail point: north, east (m) and when it was seen (console ms). */
export interface TrailPoint {
  n: number;
  e: number;
  tMs: number;
}

/** The last `windowMs` of positions, at most one per `minStepM` of travel, bounded in length. */
export class Trail {
  private pts: TrailPoint[] = [];
  constructor(
    readonly windowMs = 30_000,
    readonly minStepM = 0.05,
    readonly capacity = 4000,
  ) {}

  push(n: number, e: number, tMs: number): void {
    if (!Number.isFinite(n) || !Number.isFinite(e) || !Number.isFinite(tMs)) return;
    const last = this.pts[this.pts.length - 1];
    if (last && tMs < last.tMs) this.pts = []; // the console restarted: a new trail
    const moved = last ? Math.hypot(n - last.n, e - last.e) : Infinity;
    if (last && moved < this.minStepM) last.tMs = tMs;
    else this.pts.push({ n, e, tMs });
    const cut = tMs - this.windowMs;
    let drop = 0;
    while (drop < this.pts.length - 1 && this.pts[drop].tMs < cut) drop++;
    if (this.pts.length - drop > this.capacity) drop = this.pts.length - this.capacity;
    if (drop > 0) this.pts.splice(0, drop);
  }

  points(): readonly TrailPoint[] {
    return this.pts;
  }

  /** 0 (oldest, about to fade out) .. 1 (now) for a point of the trail at `nowMs`. */
  opacity(p: TrailPoint, nowMs: number): number {
    return Math.max(0, Math.min(1, 1 - (nowMs - p.tMs) / this.windowMs));
  }
}

/** The commanded body velocity (forward, right) as north/east m/s at heading `yawDeg`. */
export function commandNed(forward: number, right: number, yawDeg: number): [number, number] {
  const y = ((Number.isFinite(yawDeg) ? yawDeg : 0) * Math.PI) / 180;
  const f = Number.isFinite(forward) ? forward : 0;
  const r = Number.isFinite(right) ? right : 0;
  return [f * Math.cos(y) - r * Math.sin(y), f * Math.sin(y) + r * Math.cos(y)];
}

export interface View {
  n0: number;
  n1: number;
  e0: number;
  e1: number;
}

/** Widest fence (m) the map shows whole; beyond it, a window follows the UAV. */
export const WHOLE_FENCE_M = 80;
/** Side of the following window, m. */
export const FOLLOW_SPAN_M = 30;

/** What the map shows: the whole fence (a room-sized world) with the UAV in it, else a square
 * window centred on the UAV; square either way, with a margin. */
export function mapView(
  world: World | null,
  fence: { min: Vec3; max: Vec3 } | null,
  n: number,
  e: number,
): View {
  const f =
    fence ?? (world?.bounds_ned_m ? { min: world.bounds_ned_m.min, max: world.bounds_ned_m.max } : null);
  const hasPos = Number.isFinite(n) && Number.isFinite(e);
  const cn = hasPos ? n : 0,
    ce = hasPos ? e : 0;
  if (f && Math.max(f.max[0] - f.min[0], f.max[1] - f.min[1]) <= WHOLE_FENCE_M) {
    let n0 = Math.min(f.min[0], cn),
      n1 = Math.max(f.max[0], cn),
      e0 = Math.min(f.min[1], ce),
      e1 = Math.max(f.max[1], ce);
    const span = Math.max(n1 - n0, e1 - e0) * 1.1;
    const mn = (n0 + n1) / 2,
      me = (e0 + e1) / 2;
    n0 = mn - span / 2;
    n1 = mn + span / 2;
    e0 = me - span / 2;
    e1 = me + span / 2;
    return { n0, n1, e0, e1 };
  }
  const h = FOLLOW_SPAN_M / 2;
  return { n0: cn - h, n1: cn + h, e0: ce - h, e1: ce + h };
}

/** The geofence line under the map, and how loud it is. */
export function boundsLine(b: StateSnapshot['bounds']): { text: string; cls: string } {
  if (!b) return { text: 'no geofence (the vehicle keeps its own)', cls: '' };
  if (b.state === 'off' || b.distance_m === null || b.distance_m === undefined)
    return { text: 'geofence: no position', cls: '' };
  const d = b.distance_m;
  if (b.state === 'outside')
    return d > -0.05
      ? { text: `AT the ${b.side} bound`, cls: 'bad' }
      : { text: `OUTSIDE the bounds: ${(-d).toFixed(1)} m beyond ${b.side}`, cls: 'bad' };
  const text = `${d.toFixed(1)} m to the ${b.side} bound`;
  return { text, cls: b.state === 'near' ? 'warn' : 'ok' };
}
