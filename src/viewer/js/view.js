// One run's 3D view: the robot from the run's URDF, the case with its hole, the button, the
// gripper, the F/T sensor frame and the measured wrench, posed at one sample of the log.
//
// Frames: the scene's world W is z up (URDF, quatasc); three.js is y up, so everything sits
// in `world`, turned by -90 deg about x. Poses reported to scripts undo that turn.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import URDFLoader from 'urdf-loader/src/URDFLoader.js';

export const FORCE_SCALE = 0.004;  // [m/N]: 10 N is drawn 4 cm long
export const TORQUE_SCALE = 0.1;   // [m/(N m)]: 0.5 N m is drawn 5 cm long

function poseMatrix(pose) {
  const [w, x, y, z] = pose.q;
  return new THREE.Matrix4().compose(new THREE.Vector3(...pose.p), new THREE.Quaternion(x, y, z, w),
    new THREE.Vector3(1, 1, 1));
}

function setMatrix(object, matrix) {
  matrix.decompose(object.position, object.quaternion, object.scale);
}

// A cylinder of radius r from a to b (both in the parent's frame); null if they coincide.
function segment(a, b, r, material) {
  const d = new THREE.Vector3().subVectors(b, a);
  const length = d.length();
  if (length < 1e-6) return null;
  const mesh = new THREE.Mesh(new THREE.CylinderGeometry(r, r, length, 24), material);
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), d.normalize());
  return mesh;
}

// Links without a <visual> (quatasc's URDFs carry kinematics only) are drawn from the
// URDF's joints: a rod from the link's origin to each child joint and a drum along each
// moving joint's axis. Links with primitive visuals are drawn as urdf-loader builds them.
function drawBareLinks(robot) {
  const drawnFrom = {};
  const rod = new THREE.MeshLambertMaterial({ color: 0xc9ced6 });
  const drum = new THREE.MeshLambertMaterial({ color: 0x5f6873 });
  for (const link of Object.values(robot.links)) {
    drawnFrom[link.name] = link.children.some((c) => c.isURDFVisual) ? 'visual' : 'joints';
    if (drawnFrom[link.name] === 'visual') continue;
    for (const joint of link.children.filter((c) => c.isURDFJoint)) {
      const rodMesh = segment(new THREE.Vector3(), joint.position.clone(), 0.02, rod);
      if (rodMesh) link.add(rodMesh);
      if (joint.jointType === 'fixed') continue;
      const axis = joint.axis.clone().normalize();
      const drumMesh = segment(axis.clone().multiplyScalar(-0.03), axis.clone().multiplyScalar(0.03), 0.028, drum);
      joint.add(drumMesh);
    }
  }
  return drawnFrom;
}

function drawCase(c) {
  const group = new THREE.Group();
  // Front faces only (the extruded plate and the walls are closed solids): a double-sided
  // material would be one more shader program to compile before the first frame.
  const material = new THREE.MeshLambertMaterial({ color: 0xf2c200 });
  const [sx, sy, sz] = c.outer_size;
  const plate = new THREE.Shape();
  plate.moveTo(-sx / 2, -sy / 2).lineTo(sx / 2, -sy / 2).lineTo(sx / 2, sy / 2).lineTo(-sx / 2, sy / 2);
  plate.closePath();
  const hole = new THREE.Path();
  hole.absarc(c.hole_center[0], c.hole_center[1], c.hole_diameter / 2, 0, 2 * Math.PI, true);
  plate.holes.push(hole);
  const top = new THREE.Mesh(new THREE.ExtrudeGeometry(plate, { depth: c.top_thickness, bevelEnabled: false,
    curveSegments: 48 }), material);
  top.position.z = -c.top_thickness;  // the top face at z_C = 0
  group.add(top);
  const wall = c.wall_thickness, h = sz - c.top_thickness;
  const box = (size, center) => {
    const mesh = new THREE.Mesh(new THREE.BoxGeometry(...size), material);
    mesh.position.set(...center);
    group.add(mesh);
  };
  box([sx, wall, h], [0, -sy / 2 + wall / 2, -c.top_thickness - h / 2]);
  box([sx, wall, h], [0, sy / 2 - wall / 2, -c.top_thickness - h / 2]);
  box([wall, sy - 2 * wall, h], [-sx / 2 + wall / 2, 0, -c.top_thickness - h / 2]);
  box([wall, sy - 2 * wall, h], [sx / 2 - wall / 2, 0, -c.top_thickness - h / 2]);
  box([sx - 2 * wall, sy - 2 * wall, wall], [0, 0, -sz + wall / 2]);
  const f1 = new THREE.AxesHelper(0.03);
  f1.position.set(c.hole_center[0], c.hole_center[1], 0.0005);
  group.add(f1);
  return group;
}

// The button in its tip frame T: body from z = 0, the head above it.
function drawButton(b) {
  const group = new THREE.Group();
  const red = new THREE.MeshLambertMaterial({ color: 0xd01818 });
  const body = segment(new THREE.Vector3(0, 0, 0), new THREE.Vector3(0, 0, b.body_length), b.body_diameter / 2, red);
  const head = segment(new THREE.Vector3(0, 0, b.body_length),
    new THREE.Vector3(0, 0, b.body_length + b.head_length), b.head_diameter / 2, red);
  group.add(body, head);
  return group;
}

// The sensor (between flange and S), its frame S and the gripper parts (in G = S), in F.
function drawTool(g) {
  const group = new THREE.Group();
  const X_F_S = poseMatrix(g.X_F_S);
  const s = new THREE.Vector3().setFromMatrixPosition(X_F_S);
  const sensor = segment(new THREE.Vector3(), s, 0.036,
    new THREE.MeshLambertMaterial({ color: 0x30343a }));
  if (sensor) group.add(sensor);
  const atS = new THREE.Group();
  setMatrix(atS, X_F_S);
  const frame = new THREE.AxesHelper(0.06);  // the F/T sensor frame S
  atS.add(frame);
  // The parts as outlines, so that the grasp shows. Lines with vertex colours are drawn by
  // the shader program of the grid and the axes: a translucent solid would be one more
  // program (and pipeline) for software WebGL to compile before the first frame, the
  // costliest step of the page here (docs/replay.md#replay-speed).
  const material = new THREE.LineBasicMaterial({ vertexColors: true, toneMapped: false });
  const colour = new THREE.Color(0x3f6186);
  for (const part of g.parts) {
    const edges = new THREE.EdgesGeometry(new THREE.BoxGeometry(...part.size));
    const count = edges.getAttribute('position').count;
    edges.setAttribute('color', new THREE.Float32BufferAttribute(
      Array.from({ length: count }, () => [colour.r, colour.g, colour.b]).flat(), 3));
    const outline = new THREE.LineSegments(edges, material);
    outline.position.set(...part.center);
    atS.add(outline);
  }
  group.add(atS);
  return group;
}

// An arrow of meshes along +z from the origin (ArrowHelper's line is one pixel wide).
class MeshArrow extends THREE.Group {
  constructor(color) {
    super();
    // Drawn over everything: the force acts at the button's tip, inside the hole.
    const material = new THREE.MeshLambertMaterial({ color, depthTest: false });
    this.renderOrder = 10;
    this.shaft = new THREE.Mesh(new THREE.CylinderGeometry(0.0022, 0.0022, 1, 12), material);
    this.head = new THREE.Mesh(new THREE.ConeGeometry(0.006, 1, 16), material);
    this.shaft.rotation.x = this.head.rotation.x = Math.PI / 2;
    this.shaft.renderOrder = this.head.renderOrder = 10;  // their y along the arrow's z
    this.add(this.shaft, this.head);
  }

  // From `origin` along `vector` times `scale` [m per unit]; hidden when shorter than 0.1 mm.
  place(origin, vector, scale) {
    const length = vector.length() * scale;
    this.visible = length > 1e-4;
    if (!this.visible) return;
    const head = Math.min(0.014, 0.4 * length);
    this.position.copy(origin);
    this.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), vector.clone().normalize());
    this.shaft.scale.y = length - head;
    this.shaft.position.z = (length - head) / 2;
    this.head.scale.y = head;
    this.head.position.z = length - head / 2;
  }
}

function torqueRing(color) {
  const ring = new THREE.Group();
  const material = new THREE.MeshLambertMaterial({ color, depthTest: false });  // the arrows' shader program
  const arc = new THREE.Mesh(new THREE.TorusGeometry(0.018, 0.0015, 8, 48, 1.6 * Math.PI), material);
  const tip = new THREE.Mesh(new THREE.ConeGeometry(0.004, 0.01, 12), material);
  arc.renderOrder = tip.renderOrder = 10;
  // The cone at the arc's end, pointing along the arc (counter-clockwise about +z).
  const end = 1.6 * Math.PI;
  tip.position.set(0.018 * Math.cos(end), 0.018 * Math.sin(end), 0);
  tip.rotation.z = end;
  ring.add(arc, tip);
  return ring;
}

export class RunView {
  // Built from the run's scene alone; `run` (parseRun's, with the log) is set before show().
  constructor(scene, container) {
    this.run = null;
    this.renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(1);
    this.renderer.setClearColor(0xf4f5f7);
    container.appendChild(this.renderer.domElement);
    performance.mark('quatasc:view:renderer');
    this.container = container;
    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 2.0);
    sun.position.set(1.5, 3, 2);
    this.scene.add(sun);
    this.world = new THREE.Group();
    this.world.rotation.x = -Math.PI / 2;  // z up (W) in three.js's y up
    this.scene.add(this.world);
    const grid = new THREE.GridHelper(2, 20, 0xb0b4ba, 0xd6d9de);
    grid.rotation.x = Math.PI / 2;  // the xy plane of W
    this.world.add(grid);

    // The robot: base_link at X_W_B, whatever the URDF's root is.
    const loader = new URDFLoader();
    this.robot = loader.parse(scene.robot.urdf);
    performance.mark('quatasc:view:urdf');
    for (const joint of Object.values(this.robot.joints)) joint.ignoreLimits = true;  // draw q as logged
    this.joints = scene.robot.joints.map((name) => {
      const joint = this.robot.joints[name];
      if (!joint) throw new Error(`the URDF has no joint '${name}'`);
      return joint;
    });
    this.tip = this.robot.links[scene.robot.tip_link];
    const base = this.robot.links[scene.robot.base_link];
    if (!this.tip || !base) throw new Error('the URDF lacks the base or tip link');
    this.linksDrawnFrom = drawBareLinks(this.robot);
    performance.mark('quatasc:view:links');
    this.robot.updateMatrixWorld(true);
    const X_root_base = new THREE.Matrix4().copy(this.robot.matrixWorld).invert().multiply(base.matrixWorld);
    const placed = new THREE.Group();
    setMatrix(placed, poseMatrix(scene.robot.X_W_B).multiply(X_root_base.invert()));
    placed.add(this.robot);
    this.world.add(placed);

    const casing = drawCase(scene.case);
    setMatrix(casing, poseMatrix(scene.case.X_W_C));
    this.world.add(casing);
    performance.mark('quatasc:view:case');
    this.tool = drawTool(scene.gripper);
    this.tip.add(this.tool);
    this.X_F_T = poseMatrix(scene.gripper.X_F_S).multiply(poseMatrix(scene.gripper.X_G_T));  // nominal grasp
    this.button = drawButton(scene.button);
    this.world.add(this.button);
    this.R_W_f1 = new THREE.Matrix4().extractRotation(poseMatrix(scene.X_W_f1));

    this.forceArrow = new MeshArrow(0x1565c0);
    this.torqueArrow = new MeshArrow(0x8e24aa);
    this.ring = torqueRing(0x8e24aa);
    this.world.add(this.forceArrow, this.torqueArrow, this.ring);

    const hole = new THREE.Vector3(scene.case.hole_center[0], scene.case.hole_center[1], 0)
      .applyMatrix4(poseMatrix(scene.case.X_W_C));
    this.hole = hole;
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 20);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.preset('robot', false);
    // After the preset: its change event would draw a first frame before the page's own
    // (WebGL compiles every shader program in the first frame, the costliest step here).
    this.controls.addEventListener('change', () => this.render());
    this.index = -1;
    this.forceWorld = new THREE.Vector3();
  }

  // three.js coordinates of a point of W.
  static toThree(p) { return new THREE.Vector3(p.x, p.z, -p.y); }

  // 'hole': the hole from the front, a little above the case; 'robot': the whole robot.
  preset(name, render = true) {
    const h = this.hole;
    const at = name === 'hole' ? new THREE.Vector3(h.x, h.y, h.z + 0.03)
      : new THREE.Vector3(h.x * 0.5, h.y * 0.5, h.z + 0.25);
    const eye = name === 'hole' ? new THREE.Vector3(h.x + 0.16, h.y - 0.3, h.z + 0.07)
      : new THREE.Vector3(h.x + 0.6, h.y - 0.9, h.z + 0.45);
    this.camera.position.copy(RunView.toThree(eye));
    this.controls.target.copy(RunView.toThree(at));
    this.controls.update();
    if (render) this.render();
  }

  resize() {
    const w = Math.max(1, this.container.clientWidth), h = Math.max(1, this.container.clientHeight);
    this.renderer.setSize(w, h, false);
    this.renderer.domElement.style.width = '100%';
    this.renderer.domElement.style.height = '100%';
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  // Poses everything at sample i of the log.
  show(i) {
    if (i === this.index) return;
    this.index = i;
    const run = this.run, v = run.values;
    this.joints.forEach((joint, j) => joint.setJointValue(run.q[j][i]));
    this.robot.updateMatrixWorld(true);
    const X_W_F = this.tipInWorld();
    // The button: its logged pose, else (a robot over the network) held at the nominal grasp.
    let X_W_T = new THREE.Matrix4().multiplyMatrices(X_W_F, this.X_F_T);
    if (run.hasButton && Number.isFinite(v.button_x[i]))
      X_W_T = poseMatrix({ p: [v.button_x[i], v.button_y[i], v.button_z[i]],
        q: [v.button_qw[i], v.button_qx[i], v.button_qy[i], v.button_qz[i]] });
    setMatrix(this.button, X_W_T);
    // The wrench at the tool: the force along f1, the torque about the nominal f2.
    const tool = new THREE.Vector3().setFromMatrixPosition(X_W_T);
    this.forceWorld.set(v.Fx[i], v.Fy[i], v.Fz[i]).applyMatrix4(this.R_W_f1);
    const R_W_f2 = new THREE.Matrix4().extractRotation(new THREE.Matrix4().multiplyMatrices(X_W_F, this.X_F_T));
    const torque = new THREE.Vector3(v.Tx[i], v.Ty[i], v.Tz[i]).applyMatrix4(R_W_f2);
    this.forceArrow.place(tool, this.forceWorld, FORCE_SCALE);
    this.torqueArrow.place(tool, torque, TORQUE_SCALE);
    this.ring.visible = this.torqueArrow.visible;
    if (this.ring.visible) {
      this.ring.position.copy(tool).addScaledVector(torque.clone().normalize(), 0.5 * torque.length() * TORQUE_SCALE);
      this.ring.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), torque.clone().normalize());
    }
  }

  // The tip link's pose in W (the scene's world, z up).
  tipInWorld() {
    this.world.updateMatrixWorld(true);
    return new THREE.Matrix4().copy(this.world.matrixWorld).invert().multiply(this.tip.matrixWorld);
  }

  toolPose() {
    const p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3();
    this.tipInWorld().decompose(p, q, s);
    const sign = q.w < 0 ? -1 : 1;
    return { position: [p.x, p.y, p.z], quaternion: [sign * q.w, sign * q.x, sign * q.y, sign * q.z] };
  }

  jointValues() { return this.joints.map((joint) => joint.angle); }

  // Hands the scene's shader programs to WebGL to compile: Chromium compiles them in its
  // GPU process while this page goes on (decoding the log, drawing the plots), and the
  // first render waits only for what is left.
  compile() {
    this.renderer.compile(this.scene, this.camera);
    this.renderer.getContext().flush();
  }

  render() { this.renderer.render(this.scene, this.camera); }
}
