// The 3D view: hands as shaded capsules and joints, sensors by contact state with their
// normals, objects by shape; an orbit camera that follows the hand.
import * as THREE from '/three/build/three.module.js';
import { OrbitControls } from '/three/examples/jsm/controls/OrbitControls.js';
import { vec3, quat } from './protobuf.js';

export const STATE_COLOURS = { 1: 0x8c99a6, 2: 0xffbf1a, 3: 0xe6261a }; // free, correction, contact
const BONE = 0xd9b899, OBJECT = 0x408cd9, GRASPED = 0x33cc59;
// OpenXR joint parents (palm, wrist, then each finger from its metacarpal).
const parentOf = (j) => (j === 1 ? -1 : [0, 2, 6, 11, 16, 21].includes(j) ? 1 : j - 1);

// Meshes of one geometry and material kind, reused frame after frame.
class Pool {
  constructor(scene, make) { this.scene = scene; this.make = make; this.items = []; this.used = 0; }
  begin() { this.used = 0; }
  next() {
    if (this.used === this.items.length) { const m = this.make(); this.scene.add(m); this.items.push(m); }
    const m = this.items[this.used++]; m.visible = true; return m;
  }
  end() { for (let i = this.used; i < this.items.length; ++i) this.items[i].visible = false; }
}

export class HandScene {
  constructor(container) {
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    container.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x1d2126);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.005, 20);
    this.camera.up.set(0, 0, 1); // handd's world: z up
    this.camera.position.set(0.45, -0.45, 0.35);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(0, 0.05, 0.05);
    this.controls.update();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404050, 0.7));
    const sun = new THREE.DirectionalLight(0xffffff, 0.7);
    sun.position.set(1, -1, 2);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(1, 20, 0x445, 0x334);
    grid.rotation.x = Math.PI / 2;
    this.scene.add(grid);
    const sphere = new THREE.SphereBufferGeometry(1, 20, 14);
    const cylinder = new THREE.CylinderBufferGeometry(1, 1, 1, 16, 1);
    const box = new THREE.BoxBufferGeometry(1, 1, 1);
    const zCylinder = cylinder.clone().rotateX(Math.PI / 2); // handd's cylinders: axis z
    const bone = new THREE.MeshPhongMaterial({ color: BONE, shininess: 30 });
    const shaded = (colour) => new THREE.MeshPhongMaterial({ color: colour, shininess: 40 });
    this.joints = new Pool(this.scene, () => new THREE.Mesh(sphere, bone));
    this.bones = new Pool(this.scene, () => new THREE.Mesh(cylinder, bone));
    this.sensors = new Pool(this.scene, () => new THREE.Mesh(sphere, shaded(0xffffff)));
    this.normals = new Pool(this.scene, () => new THREE.ArrowHelper(
      new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.025, 0x1a66ff, 0.008, 0.005));
    this.spheres = new Pool(this.scene, () => new THREE.Mesh(sphere, shaded(OBJECT)));
    this.boxes = new Pool(this.scene, () => new THREE.Mesh(box, shaded(OBJECT)));
    this.cylinders = new Pool(this.scene, () => new THREE.Mesh(zCylinder, shaded(OBJECT)));
    this.followed = null;
    this.resize(container);
    window.addEventListener('resize', () => this.resize(container));
  }

  resize(container) {
    const w = container.clientWidth || 640, h = container.clientHeight || 480;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  // hands: [{joints: [JointPose Msg], sensors: [SensorFrame Msg], radii: Map index -> radius}]
  // objects: [{shape: Shape Msg, pose: Pose Msg, grasp}]
  update(hands, objects) {
    for (const p of [this.joints, this.bones, this.sensors, this.normals, this.spheres, this.boxes, this.cylinders]) p.begin();
    const Y = new THREE.Vector3(0, 1, 0), X = new THREE.Vector3(1, 0, 0);
    const centre = new THREE.Vector3();
    let count = 0;
    for (const hand of hands) {
      const points = hand.joints.map((j) => new THREE.Vector3(...vec3(j.msg(1).msg(1))));
      hand.joints.forEach((j, i) => {
        const r = j.num(2) > 0 ? j.num(2) : 0.006;
        const m = this.joints.next();
        m.position.copy(points[i]); m.scale.setScalar(r);
        centre.add(points[i]); ++count;
        const p = parentOf(i);
        if (p < 0 || p >= points.length) return;
        const d = new THREE.Vector3().subVectors(points[i], points[p]);
        const length = d.length();
        if (length < 1e-9) return;
        const rp = hand.joints[p].num(2) > 0 ? hand.joints[p].num(2) : r;
        const b = this.bones.next();
        b.position.addVectors(points[i], points[p]).multiplyScalar(0.5);
        b.quaternion.setFromUnitVectors(Y, d.divideScalar(length));
        const br = 0.7 * Math.min(r, rp);
        b.scale.set(br, length, br);
      });
      for (const s of hand.sensors) {
        const state = s.num(2);
        const at = s.has(7) ? s.msg(7) : s.msg(5);
        const m = this.sensors.next();
        m.position.set(...vec3(at));
        m.scale.setScalar(hand.radii.get(s.num(1)) || 0.005);
        m.material.color.setHex(STATE_COLOURS[state] || STATE_COLOURS[1]);
        const n = new THREE.Vector3(...vec3(s.msg(8)));
        if (state !== 1 && n.lengthSq() > 1e-12) {
          const a = this.normals.next();
          a.position.copy(m.position);
          a.setDirection(n.normalize());
        }
      }
    }
    for (const o of objects) {
      const kind = o.shape.num(1);
      const pool = kind === 1 ? this.spheres : kind === 2 ? this.cylinders : kind === 3 ? this.boxes : null;
      if (!pool) continue;
      const m = pool.next();
      m.position.set(...vec3(o.pose.msg(1)));
      m.quaternion.set(...quat(o.pose.msg(2)));
      const r = o.shape.num(2);
      if (kind === 1) m.scale.setScalar(r);
      else if (kind === 2) m.scale.set(r, r, 2 * o.shape.num(3));
      else { const e = vec3(o.shape.msg(4)); m.scale.set(2 * e[0], 2 * e[1], 2 * e[2]); }
      m.material.color.setHex(o.grasp === 3 ? GRASPED : OBJECT);
    }
    for (const p of [this.joints, this.bones, this.sensors, this.normals, this.spheres, this.boxes, this.cylinders]) p.end();
    if (count > 0) this.follow(centre.divideScalar(count));
  }

  // The camera keeps its offset from the hand: it moves by what the hand's centre moved.
  follow(centre) {
    if (this.followed) {
      const delta = new THREE.Vector3().subVectors(centre, this.followed).multiplyScalar(0.2);
      this.controls.target.add(delta);
      this.camera.position.add(delta);
      this.followed.add(delta);
    } else {
      this.followed = centre.clone();
      const offset = new THREE.Vector3().subVectors(this.camera.position, this.controls.target);
      this.controls.target.copy(centre);
      this.camera.position.copy(centre).add(offset);
    }
    this.controls.update();
  }

  render() { this.renderer.render(this.scene, this.camera); }
}
