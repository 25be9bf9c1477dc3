// A 3D hand in three.js: a palm box and finger segments bending with flex, oriented by hand.q_rel
// (frame conversion in frames.ts: fingertips along -z, thumb on -x, back of the hand +y).
import * as THREE from 'three';
import { fluQuatToThree } from '../frames';
import type { FingerSnapshot, QuatArr } from '../types';
import { webglAvailable } from './webgl';

const FINGERS: { name: string; x: number; len: number; base_z: number }[] = [
  { name: 'index', x: -0.27, len: 0.38, base_z: -0.5 },
  { name: 'middle', x: -0.09, len: 0.42, base_z: -0.52 },
  { name: 'ring', x: 0.09, len: 0.39, base_z: -0.5 },
  { name: 'little', x: 0.26, len: 0.3, base_z: -0.46 },
];
const SEGMENT_SHARE = [0.45, 0.33, 0.22]; // of the finger length, proximal to distal
const FLEX_SHARE = [0.4, 0.35, 0.25]; // of flex_deg, per joint

interface FingerModel {
  joints: THREE.Group[];
  materials: THREE.MeshLambertMaterial[];
}

export class Hand3D {
  private renderer: THREE.WebGLRenderer | null = null;
  private scene = new THREE.Scene();
  private camera = new THREE.PerspectiveCamera(40, 1, 0.1, 50);
  private hand = new THREE.Group();
  private fingers = new Map<string, FingerModel>();
  private q = new THREE.Quaternion();
  private width = 0;
  private height = 0;
  readonly ok: boolean;

  constructor(private container: HTMLElement) {
    this.ok = webglAvailable();
    if (!this.ok) {
      container.textContent = '3D view unavailable (no WebGL in this browser)';
      return;
    }
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    container.append(this.renderer.domElement);
    this.scene.background = new THREE.Color(0xe9edf2);
    this.scene.add(new THREE.AmbientLight(0xffffff, 1.4));
    const sun = new THREE.DirectionalLight(0xffffff, 2.2);
    sun.position.set(1.5, 3, 2);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(4, 16, 0x888888, 0xbbbbbb);
    grid.position.y = -0.6;
    this.scene.add(grid);
    // camera behind and above the wrist, looking toward the fingertips (-z)
    this.camera.position.set(0.9, 1.1, 1.9);
    this.camera.lookAt(0, 0, -0.2);
    this.buildHand();
    this.scene.add(this.hand);
    this.resize();
  }

  private buildHand(): void {
    const skin = new THREE.MeshLambertMaterial({ color: 0xd9a066 });
    const back = new THREE.MeshLambertMaterial({ color: 0x0b4f9c });
    const palm = new THREE.Mesh(new THREE.BoxGeometry(0.78, 0.16, 1.0), [skin, skin, back, skin, skin, skin]);
    this.hand.add(palm);
    // an arrow on the back of the hand pointing to the fingertips, to read the heading
    const mark = new THREE.Mesh(
      new THREE.ConeGeometry(0.08, 0.25, 12),
      new THREE.MeshLambertMaterial({ color: 0xffffff }),
    );
    mark.rotation.x = -Math.PI / 2;
    mark.position.set(0, 0.09, -0.15);
    this.hand.add(mark);
    for (const f of FINGERS) this.fingers.set(f.name, this.buildFinger(f.x, f.base_z, f.len, 0.075));
    // thumb: on the -x side, pointing forward-left
    const thumbRoot = new THREE.Group();
    thumbRoot.position.set(-0.42, -0.02, -0.05);
    thumbRoot.rotation.y = 0.7;
    this.hand.add(thumbRoot);
    this.fingers.set('thumb', this.buildFinger(0, 0, 0.36, 0.085, thumbRoot));
  }

  private buildFinger(
    x: number,
    z: number,
    len: number,
    r: number,
    parent: THREE.Object3D = this.hand,
  ): FingerModel {
    const joints: THREE.Group[] = [];
    const materials: THREE.MeshLambertMaterial[] = [];
    let attach: THREE.Object3D = parent;
    SEGMENT_SHARE.forEach((share, i) => {
      const joint = new THREE.Group();
      if (i === 0) joint.position.set(x, 0, z);
      else joint.position.set(0, 0, -len * SEGMENT_SHARE[i - 1]);
      const segLen = len * share;
      const mat = new THREE.MeshLambertMaterial({ color: 0xd9a066 });
      const seg = new THREE.Mesh(new THREE.BoxGeometry(r * 2, r * 1.6, segLen * 0.94), mat);
      seg.position.z = -segLen / 2;
      joint.add(seg);
      attach.add(joint);
      attach = joint;
      joints.push(joint);
      materials.push(mat);
    });
    return { joints, materials };
  }

  resize(): void {
    if (!this.renderer) return;
    const w = this.container.clientWidth || 380;
    const h = this.container.clientHeight || 250;
    if (w === this.width && h === this.height) return;
    this.width = w;
    this.height = h;
    this.renderer.setSize(w, h, true);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  /** Orients the hand by q_rel (console scalar-first, reference frame) and bends the fingers. */
  update(qRel: QuatArr, fingers: Record<string, FingerSnapshot> | undefined): void {
    if (!this.renderer) return;
    const t = fluQuatToThree(qRel);
    this.q.set(t.x, t.y, t.z, t.w);
    this.hand.quaternion.copy(this.q);
    for (const [name, model] of this.fingers) {
      const f = fingers?.[name];
      const present = !!f?.present;
      const flex = present && Number.isFinite(f.flex_deg) ? Math.max(-20, Math.min(110, f.flex_deg)) : 0;
      model.joints.forEach((j, i) => {
        // flexion curls the finger toward the palm (-y): a negative rotation about +x
        j.rotation.x = (-(flex * FLEX_SHARE[i]) * Math.PI) / 180;
      });
      for (const m of model.materials) m.color.setHex(present ? 0xd9a066 : 0xaaaaaa);
    }
    this.resize();
    this.renderer.render(this.scene, this.camera);
  }

  dispose(): void {
    this.renderer?.dispose();
    this.renderer?.domElement.remove();
  }
}
