// The live map (north up, east right): the world (in simulation), home (the local origin), the
// UAV with its heading and a 30 s fading trail, the commanded velocity as an arrow, and the
// distance to the geofence. The model is live_map_model.ts.
import { boundsLine, commandNed, mapView, Trail, type View } from '../live_map_model';
import type { StateSnapshot, World } from '../types';
import '../styles/live_map.css';
import { drawWorld } from './trajectory';

/** Arrow length per m/s of command, m on the map. */
const ARROW_M_PER_M_S = 1.5;

export class LiveMap {
  readonly root: HTMLElement;
  readonly canvas: HTMLCanvasElement;
  readonly caption: HTMLElement;
  private trail = new Trail();
  private world: World | null = null;
  private view: View = { n0: -15, n1: 15, e0: -15, e1: 15 };
  /** What the last draw showed, for tests and the page: the UAV (n, e) and the arrow's end. */
  last: { n: number; e: number; yawDeg: number; arrow: [number, number]; trail: number } | null = null;

  constructor(size = 300) {
    this.canvas = document.createElement('canvas');
    this.canvas.width = size;
    this.canvas.height = size;
    this.canvas.className = 'live-map';
    this.canvas.dataset.testid = 'live-map';
    this.caption = document.createElement('div');
    this.caption.className = 'live-map-caption';
    this.caption.dataset.testid = 'live-map-bounds';
    this.root = document.createElement('div');
    this.root.append(this.canvas, this.caption);
  }

  setWorld(world: World | null): void {
    this.world = world;
  }

  private px(n: number, e: number): [number, number] {
    const W = this.canvas.width,
      H = this.canvas.height,
      v = this.view;
    return [((e - v.e0) / (v.e1 - v.e0)) * W, H - ((n - v.n0) / (v.n1 - v.n0)) * H];
  }

  update(s: StateSnapshot): void {
    const u = s.uav;
    const pos = u?.pos_ned_m ?? [NaN, NaN, NaN];
    const n = pos[0] ?? NaN,
      e = pos[1] ?? NaN;
    if (u?.link_ok) this.trail.push(n, e, s.t_ms);
    const b = s.bounds;
    this.view = mapView(this.world, b ? { min: b.min_ned_m, max: b.max_ned_m } : null, n, e);
    const line = boundsLine(b);
    if (this.caption.textContent !== line.text) {
      this.caption.textContent = line.text;
      this.caption.title = line.text; // the narrow column may cut it short
    }
    const cls = `live-map-caption ${line.cls}`.trim();
    if (this.caption.className !== cls) this.caption.className = cls;
    this.draw(s, n, e);
  }

  private draw(s: StateSnapshot, n: number, e: number): void {
    const ctx = this.canvas.getContext('2d');
    if (!ctx) return;
    const W = this.canvas.width,
      H = this.canvas.height;
    const pxPerM = W / (this.view.e1 - this.view.e0);
    // marks and text keep their size whether the canvas shows at 128 or 300 CSS px
    const k = W / Math.max(1, this.canvas.clientWidth || W);
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, W, H);
    // grid every 5 m (every 1 m when zoomed in)
    const step = pxPerM > 20 ? 1 : 5;
    ctx.strokeStyle = '#e6e6e6';
    ctx.lineWidth = 1;
    for (let k = Math.ceil(this.view.e0 / step) * step; k <= this.view.e1; k += step) {
      const [x] = this.px(0, k);
      ctx.beginPath();
      ctx.moveTo(x, 0);
      ctx.lineTo(x, H);
      ctx.stroke();
    }
    for (let k = Math.ceil(this.view.n0 / step) * step; k <= this.view.n1; k += step) {
      const [, y] = this.px(k, 0);
      ctx.beginPath();
      ctx.moveTo(0, y);
      ctx.lineTo(W, y);
      ctx.stroke();
    }
    // the world in simulation; over MAVLink/ROS the geofence the snapshot names, if any
    const b = s.bounds;
    const world: World | null =
      this.world ?? (b ? { obstacles: [], bounds_ned_m: { min: b.min_ned_m, max: b.max_ned_m } } : null);
    drawWorld(ctx, (nn, ee) => this.px(nn, ee), pxPerM, world);
    // home: the local origin, with its axes
    const [hx, hy] = this.px(0, 0);
    ctx.strokeStyle = '#37474f';
    ctx.lineWidth = 1.5 * k;
    ctx.beginPath();
    ctx.arc(hx, hy, 5 * k, 0, Math.PI * 2);
    ctx.moveTo(hx, hy);
    ctx.lineTo(hx, hy - 12 * k);
    ctx.moveTo(hx, hy);
    ctx.lineTo(hx + 12 * k, hy);
    ctx.stroke();
    ctx.fillStyle = '#37474f';
    ctx.font = `${Math.round(10 * k)}px sans-serif`;
    ctx.fillText('H', hx - 3 * k, hy + 16 * k);
    // the trail, older parts fainter
    const pts = this.trail.points();
    ctx.lineWidth = 2 * k;
    for (let i = 1; i < pts.length; i++) {
      const a = this.px(pts[i - 1].n, pts[i - 1].e),
        c = this.px(pts[i].n, pts[i].e);
      ctx.strokeStyle = `rgba(11, 79, 156, ${(0.1 + 0.9 * this.trail.opacity(pts[i], s.t_ms)).toFixed(3)})`;
      ctx.beginPath();
      ctx.moveTo(a[0], a[1]);
      ctx.lineTo(c[0], c[1]);
      ctx.stroke();
    }
    // the GPS position from home, where the vehicle reports one: a hollow ring beside the local one
    const gp = s.uav?.global_position;
    const gpsAt = gp && gp.north_m !== null && gp.east_m !== null ? [gp.north_m, gp.east_m] : null;
    if (gpsAt) {
      const [gx, gy] = this.px(gpsAt[0], gpsAt[1]);
      ctx.strokeStyle = '#6a1b9a';
      ctx.lineWidth = 1.5 * k;
      ctx.beginPath();
      ctx.arc(gx, gy, 7 * k, 0, Math.PI * 2);
      ctx.stroke();
      ctx.fillStyle = '#6a1b9a';
      ctx.font = `${Math.round(9 * k)}px sans-serif`;
      ctx.fillText('GPS', gx + 8 * k, gy - 6 * k);
    }
    const yawDeg = s.uav?.yaw_deg ?? 0;
    let arrow: [number, number] = [0, 0];
    if (Number.isFinite(n) && Number.isFinite(e)) {
      const [x, y] = this.px(n, e);
      // the commanded velocity, in the world frame
      const c = s.command;
      const [vn, ve] = c?.motion_enabled ? commandNed(c.forward_m_s, c.right_m_s, yawDeg) : [0, 0];
      arrow = [n + vn * ARROW_M_PER_M_S, e + ve * ARROW_M_PER_M_S];
      if (Math.hypot(vn, ve) > 0.05) {
        const [ax, ay] = this.px(arrow[0], arrow[1]);
        ctx.strokeStyle = '#2e7d32';
        ctx.fillStyle = '#2e7d32';
        ctx.lineWidth = 2 * k;
        ctx.beginPath();
        ctx.moveTo(x, y);
        ctx.lineTo(ax, ay);
        ctx.stroke();
        const ang = Math.atan2(ay - y, ax - x);
        ctx.beginPath();
        ctx.moveTo(ax, ay);
        ctx.lineTo(ax - 7 * k * Math.cos(ang - 0.4), ay - 7 * k * Math.sin(ang - 0.4));
        ctx.lineTo(ax - 7 * k * Math.cos(ang + 0.4), ay - 7 * k * Math.sin(ang + 0.4));
        ctx.closePath();
        ctx.fill();
      }
      // the UAV: a triangle pointing along its heading (yaw 0 = north, clockwise)
      const h = (yawDeg * Math.PI) / 180;
      const tip = (len: number, off: number): [number, number] => [
        x + len * Math.sin(h + off),
        y - len * Math.cos(h + off),
      ];
      const outside = s.bounds?.state === 'outside';
      ctx.fillStyle = outside ? '#b71c1c' : '#c62828';
      ctx.strokeStyle = '#111';
      ctx.lineWidth = k;
      ctx.beginPath();
      const p0 = tip(9 * k, 0),
        p1 = tip(6 * k, 2.5),
        p2 = tip(6 * k, -2.5);
      ctx.moveTo(p0[0], p0[1]);
      ctx.lineTo(p1[0], p1[1]);
      ctx.lineTo(p2[0], p2[1]);
      ctx.closePath();
      ctx.fill();
      ctx.stroke();
    }
    ctx.fillStyle = '#111';
    ctx.font = `bold ${Math.round(10 * k)}px sans-serif`;
    ctx.fillText('N ↑', W - 22 * k, 12 * k);
    ctx.font = `${Math.round(9 * k)}px sans-serif`;
    ctx.fillText(`${(this.view.e1 - this.view.e0).toFixed(0)} m`, 4 * k, H - 4 * k);
    this.last = { n, e, yawDeg, arrow, trail: pts.length };
    this.canvas.dataset.uav = Number.isFinite(n) ? `${n.toFixed(2)},${e.toFixed(2)}` : '';
    this.canvas.dataset.trail = String(pts.length);
    this.canvas.dataset.world = this.world?.name ?? '';
    this.canvas.dataset.gps = gpsAt ? `${gpsAt[0].toFixed(2)},${gpsAt[1].toFixed(2)}` : '';
  }
}
