// The 3D scene of one run: the backbones as tubes through the library's node frames, the
// cross-shaped sheets and the cables through their holes (coloured by tension), the base
// plate and frame, the ground; the tip path (and for tracking runs the desired path and
// the workspace). Every placement is a rigid offset in a node frame of geometry.json.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { mergeGeometries } from 'three/addons/utils/BufferGeometryUtils.js';
import { tensionColor } from './colors.js';

const MODULE_COLORS = [0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd, 0x8c564b];
const TUBE_SEGMENTS_PER_NODE = 4;

// A cubic Hermite curve through node positions with the node frames' z axes as tangents
// (scaled by the arc length between nodes): it meets every node and its direction exactly.
class NodeCurve extends THREE.Curve {
  constructor(points, tangents, lengths) {
    super();
    this.points = points;      // THREE.Vector3[]
    this.tangents = tangents;  // unit THREE.Vector3[]
    this.lengths = lengths;    // arc length of each piece [m]
  }
  getPoint(u, target = new THREE.Vector3()) {
    const n = this.points.length - 1;
    if (n === 0) return target.copy(this.points[0]);
    const f = Math.min(Math.max(u, 0), 1) * n;
    const i = Math.min(Math.floor(f), n - 1);
    const v = f - i, h = this.lengths[i];
    const p0 = this.points[i], p1 = this.points[i + 1], m0 = this.tangents[i], m1 = this.tangents[i + 1];
    const v2 = v * v, v3 = v2 * v;
    const a = 2 * v3 - 3 * v2 + 1, b = (v3 - 2 * v2 + v) * h, c = -2 * v3 + 3 * v2, d = (v3 - v2) * h;
    return target.set(a * p0.x + b * m0.x + c * p1.x + d * m1.x,
                      a * p0.y + b * m0.y + c * p1.y + d * m1.y,
                      a * p0.z + b * m0.z + c * p1.z + d * m1.z);
  }
}

function crossGeometry(s) {
  const a = new THREE.BoxGeometry(2 * s.half_span, s.arm_width, s.thickness);
  const b = new THREE.BoxGeometry(s.arm_width, 2 * s.half_span, s.thickness);
  return mergeGeometries([a, b]);
}

// Rotation taking (x, y, z) to (arm_a, arm_b, arm_a x arm_b): the sheet's axes in its node frame.
function sheetBasis(s) {
  const a = new THREE.Vector3(...s.arm_a).normalize();
  const b = new THREE.Vector3(...s.arm_b).normalize();
  const c = new THREE.Vector3().crossVectors(a, b);
  return new THREE.Matrix4().makeBasis(a, b, c);
}

export class RobotScene {
  constructor(container) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xf7f7f4);
    container.appendChild(this.renderer.domElement);
    this.container = container;
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.001, 100);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = false;
    this.controls.addEventListener('change', () => { this.dirty = true; });
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x888877, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, -1.5, 2);
    this.scene.add(sun);
    this.robotGroup = new THREE.Group();
    this.scene.add(this.robotGroup);
    this.staticGroup = new THREE.Group();
    this.scene.add(this.staticGroup);
    this.dirty = true;
    this.layout = null;
    this._tmp = { m: new THREE.Matrix4(), q: new THREE.Quaternion(), p: new THREE.Vector3(), s: new THREE.Vector3(1, 1, 1) };
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  resize() {
    const w = Math.max(this.container.clientWidth, 50), h = Math.max(this.container.clientHeight, 50);
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  _clear(group) {
    for (const o of [...group.children]) {
      group.remove(o);
      o.traverse((c) => { if (c.geometry) c.geometry.dispose(); if (c.material) c.material.dispose(); });
    }
  }

  // Builds the robot's objects for a layout (geometry.json) and the run's fixed paths.
  setRun(layout, run) {
    const first = this.layout !== layout;
    this.layout = layout;
    this._clear(this.robotGroup);
    this._clear(this.staticGroup);
    const nodes = layout.nodes;
    // Backbones: consecutive nodes of one module.
    this.backbones = [];
    for (let i = 0; i < nodes.length; i++) {
      const k = nodes[i].module;
      let b = this.backbones.find((x) => x.module === k);
      if (!b) {
        b = { module: k, nodes: [], mesh: null,
              material: new THREE.MeshStandardMaterial({ color: MODULE_COLORS[(k - 1) % MODULE_COLORS.length], roughness: 0.5 }) };
        this.backbones.push(b);
      }
      b.nodes.push(i);
    }
    for (const b of this.backbones) {
      b.lengths = b.nodes.slice(1).map((n, j) => nodes[n].s - nodes[b.nodes[j]].s);
      b.points = b.nodes.map(() => new THREE.Vector3());
      b.tangents = b.nodes.map(() => new THREE.Vector3());
    }
    // Sheets: one instanced mesh per distinct size.
    this.sheetSets = [];
    const bySize = new Map();
    for (const s of layout.sheets) {
      const key = `${s.half_span}/${s.arm_width}/${s.thickness}`;
      if (!bySize.has(key)) bySize.set(key, []);
      bySize.get(key).push(s);
    }
    const sheetMaterial = new THREE.MeshStandardMaterial({ color: 0xd9d4c7, roughness: 0.8 });
    for (const list of bySize.values()) {
      const mesh = new THREE.InstancedMesh(crossGeometry(list[0]), sheetMaterial, list.length);
      mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      this.robotGroup.add(mesh);
      this.sheetSets.push({ mesh, sheets: list.map((s) => ({ node: s.node, basis: sheetBasis(s) })) });
    }
    this.sheetCount = layout.sheets.length;
    // The base plate.
    this.baseMesh = new THREE.Mesh(crossGeometry({ ...layout.base, thickness: 2 * layout.base.thickness }),
                                   new THREE.MeshStandardMaterial({ color: 0x555555, roughness: 0.7 }));
    this.baseBasis = sheetBasis(layout.base);
    this.baseNode = layout.base.node;
    this.robotGroup.add(this.baseMesh);
    // Cables: one cylinder per straight piece between two holes.
    this.cables = layout.cables.map((c) => ({ name: c.name, holes: c.holes.map((h) => ({ node: h.node, offset: new THREE.Vector3(...h.offset) })) }));
    const pieces = this.cables.reduce((n, c) => n + Math.max(c.holes.length - 1, 0), 0);
    const r = 0.12 * layout.backbone_radius + 2e-4;
    this.cableMesh = new THREE.InstancedMesh(new THREE.CylinderGeometry(r, r, 1, 6, 1, true),
                                             new THREE.MeshStandardMaterial({ color: 0xffffff, roughness: 0.6 }), Math.max(pieces, 1));
    this.cableMesh.count = pieces;
    this.cableMesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    this.cableMesh.frustumCulled = false;
    this.robotGroup.add(this.cableMesh);
    this.cablePieces = pieces;
    // The fixed things: ground, base frame, paths.
    const reach = layout.robot.modules.reduce((a, m) => a + m.length, 0);
    this.reach = reach;
    const grid = new THREE.GridHelper(2 * reach, 20, 0xaaaaaa, 0xdddddd);
    grid.rotation.x = Math.PI / 2;
    this.staticGroup.add(grid);
    this.staticGroup.add(new THREE.AxesHelper(0.35 * reach));
    const c = run.cols;
    this.staticGroup.add(this._line(c.tip_x, c.tip_y, c.tip_z, new THREE.LineBasicMaterial({ color: 0x222222, transparent: true, opacity: 0.55 })));
    if (run.meta.desired_path) {
      const [a, b, d] = run.meta.desired_path.map((n) => c[n]);
      const line = this._line(a, b, d, new THREE.LineDashedMaterial({ color: 0xd62728, dashSize: reach / 60, gapSize: reach / 90 }));
      line.computeLineDistances();
      this.staticGroup.add(line);
    }
    if (run.workspace) {
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(Float32Array.from(run.workspace), 3));
      this.staticGroup.add(new THREE.Points(g, new THREE.PointsMaterial({ color: 0x7f7f7f, size: reach / 150, transparent: true, opacity: 0.35 })));
    }
    this.fmax = 0;
    for (const col of Object.values(run.meta.tensions)) for (const v of c[col]) this.fmax = Math.max(this.fmax, v);
    if (first) this.resetCamera();
    this.dirty = true;
  }

  _line(x, y, z, material) {
    const n = x.length, p = new Float32Array(3 * n);
    for (let i = 0; i < n; i++) { p[3 * i] = x[i]; p[3 * i + 1] = y[i]; p[3 * i + 2] = z[i]; }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(p, 3));
    return new THREE.Line(g, material);
  }

  resetCamera() {
    const r = this.reach || 0.2;
    this.controls.target.set(0, 0, 0.5 * r);
    this.camera.position.set(1.05 * r, -1.45 * r, 1.0 * r);
    this.controls.update();
    this.dirty = true;
  }

  // Places everything at frame f of the run; returns the drawn tip [m] (float64).
  showFrame(run, f) {
    const { pos, quat, nodes } = run.frames;
    const P = (i) => new THREE.Vector3(pos[3 * (f * nodes + i)], pos[3 * (f * nodes + i) + 1], pos[3 * (f * nodes + i) + 2]);
    const Q = (i) => { const o = 4 * (f * nodes + i); return new THREE.Quaternion(quat[o], quat[o + 1], quat[o + 2], quat[o + 3]); };
    const frameMatrix = (i, out) => out.compose(P(i), Q(i), this._tmp.s);
    const ez = new THREE.Vector3();
    for (const b of this.backbones) {
      b.nodes.forEach((n, j) => {
        b.points[j].copy(P(n));
        b.tangents[j].copy(ez.set(0, 0, 1).applyQuaternion(Q(n)));
      });
      const curve = new NodeCurve(b.points, b.tangents, b.lengths);
      b.curve = curve;
      const geo = new THREE.TubeGeometry(curve, Math.max(1, (b.nodes.length - 1) * TUBE_SEGMENTS_PER_NODE), this.layout.backbone_radius, 10, false);
      if (b.mesh) { b.mesh.geometry.dispose(); b.mesh.geometry = geo; } else { b.mesh = new THREE.Mesh(geo, b.material); this.robotGroup.add(b.mesh); }
    }
    const m = new THREE.Matrix4();
    for (const set of this.sheetSets) {
      set.sheets.forEach((s, j) => { set.mesh.setMatrixAt(j, frameMatrix(s.node, m).multiply(s.basis)); });
      set.mesh.instanceMatrix.needsUpdate = true;
      set.mesh.computeBoundingSphere();
    }
    this.baseMesh.matrixAutoUpdate = false;
    this.baseMesh.matrix.copy(frameMatrix(this.baseNode, m).multiply(this.baseBasis));
    this.baseMesh.matrixWorldNeedsUpdate = true;
    // Cables: hole = node position + node rotation * offset.
    const sample = run.frameSamples[f];
    const yAxis = new THREE.Vector3(0, 1, 0), dir = new THREE.Vector3(), mid = new THREE.Vector3(), q = new THREE.Quaternion(), sc = new THREE.Vector3();
    const color = new THREE.Color();
    this.cableTensions = {};
    this.cableHoles = {};
    let piece = 0;
    for (const c of this.cables) {
      const col = run.meta.tensions[c.name];
      const F = col ? run.cols[col][sample] : 0;
      this.cableTensions[c.name] = F;
      tensionColor(this.fmax > 0 ? F / this.fmax : 0, color);
      const holes = c.holes.map((h) => P(h.node).add(h.offset.clone().applyQuaternion(Q(h.node))));
      this.cableHoles[c.name] = holes;
      for (let j = 0; j + 1 < holes.length; j++) {
        dir.subVectors(holes[j + 1], holes[j]);
        const len = dir.length();
        mid.addVectors(holes[j], holes[j + 1]).multiplyScalar(0.5);
        q.setFromUnitVectors(yAxis, len > 0 ? dir.divideScalar(len) : yAxis);
        this.cableMesh.setMatrixAt(piece, m.compose(mid, q, sc.set(1, Math.max(len, 1e-9), 1)));
        this.cableMesh.setColorAt(piece, color);
        piece++;
      }
    }
    this.cableMesh.instanceMatrix.needsUpdate = true;
    if (this.cableMesh.instanceColor) this.cableMesh.instanceColor.needsUpdate = true;
    this.dirty = true;
    const last = this.backbones[this.backbones.length - 1];
    return last.curve.getPoint(1);
  }

  render() {
    this.renderer.render(this.scene, this.camera);
    this.dirty = false;
  }
}
