// Trajectory replay views: top-down canvas (north up, east right) and a three.js 3D scene, both
// with the world's obstacles and the UAV marker at the replay time.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { ned_to_three } from '../frames';
import type { Vec3, World } from '../types';
import { webgl_available } from './webgl';

export interface Track {
  t_s: number[];
  n: number[];
  e: number[];
  d: number[];
}

/** Bounds (north/east, m) covering the track and the obstacles, with a margin, square. */
export function plan_bounds(track: Track, world: World | null | undefined): { n0: number; n1: number; e0: number; e1: number } {
  let n0 = Infinity, n1 = -Infinity, e0 = Infinity, e1 = -Infinity;
  const add = (n: number, e: number) => {
    if (!Number.isFinite(n) || !Number.isFinite(e)) return;
    n0 = Math.min(n0, n); n1 = Math.max(n1, n); e0 = Math.min(e0, e); e1 = Math.max(e1, e);
  };
  track.n.forEach((n, i) => add(n, track.e[i]));
  for (const o of world?.obstacles ?? []) {
    const hs = o.kind === 'cylinder' ? [o.radius_m ?? 0.5, o.radius_m ?? 0.5] : [(o.size_m?.[0] ?? 1) / 2, (o.size_m?.[1] ?? 1) / 2];
    add(o.center_ned_m[0] - hs[0], o.center_ned_m[1] - hs[1]);
    add(o.center_ned_m[0] + hs[0], o.center_ned_m[1] + hs[1]);
  }
  if (!Number.isFinite(n0)) { n0 = -5; n1 = 5; e0 = -5; e1 = 5; }
  const span = Math.max(n1 - n0, e1 - e0, 4) * 1.15;
  const cn = (n0 + n1) / 2, ce = (e0 + e1) / 2;
  return { n0: cn - span / 2, n1: cn + span / 2, e0: ce - span / 2, e1: ce + span / 2 };
}

export class TopDownView {
  readonly canvas: HTMLCanvasElement;
  private b = { n0: -5, n1: 5, e0: -5, e1: 5 };

  constructor(private track: Track, private world: World | null | undefined, size = 460) {
    this.canvas = document.createElement('canvas');
    this.canvas.className = 'topdown';
    this.canvas.width = size;
    this.canvas.height = size;
    this.canvas.dataset.testid = 'topdown';
    this.b = plan_bounds(track, world);
  }

  private px(n: number, e: number): [number, number] {
    const W = this.canvas.width, H = this.canvas.height;
    return [((e - this.b.e0) / (this.b.e1 - this.b.e0)) * W, H - ((n - this.b.n0) / (this.b.n1 - this.b.n0)) * H];
  }

  draw(i: number): void {
    const ctx = this.canvas.getContext('2d');
    if (!ctx) return;
    const W = this.canvas.width, H = this.canvas.height;
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, W, H);
    // 1 m grid
    ctx.strokeStyle = '#e0e0e0';
    ctx.lineWidth = 1;
    for (let e = Math.ceil(this.b.e0); e <= this.b.e1; e++) { const [x] = this.px(0, e); ctx.beginPath(); ctx.moveTo(x, 0); ctx.lineTo(x, H); ctx.stroke(); }
    for (let n = Math.ceil(this.b.n0); n <= this.b.n1; n++) { const [, y] = this.px(n, 0); ctx.beginPath(); ctx.moveTo(0, y); ctx.lineTo(W, y); ctx.stroke(); }
    // obstacles
    ctx.fillStyle = '#8d6e63';
    ctx.strokeStyle = '#3e2723';
    ctx.lineWidth = 2;
    for (const o of this.world?.obstacles ?? []) {
      const [cn, ce] = o.center_ned_m;
      if (o.kind === 'cylinder') {
        const [x, y] = this.px(cn, ce);
        const r = ((o.radius_m ?? 0.5) / (this.b.e1 - this.b.e0)) * W;
        ctx.beginPath(); ctx.arc(x, y, r, 0, Math.PI * 2); ctx.fill(); ctx.stroke();
      } else {
        const s = o.size_m ?? [1, 1, 1];
        const [x0, y0] = this.px(cn + s[0] / 2, ce - s[1] / 2);
        const [x1, y1] = this.px(cn - s[0] / 2, ce + s[1] / 2);
        ctx.fillRect(x0, y0, x1 - x0, y1 - y0); ctx.strokeRect(x0, y0, x1 - x0, y1 - y0);
      }
    }
    // track: flown part dark, the rest light
    const seg = (from: number, to: number, color: string) => {
      ctx.strokeStyle = color; ctx.lineWidth = 3; ctx.beginPath();
      let started = false;
      for (let k = from; k <= to && k < this.track.n.length; k++) {
        const n = this.track.n[k], e = this.track.e[k];
        if (!Number.isFinite(n) || !Number.isFinite(e)) { started = false; continue; }
        const [x, y] = this.px(n, e);
        if (started) ctx.lineTo(x, y); else { ctx.moveTo(x, y); started = true; }
      }
      ctx.stroke();
    };
    seg(0, this.track.n.length - 1, '#90caf9');
    seg(0, i, '#0b4f9c');
    const n = this.track.n[i], e = this.track.e[i];
    if (Number.isFinite(n) && Number.isFinite(e)) {
      const [x, y] = this.px(n, e);
      ctx.fillStyle = '#c62828'; ctx.beginPath(); ctx.arc(x, y, 8, 0, Math.PI * 2); ctx.fill();
    }
    ctx.fillStyle = '#111'; ctx.font = 'bold 14px sans-serif';
    ctx.fillText('N ↑', W - 36, 18);
    ctx.fillText(`${(this.b.e1 - this.b.e0).toFixed(0)} m across`, 8, H - 8);
  }
}

export class Trajectory3D {
  private renderer: THREE.WebGLRenderer | null = null;
  private scene = new THREE.Scene();
  private camera = new THREE.PerspectiveCamera(45, 1, 0.1, 500);
  private marker = new THREE.Mesh(new THREE.SphereGeometry(0.25, 16, 12), new THREE.MeshLambertMaterial({ color: 0xc62828 }));
  private controls: OrbitControls | null = null;
  private pts: (Vec3 | null)[] = [];

  constructor(private container: HTMLElement, track: Track, world: World | null | undefined) {
    if (!webgl_available()) {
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
    const b = plan_bounds(track, world);
    const span = b.n1 - b.n0;
    const centre = ned_to_three([(b.n0 + b.n1) / 2, (b.e0 + b.e1) / 2, 0]);
    const grid = new THREE.GridHelper(span, Math.max(4, Math.round(span)), 0x888888, 0xcccccc);
    grid.position.set(centre[0], 0, centre[2]);
    this.scene.add(grid);
    const mat = new THREE.MeshLambertMaterial({ color: 0x8d6e63 });
    for (const o of world?.obstacles ?? []) {
      const c = ned_to_three(o.center_ned_m);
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
    this.pts = track.n.map((n, i) => (Number.isFinite(n) && Number.isFinite(track.e[i]) && Number.isFinite(track.d[i]) ? ned_to_three([n, track.e[i], track.d[i]]) : null));
    const valid = this.pts.filter((p): p is Vec3 => p !== null).map((p) => new THREE.Vector3(...p));
    if (valid.length > 1) this.scene.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(valid), new THREE.LineBasicMaterial({ color: 0x0b4f9c })));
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
    const w = this.container.clientWidth || 460, h = this.container.clientHeight || 300;
    this.renderer.setSize(w, h, true);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  set_index(i: number): void {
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
