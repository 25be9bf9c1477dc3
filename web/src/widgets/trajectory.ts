// Trajectory replay views: top-down canvas (north up, east right) and a three.js 3D scene, both
// with the world's obstacles and the UAV marker at the replay time.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { nedToThree } from '../frames';
import type { Track } from '../review_data';
import type { Vec3, World } from '../types';
import { webglAvailable } from './webgl';

export type { Track };

/** Widest geofence (m) the plan view zooms out to show. */
export const MAX_DRAWN_FENCE_M = 100;

/** Bounds (north/east, m) covering the track and the obstacles, with a margin, square. */
export function planBounds(
  track: Track,
  world: World | null | undefined,
): { n0: number; n1: number; e0: number; e1: number } {
  let n0 = Infinity,
    n1 = -Infinity,
    e0 = Infinity,
    e1 = -Infinity;
  const add = (n: number, e: number) => {
    if (!Number.isFinite(n) || !Number.isFinite(e)) return;
    n0 = Math.min(n0, n);
    n1 = Math.max(n1, n);
    e0 = Math.min(e0, e);
    e1 = Math.max(e1, e);
  };
  track.n.forEach((n, i) => add(n, track.e[i]));
  for (const o of world?.obstacles ?? []) {
    const hs =
      o.kind === 'cylinder'
        ? [o.radius_m ?? 0.5, o.radius_m ?? 0.5]
        : [(o.size_m?.[0] ?? 1) / 2, (o.size_m?.[1] ?? 1) / 2];
    add(o.center_ned_m[0] - hs[0], o.center_ned_m[1] - hs[1]);
    add(o.center_ned_m[0] + hs[0], o.center_ned_m[1] + hs[1]);
  }
  for (const g of world?.gates ?? []) {
    const [dn, de] = gateHalfSpan(g.heading_deg, g.width_m);
    add(g.center_ned_m[0] - dn, g.center_ned_m[1] - de);
    add(g.center_ned_m[0] + dn, g.center_ned_m[1] + de);
  }
  for (const o of world?.objects ?? []) add(o.pos_ned_m[0], o.pos_ned_m[1]);
  // a geofence of room size is part of the picture; a large default one (±100 m) is not
  const bmin = world?.bounds_ned_m?.min,
    bmax = world?.bounds_ned_m?.max;
  if (bmin && bmax && Math.max(bmax[0] - bmin[0], bmax[1] - bmin[1]) <= MAX_DRAWN_FENCE_M) {
    add(bmin[0], bmin[1]);
    add(bmax[0], bmax[1]);
  }
  if (!Number.isFinite(n0)) {
    n0 = -5;
    n1 = 5;
    e0 = -5;
    e1 = 5;
  }
  const span = Math.max(n1 - n0, e1 - e0, 4) * 1.15;
  const cn = (n0 + n1) / 2,
    ce = (e0 + e1) / 2;
  return { n0: cn - span / 2, n1: cn + span / 2, e0: ce - span / 2, e1: ce + span / 2 };
}

/** North and east offsets from a gate's centre to one end of its opening (across the heading). */
export function gateHalfSpan(headingDeg: number, widthM: number): [number, number] {
  const h = ((Number.isFinite(headingDeg) ? headingDeg : 0) * Math.PI) / 180;
  const w = (Number.isFinite(widthM) ? widthM : 2) / 2;
  return [-Math.sin(h) * w, Math.cos(h) * w];
}

/** Draws the world's obstacles, geofence, gates and objects; `px` maps north/east metres to the
 * canvas, `pxPerM` is its scale. Shared by the review's plan view and the live map. */
export function drawWorld(
  ctx: CanvasRenderingContext2D,
  px: (n: number, e: number) => [number, number],
  pxPerM: number,
  world: World | null | undefined,
): void {
  // obstacles
  ctx.fillStyle = '#8d6e63';
  ctx.strokeStyle = '#3e2723';
  ctx.lineWidth = 2;
  for (const o of world?.obstacles ?? []) {
    const [cn, ce] = o.center_ned_m;
    if (o.kind === 'cylinder') {
      const [x, y] = px(cn, ce);
      const r = (o.radius_m ?? 0.5) * pxPerM;
      ctx.beginPath();
      ctx.arc(x, y, r, 0, Math.PI * 2);
      ctx.fill();
      ctx.stroke();
    } else {
      const s = o.size_m ?? [1, 1, 1];
      const [x0, y0] = px(cn + s[0] / 2, ce - s[1] / 2);
      const [x1, y1] = px(cn - s[0] / 2, ce + s[1] / 2);
      ctx.fillRect(x0, y0, x1 - x0, y1 - y0);
      ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
    }
  }
  // geofence
  const bmin = world?.bounds_ned_m?.min,
    bmax = world?.bounds_ned_m?.max;
  if (bmin && bmax) {
    const [x0, y0] = px(bmax[0], bmin[1]);
    const [x1, y1] = px(bmin[0], bmax[1]);
    ctx.strokeStyle = '#b71c1c';
    ctx.lineWidth = 2;
    ctx.setLineDash([8, 6]);
    ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
    ctx.setLineDash([]);
  }
  // gates: the opening as a thick green bar; objects: orange squares
  for (const g of world?.gates ?? []) {
    const [dn, de] = gateHalfSpan(g.heading_deg, g.width_m);
    const [xa, ya] = px(g.center_ned_m[0] - dn, g.center_ned_m[1] - de);
    const [xb, yb] = px(g.center_ned_m[0] + dn, g.center_ned_m[1] + de);
    ctx.strokeStyle = '#1b6e20';
    ctx.lineWidth = 6;
    ctx.beginPath();
    ctx.moveTo(xa, ya);
    ctx.lineTo(xb, yb);
    ctx.stroke();
  }
  for (const o of world?.objects ?? []) {
    const [x, y] = px(o.pos_ned_m[0], o.pos_ned_m[1]);
    ctx.fillStyle = '#ef6c00';
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 2;
    ctx.fillRect(x - 6, y - 6, 12, 12);
    ctx.strokeRect(x - 6, y - 6, 12, 12);
  }
}

export class TopDownView {
  readonly canvas: HTMLCanvasElement;
  private b = { n0: -5, n1: 5, e0: -5, e1: 5 };

  constructor(
    private track: Track,
    private world: World | null | undefined,
    size = 460,
  ) {
    this.canvas = document.createElement('canvas');
    this.canvas.className = 'topdown';
    this.canvas.width = size;
    this.canvas.height = size;
    this.canvas.dataset.testid = 'topdown';
    this.b = planBounds(track, world);
  }

  private px(n: number, e: number): [number, number] {
    const W = this.canvas.width,
      H = this.canvas.height;
    return [
      ((e - this.b.e0) / (this.b.e1 - this.b.e0)) * W,
      H - ((n - this.b.n0) / (this.b.n1 - this.b.n0)) * H,
    ];
  }

  draw(i: number): void {
    const ctx = this.canvas.getContext('2d');
    if (!ctx) return;
    const W = this.canvas.width,
      H = this.canvas.height;
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, W, H);
    // 1 m grid
    ctx.strokeStyle = '#e0e0e0';
    ctx.lineWidth = 1;
    for (let e = Math.ceil(this.b.e0); e <= this.b.e1; e++) {
      const [x] = this.px(0, e);
      ctx.beginPath();
      ctx.moveTo(x, 0);
      ctx.lineTo(x, H);
      ctx.stroke();
    }
    for (let n = Math.ceil(this.b.n0); n <= this.b.n1; n++) {
      const [, y] = this.px(n, 0);
      ctx.beginPath();
      ctx.moveTo(0, y);
      ctx.lineTo(W, y);
      ctx.stroke();
    }
    drawWorld(ctx, (n, e) => this.px(n, e), W / (this.b.e1 - this.b.e0), this.world);
    // track: flown part dark, the rest light
    const seg = (from: number, to: number, color: string) => {
      ctx.strokeStyle = color;
      ctx.lineWidth = 3;
      ctx.beginPath();
      let started = false;
      for (let k = from; k <= to && k < this.track.n.length; k++) {
        const n = this.track.n[k],
          e = this.track.e[k];
        if (!Number.isFinite(n) || !Number.isFinite(e)) {
          started = false;
          continue;
        }
        const [x, y] = this.px(n, e);
        if (started) ctx.lineTo(x, y);
        else {
          ctx.moveTo(x, y);
          started = true;
        }
      }
      ctx.stroke();
    };
    seg(0, this.track.n.length - 1, '#90caf9');
    seg(0, i, '#0b4f9c');
    const n = this.track.n[i],
      e = this.track.e[i];
    if (Number.isFinite(n) && Number.isFinite(e)) {
      const [x, y] = this.px(n, e);
      // a ring, so the track under the UAV stays visible
      ctx.strokeStyle = '#c62828';
      ctx.lineWidth = 3;
      ctx.beginPath();
      ctx.arc(x, y, 8, 0, Math.PI * 2);
      ctx.stroke();
    }
    ctx.fillStyle = '#111';
    ctx.font = 'bold 14px sans-serif';
    ctx.fillText('N ↑', W - 36, 18);
    ctx.fillText(`${(this.b.e1 - this.b.e0).toFixed(0)} m across`, 8, H - 8);
  }
}

export class Trajectory3D {
  private renderer: THREE.WebGLRenderer | null = null;
  private scene = new THREE.Scene();
  private camera = new THREE.PerspectiveCamera(45, 1, 0.1, 500);
  private marker = new THREE.Mesh(
    new THREE.SphereGeometry(0.25, 16, 12),
    new THREE.MeshLambertMaterial({ color: 0xc62828 }),
  );
  private controls: OrbitControls | null = null;
  private pts: (Vec3 | null)[] = [];

  constructor(
    private container: HTMLElement,
    track: Track,
    world: World | null | undefined,
  ) {
    if (!webglAvailable()) {
      container.textContent = '3D view unavailable (no WebGL in this browser)';
      return;
    }
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    container.append(this.renderer.domElement);
    this.scene.background = new THREE.Color(0xe9edf2);
    this.scene.add(new THREE.AmbientLight(0xffffff, 1.3));
    const sun = new THREE.DirectionalLight(0xffffff, 2);
    sun.position.set(5, 10, 4);
    this.scene.add(sun);
    const b = planBounds(track, world);
    const span = b.n1 - b.n0;
    const centre = nedToThree([(b.n0 + b.n1) / 2, (b.e0 + b.e1) / 2, 0]);
    const grid = new THREE.GridHelper(span, Math.max(4, Math.round(span)), 0x888888, 0xcccccc);
    grid.position.set(centre[0], 0, centre[2]);
    this.scene.add(grid);
    const mat = new THREE.MeshLambertMaterial({ color: 0x8d6e63 });
    for (const o of world?.obstacles ?? []) {
      const c = nedToThree(o.center_ned_m);
      let mesh: THREE.Mesh;
      if (o.kind === 'cylinder') {
        const h = o.height_m ?? 2;
        mesh = new THREE.Mesh(new THREE.CylinderGeometry(o.radius_m ?? 0.5, o.radius_m ?? 0.5, h, 24), mat);
      } else {
        const s = o.size_m ?? [1, 1, 1];
        mesh = new THREE.Mesh(new THREE.BoxGeometry(s[1], s[2], s[0]), mat); // east, up, north extents
      }
      mesh.position.set(c[0], c[1], c[2]);
      this.scene.add(mesh);
    }
    const gateMat = new THREE.MeshLambertMaterial({ color: 0x1b6e20 });
    for (const g of world?.gates ?? []) {
      // the opening's frame: two posts and a top and bottom bar, across the heading
      const frame = new THREE.Group();
      const w = g.width_m,
        h = g.height_m,
        bar = 0.08;
      const part = (sx: number, sy: number, x: number, y: number) => {
        const m = new THREE.Mesh(new THREE.BoxGeometry(sx, sy, bar), gateMat);
        m.position.set(x, y, 0);
        frame.add(m);
      };
      part(bar, h, -w / 2, 0);
      part(bar, h, w / 2, 0);
      part(w, bar, 0, h / 2);
      part(w, bar, 0, -h / 2);
      const c = nedToThree(g.center_ned_m);
      frame.position.set(c[0], c[1], c[2]);
      // three: x east, z south; the frame's plane faces the gate heading (clockwise from north)
      frame.rotation.y = -(g.heading_deg * Math.PI) / 180;
      this.scene.add(frame);
    }
    const objMat = new THREE.MeshLambertMaterial({ color: 0xef6c00 });
    for (const o of world?.objects ?? []) {
      const h = o.height_m ?? 0.2;
      const m = new THREE.Mesh(new THREE.BoxGeometry(0.3, h, 0.3), objMat);
      const c = nedToThree(o.pos_ned_m);
      m.position.set(c[0], c[1] - h / 2, c[2]);
      this.scene.add(m);
    }
    this.pts = track.n.map((n, i) =>
      Number.isFinite(n) && Number.isFinite(track.e[i]) && Number.isFinite(track.d[i])
        ? nedToThree([n, track.e[i], track.d[i]])
        : null,
    );
    const valid = this.pts.filter((p): p is Vec3 => p !== null).map((p) => new THREE.Vector3(...p));
    if (valid.length > 1)
      this.scene.add(
        new THREE.Line(
          new THREE.BufferGeometry().setFromPoints(valid),
          new THREE.LineBasicMaterial({ color: 0x0b4f9c }),
        ),
      );
    this.scene.add(this.marker);
    this.camera.position.set(centre[0] + span * 0.6, span * 0.7, centre[2] + span * 0.9);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(centre[0], 0.5, centre[2]);
    this.controls.update();
    this.controls.addEventListener('change', () => this.render());
    this.resize();
  }

  resize(): void {
    if (!this.renderer) return;
    const w = this.container.clientWidth || 460,
      h = this.container.clientHeight || 300;
    this.renderer.setSize(w, h, true);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  setIndex(i: number): void {
    const p = this.pts[i];
    if (p) this.marker.position.set(p[0], p[1], p[2]);
    this.render();
  }

  private render(): void {
    this.renderer?.render(this.scene, this.camera);
  }

  dispose(): void {
    this.controls?.dispose();
    this.renderer?.dispose();
    this.renderer?.domElement.remove();
  }
}
