// A 3D right hand in three.js: a rounded palm with the glove's sensor module on its back, a thumb
// and four fingers of three rounded segments each, bending with their flexion (hand_pose.ts), the
// whole oriented by hand.q_rel (frame conversion in frames.ts: fingertips along -z, thumb on -x,
// back of the hand +y). A translucent ghost of the hand, open and level, stays at the reference
// pose, so the operator sees how far the hand is from neutral.
import * as THREE from 'three';
import { fluQuatToThree } from '../frames';
import { angleFromReferenceDeg, fingerBend, FINGER_ORDER } from '../hand_pose';
import type { FingerSnapshot, QuatArr } from '../types';
import { webglAvailable } from './webgl';

interface FingerSpec {
  /** knuckle position on the palm */
  x: number;
  y: number;
  z: number;
  /** segment lengths, knuckle to tip, and the base radius */
  seg: [number, number, number];
  r: number;
  /** root orientation (rad): spread about y, and for the thumb its roll and drop */
  yaw: number;
  roll?: number;
  pitch?: number;
}

// A right hand with the back up: the thumb on the left (-x), the little finger on the right.
const SPECS: Record<string, FingerSpec> = {
  thumb: { x: -0.33, y: -0.06, z: 0.06, seg: [0.3, 0.23, 0.2], r: 0.098, yaw: 0.62, roll: 0.9, pitch: -0.3 },
  index: { x: -0.27, y: 0, z: -0.43, seg: [0.38, 0.25, 0.21], r: 0.084, yaw: 0.07 },
  middle: { x: -0.09, y: 0, z: -0.47, seg: [0.42, 0.28, 0.22], r: 0.087, yaw: 0 },
  ring: { x: 0.1, y: 0, z: -0.45, seg: [0.39, 0.26, 0.21], r: 0.082, yaw: -0.06 },
  little: { x: 0.28, y: -0.01, z: -0.39, seg: [0.3, 0.2, 0.17], r: 0.071, yaw: -0.15 },
};
const TAPER = [1, 0.9, 0.82];
const SKIN = 0xd9a066;
const ABSENT = 0xa8a8a8;
const GHOST = 0x2f6fd0;

interface HandModel {
  root: THREE.Group;
  joints: Map<string, THREE.Group[]>;
  fingerMaterials: Map<string, THREE.MeshLambertMaterial>;
}

export class Hand3D {
  private renderer: THREE.WebGLRenderer | null = null;
  private scene = new THREE.Scene();
  private camera = new THREE.PerspectiveCamera(38, 1, 0.1, 50);
  private hand: HandModel | null = null;
  private ghost: HandModel | null = null;
  private q = new THREE.Quaternion();
  private width = 0;
  private height = 0;
  private label: HTMLElement | null = null;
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
    // how far from the reference pose, in words over the view
    this.label = document.createElement('span');
    this.label.className = 'hand3d-label';
    this.label.dataset.testid = 'hand-from-reference';
    container.append(this.label);
    this.scene.background = new THREE.Color(0xe9edf2);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a7a66, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 2.0);
    sun.position.set(1.2, 3, 2);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(4, 16, 0x888888, 0xbbbbbb);
    grid.position.y = -0.75;
    this.scene.add(grid);
    // camera behind and above the wrist, a little on the thumb's side (the curl of the fingers
    // shows), looking toward the fingertips (-z)
    this.camera.position.set(-1.05, 1.45, 2.15);
    this.camera.lookAt(0, -0.1, -0.35);
    this.ghost = buildHand(true);
    this.hand = buildHand(false);
    this.scene.add(this.ghost.root, this.hand.root);
    this.resize();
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
    if (!this.renderer || !this.hand) return;
    const t = fluQuatToThree(qRel);
    this.q.set(t.x, t.y, t.z, t.w);
    this.hand.root.quaternion.copy(this.q);
    for (const name of FINGER_ORDER) {
      const bend = fingerBend(name, fingers?.[name]);
      this.hand.joints.get(name)?.forEach((j, i) => {
        // flexion curls the finger toward the palm (-y): a negative rotation about +x
        j.rotation.x = -bend.joints[i];
      });
      this.hand.fingerMaterials.get(name)?.color.setHex(bend.present ? SKIN : ABSENT);
    }
    if (this.label) {
      const a = angleFromReferenceDeg(qRel);
      const text = Number.isFinite(a) ? `${a.toFixed(0)}° from the reference (ghost)` : '';
      if (this.label.textContent !== text) this.label.textContent = text;
    }
    this.resize();
    this.renderer.render(this.scene, this.camera);
  }

  dispose(): void {
    this.renderer?.dispose();
    this.renderer?.domElement.remove();
    this.label?.remove();
  }
}

/** The hand (or its ghost: translucent, one colour, fingers straight, never moved). */
function buildHand(ghost: boolean): HandModel {
  const root = new THREE.Group();
  const mat = (color: number) =>
    ghost
      ? new THREE.MeshLambertMaterial({ color: GHOST, transparent: true, opacity: 0.2, depthWrite: false })
      : new THREE.MeshLambertMaterial({ color });
  const skin = mat(SKIN);
  const palm = new THREE.Mesh(palmGeometry(), skin);
  root.add(palm);
  if (!ghost) {
    // the glove's sensor module on the back of the hand, with an arrow to the fingertips
    const module = new THREE.Mesh(
      new THREE.BoxGeometry(0.36, 0.07, 0.32),
      new THREE.MeshLambertMaterial({ color: 0x0b4f9c }),
    );
    module.position.set(0.02, 0.12, 0.02);
    root.add(module);
    const arrow = new THREE.Mesh(
      new THREE.ConeGeometry(0.07, 0.2, 12),
      new THREE.MeshLambertMaterial({ color: 0xffffff }),
    );
    arrow.rotation.x = -Math.PI / 2;
    arrow.position.set(0.02, 0.17, -0.02);
    root.add(arrow);
  }
  if (!ghost) {
    // the wrist, leaving the palm toward +z (short: it is nearest to the camera)
    const wrist = new THREE.Mesh(new THREE.CylinderGeometry(0.17, 0.18, 0.22, 20), skin);
    wrist.rotation.x = Math.PI / 2;
    wrist.scale.set(1.45, 1, 0.5);
    wrist.position.set(0.0, -0.01, 0.52);
    root.add(wrist);
  }
  const joints = new Map<string, THREE.Group[]>();
  const fingerMaterials = new Map<string, THREE.MeshLambertMaterial>();
  for (const name of FINGER_ORDER) {
    const m = ghost ? skin : mat(SKIN);
    fingerMaterials.set(name, m);
    joints.set(name, buildFinger(root, SPECS[name], m));
  }
  return { root, joints, fingerMaterials };
}

/** Three rounded segments from the knuckle, each jointed to the previous at its end. */
function buildFinger(parent: THREE.Object3D, s: FingerSpec, material: THREE.Material): THREE.Group[] {
  const base = new THREE.Group();
  base.position.set(s.x, s.y, s.z);
  base.rotation.set(s.pitch ?? 0, s.yaw, s.roll ?? 0, 'YXZ');
  parent.add(base);
  const joints: THREE.Group[] = [];
  let attach: THREE.Object3D = base;
  s.seg.forEach((len, i) => {
    const joint = new THREE.Group();
    if (i > 0) joint.position.z = -s.seg[i - 1];
    const r = s.r * TAPER[i];
    const geom = new THREE.CapsuleGeometry(r, Math.max(0.01, len - r), 4, 12);
    geom.rotateX(Math.PI / 2);
    const seg = new THREE.Mesh(geom, material);
    seg.position.z = -len / 2;
    seg.scale.set(1, 0.82, 1); // fingers a little flatter than wide
    joint.add(seg);
    attach.add(joint);
    attach = joint;
    joints.push(joint);
  });
  return joints;
}

/** The palm: a rounded outline, wider at the knuckles than at the wrist, extruded in y. */
function palmGeometry(): THREE.BufferGeometry {
  // outline in (x, z) as the shape's (x, y); rotated below so that the extrusion runs along y
  const s = new THREE.Shape();
  s.moveTo(-0.3, 0.46);
  s.lineTo(0.3, 0.46);
  s.quadraticCurveTo(0.42, 0.12, 0.38, -0.36);
  s.quadraticCurveTo(0.02, -0.56, -0.36, -0.42);
  s.quadraticCurveTo(-0.44, 0.04, -0.3, 0.46);
  const depth = 0.1;
  const g = new THREE.ExtrudeGeometry(s, {
    depth,
    bevelEnabled: true,
    bevelThickness: 0.05,
    bevelSize: 0.045,
    bevelSegments: 3,
    curveSegments: 16,
  });
  // shape y -> world z, extrusion (shape z) -> world -y; centred on y = 0
  g.rotateX(Math.PI / 2);
  g.translate(0, depth / 2, 0);
  return g;
}
