// A three.js view in a pane: renderer, orbit camera, lights, ground grid, HTML labels that
// follow 3-D points, and joint names on hover.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export class Stage {
  constructor(pane) {
    this.pane = pane;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(0xf7f7f5);
    pane.appendChild(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 1000);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.render());
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a80, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, 2, 1.5);
    this.scene.add(sun);
    this.labels = [];
    this.grid = null;
    this.tip = document.createElement('div');
    this.tip.id = 'tip';
    pane.appendChild(this.tip);
    this.pickables = [];
    this.raycaster = new THREE.Raycaster();
    this.renderer.domElement.addEventListener('pointermove', (e) => this.hover(e));
    this.renderer.domElement.addEventListener('pointerleave', () => { this.tip.style.display = 'none'; });
    new ResizeObserver(() => this.resize()).observe(pane);
    this.resize();
  }

  add(actor) {
    this.scene.add(actor.group);
    this.pickables.push(...actor.joints);
  }

  // A ground grid at height y under the box, and a camera that sees all of the box.
  frame(box) {
    const size = box.getSize(new THREE.Vector3());
    const center = box.getCenter(new THREE.Vector3());
    const extent = Math.max(size.x, size.y, size.z, 1e-9);
    if (this.grid) this.scene.remove(this.grid);
    const span = Math.max(size.x, size.z) + extent;
    const cell = Math.pow(10, Math.floor(Math.log10(extent / 4)));
    const divisions = Math.min(200, Math.max(4, Math.round(span / cell)));
    this.grid = new THREE.GridHelper(divisions * cell, divisions, 0xb8b8b0, 0xdcdcd6);
    this.grid.position.set(center.x, box.min.y, center.z);
    this.scene.add(this.grid);
    this.box = box.clone();
    const radius = 0.5 * Math.hypot(size.x, size.y, size.z);
    this.camera.near = radius / 100;
    this.camera.far = radius * 100;
    this.controls.target.copy(center);
    this.fit(radius);
  }

  fit(radius) {
    const fov = THREE.MathUtils.degToRad(this.camera.fov);
    const fovMin = Math.min(fov, 2 * Math.atan(Math.tan(fov / 2) * this.camera.aspect));
    const dist = (radius * 1.15) / Math.sin(fovMin / 2);
    const dir = new THREE.Vector3(0.55, 0.35, 1).normalize();
    this.camera.position.copy(this.controls.target).addScaledVector(dir, dist);
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.radius = radius;
  }

  label(text, at) {
    const el = document.createElement('div');
    el.className = 'label';
    el.textContent = text;
    this.pane.appendChild(el);
    const l = { el, at };  // at(): a world-space THREE.Vector3
    this.labels.push(l);
    return l;
  }

  resize() {
    const w = Math.max(1, this.pane.clientWidth), h = Math.max(1, this.pane.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    if (this.radius) this.fit(this.radius);
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    this.renderer.render(this.scene, this.camera);
    const w = this.pane.clientWidth, h = this.pane.clientHeight;
    for (const l of this.labels) {
      const p = l.at().project(this.camera);
      l.el.style.left = `${((p.x + 1) / 2) * w}px`;
      l.el.style.top = `${((1 - p.y) / 2) * h - 8}px`;
    }
  }

  hover(e) {
    const r = this.renderer.domElement.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hit = this.raycaster.intersectObjects(this.pickables, false)[0];
    if (!hit) {
      this.tip.style.display = 'none';
      return;
    }
    const { name, joint } = hit.object.userData;
    const p = hit.object.position;
    this.tip.textContent = `${joint}: ${name}  (${p.x.toFixed(2)}, ${p.y.toFixed(2)}, ${p.z.toFixed(2)})`;
    this.tip.style.left = `${e.clientX - r.left + 12}px`;
    this.tip.style.top = `${e.clientY - r.top + 12}px`;
    this.tip.style.display = 'block';
  }
}
