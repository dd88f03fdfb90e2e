// posegeo's viewer page. `posegeo view` embeds the scene's data as JSON in
// <script id="posegeo-data">; this module draws it. Test hook: with #frame=K in the URL the page
// shows frame K and writes <script type="application/json" id="posegeo-state"> (README.md).
import * as THREE from 'three';
import { Actor, boundsOf, PALETTE } from './actor.js';
import { Stage } from './stage.js';
import { Plot } from './plot.js';

const errors = [];
window.addEventListener('error', (e) => errors.push(String(e.message || e)));
const consoleError = console.error.bind(console);
console.error = (...args) => {
  errors.push(args.map(String).join(' '));
  consoleError(...args);
};

const root = JSON.parse(document.getElementById('posegeo-data').textContent);
const app = document.getElementById('app');
// A page of several scenes (posegeo reproduce's viewer.html): #page=N picks one.
const pageMatch = /(?:^#|[#&])page=(\d+)/.exec(window.location.hash);
const pageIndex = root.scene === 'pages' ? Math.min(Number(pageMatch ? pageMatch[1] : 0), root.pages.length - 1) : -1;
const data = pageIndex >= 0 ? root.pages[pageIndex].data : root;

function el(tag, attrs = {}, parent = null, text = null) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== null) e.textContent = text;
  if (parent) parent.appendChild(e);
  return e;
}

const top = el('div', { id: 'top' }, app);
el('h1', {}, top, (pageIndex >= 0 ? root.title : data.title) || `posegeo ${data.scene}`);
if (pageIndex >= 0) {
  const menu = el('select', { title: 'scene' }, top);
  menu.style.marginLeft = '12px';
  root.pages.forEach((p, i) => el('option', i === pageIndex ? { value: i, selected: '' } : { value: i }, menu, p.name));
  menu.addEventListener('change', () => { window.location.hash = `page=${menu.value}`; window.location.reload(); });
}
const info = el('span', { class: 'info' }, top);
const main = el('div', { id: 'main' }, app);
const bar = el('div', { id: 'bar' }, app);

// #frame=K as a number (null without the key); set() clamps it, so a negative or non-numeric K
// shows frame 0 and one past the end (2147483648, 1e999) the last frame.
function hashFrame() {
  const m = /(?:^#|[#&])frame=([^&]*)/.exec(window.location.hash);
  if (!m) return null;
  const k = Number(m[1]);
  return Number.isNaN(k) ? 0 : k;
}

function writeState(state) {
  let s = document.getElementById('posegeo-state');
  if (!s) s = el('script', { type: 'application/json', id: 'posegeo-state' }, document.body);
  s.textContent = JSON.stringify({ ...state, errors }).replace(/</g, '\\u003c');
}

// Play / pause / scrub / speed over `count` frames at `fps`, calling show(k).
function timeline(count, fps, show, { unit = 'frame', loop = true, time = true } = {}) {
  const play = el('button', { type: 'button', title: 'play / pause (space)' }, bar, '▶');
  const slider = el('input', { type: 'range', min: 0, max: Math.max(0, count - 1), step: 1, value: 0 }, bar);
  const speed = el('select', { title: 'speed' }, bar);
  for (const s of [0.1, 0.25, 0.5, 1, 2, 4]) el('option', s === 1 ? { value: s, selected: '' } : { value: s }, speed, `${s}×`);
  const label = el('span', { class: 'mono' }, bar);
  let frame = 0, playing = false, last = 0, clock = 0;
  const set = (k) => {
    // Clamped as a double: k | 0 wraps at 2^31 (2147483648 became frame 0); NaN is frame 0.
    const f = Math.floor(Number(k));
    frame = Number.isNaN(f) ? 0 : Math.min(Math.max(0, f), count - 1);
    slider.value = frame;
    label.textContent = `${unit} ${frame} / ${count - 1}` + (time ? `   t = ${(frame / fps).toFixed(3)} s` : '');
    show(frame);
  };
  const tick = (now) => {
    if (!playing) return;
    clock += ((now - last) / 1000) * Number(speed.value) * fps;
    last = now;
    const step = Math.floor(clock);
    if (step > 0) {
      clock -= step;
      let k = frame + step;
      if (k >= count) k = loop ? k % count : count - 1;
      set(k);
    }
    requestAnimationFrame(tick);
  };
  const toggle = (on) => {
    playing = on && count > 1;
    play.textContent = playing ? '❚❚' : '▶';
    if (playing) {
      last = performance.now();
      clock = 0;
      requestAnimationFrame(tick);
    }
  };
  play.addEventListener('click', () => toggle(!playing));
  slider.addEventListener('input', () => { toggle(false); set(Number(slider.value)); });
  window.addEventListener('keydown', (e) => { if (e.code === 'Space' && e.target.tagName !== 'INPUT') { e.preventDefault(); toggle(!playing); } });
  return { set, toggle, get frame() { return frame; } };
}

function legend(pane, items) {
  const box = el('div', { class: 'legend' }, pane);
  for (const [text, color] of items) {
    const row = el('div', {}, box);
    const sw = el('span', { class: 'sw' }, row);
    sw.style.background = `#${color.toString(16).padStart(6, '0')}`;
    row.appendChild(document.createTextNode(text));
  }
}

const heightOf = (box) => Math.max(1e-9, box.max.y - box.min.y, box.max.x - box.min.x, box.max.z - box.min.z);
const fmt = (v) => (Math.abs(v) >= 100 ? v.toFixed(1) : v.toPrecision(4));

// ---------------------------------------------------------------- scenes

function motionScene() {
  const pane = el('div', { class: 'pane' }, main);
  const stage = new Stage(pane);
  const box = boundsOf(data.actors.map((a) => a.positions));
  // The scale of one skeleton (its first frame), not of the whole walk.
  const size = heightOf(boundsOf(data.actors.map((a) => a.positions.slice(0, 3 * a.skeleton.joints.length))));
  const actors = data.actors.map((a, i) => {
    const actor = new Actor(a.skeleton, PALETTE[i % PALETTE.length], size);
    stage.add(actor);
    if (data.actors.length > 1) stage.label(a.label, () => actor.top().add(new THREE.Vector3(0, size * (0.08 + 0.1 * i), 0)));
    return actor;
  });
  if (data.actors.length > 1) legend(pane, data.actors.map((a, i) => [a.label, PALETTE[i % PALETTE.length]]));
  stage.frame(box);
  // A motion that travels (a walk across the room): the camera follows the first motion's
  // root, at the distance that frames one skeleton, unless "follow" is unticked.
  const travels = heightOf(box) > 2.5 * size;
  const followBox = el('input', { type: 'checkbox', title: 'camera follows the first motion' }, null);
  followBox.checked = travels;
  const followLabel = el('label', {}, bar);
  followLabel.append(followBox, ' follow');
  const rootAt = (k) => {
    const a = data.actors[0], o = frameOf(a, k) * 3 * a.skeleton.joints.length;
    return new THREE.Vector3(a.positions[o], a.positions[o + 1], a.positions[o + 2]);
  };
  let followed = null;
  const follow = (k) => {
    if (!followBox.checked) { followed = null; return; }
    const p = rootAt(k);
    if (!followed) {
      stage.controls.target.copy(p);
      stage.fit(0.75 * size);
    } else {
      const d = p.clone().sub(followed);
      stage.controls.target.add(d);
      stage.camera.position.add(d);
      stage.controls.update();
    }
    followed = p;
  };
  followBox.addEventListener('change', () => {
    if (!followBox.checked) stage.frame(box);
    followed = null;
    scene.show(player.frame);
  });
  const fps0 = data.actors[0].fps;
  const count = Math.max(...data.actors.map((a) => Math.ceil((a.frames * fps0) / a.fps)));
  info.textContent = data.actors.map((a) => `${a.label}: ${a.frames} frames at ${a.fps} Hz`).join(' · ');
  const frameOf = (a, k) => Math.min(a.frames - 1, Math.round((k * a.fps) / fps0));
  return {
    count, fps: fps0,
    show(k) {
      data.actors.forEach((a, i) => actors[i].set(a.positions, frameOf(a, k) * 3 * a.skeleton.joints.length));
      follow(k);
      stage.render();
    },
    state(k) {
      return {
        scene: 'motion', frame: k, frameCount: count, time: k / fps0,
        joints: data.actors[0].skeleton.joints, positions: actors[0].drawn(),
        actors: data.actors.map((a, i) => ({ label: a.label, frame: frameOf(a, k), joints: a.skeleton.joints, positions: actors[i].drawn() })),
      };
    },
  };
}

function trace(positions, frames, joints, j, color) {
  const pts = [];
  for (let f = 0; f < frames; ++f) {
    const k = (f * joints + j) * 3;
    pts.push(new THREE.Vector3(positions[k], positions[k + 1], positions[k + 2]));
  }
  return new THREE.Line(new THREE.BufferGeometry().setFromPoints(pts),
                        new THREE.LineBasicMaterial({ color, transparent: true, opacity: 0.55 }));
}

function betweenScene() {
  const pane = el('div', { class: 'pane' }, main);
  const stage = new Stage(pane);
  const sk = data.skeleton, J = sk.joints.length;
  const box = boundsOf(data.actors.map((a) => a.positions));
  const size = heightOf(box);
  const width = box.max.x - box.min.x;
  const gap = width + 0.35 * size;
  const actors = data.actors.map((a, i) => {
    const color = PALETTE[i % PALETTE.length];
    const actor = new Actor(sk, color, size);
    // Paths of the leaf joints (hands, feet, head) along the curve.
    for (let j = 0; j < J; ++j)
      if (!sk.parents.includes(j)) actor.group.add(trace(a.positions, a.frames, J, j, color));
    stage.add(actor);
    stage.label(`${a.label}\nL = ${fmt(a.length)}`, () => actor.top().add(new THREE.Vector3(0, size * 0.1, 0)));
    return actor;
  });
  const place = (overlay) => {
    actors.forEach((a, i) => a.group.position.set(overlay ? 0 : (i - (actors.length - 1) / 2) * gap, 0, 0));
    const b = box.clone();
    if (!overlay) { b.min.x -= gap / 2; b.max.x += gap / 2; }
    stage.frame(b);
    stage.render();
  };
  const mode = el('select', { title: 'layout' }, bar);
  el('option', { value: 'side' }, mode, 'side by side');
  el('option', { value: 'overlay' }, mode, 'overlaid');
  mode.addEventListener('change', () => place(mode.value === 'overlay'));
  place(false);
  const L = data.lengths;
  info.textContent = `${data.poses[0]} → ${data.poses[1]} · ${data.segments} segments · ` +
    `L(line) = ${fmt(L.line)}, L(geodesic) = ${fmt(L.geodesic)}, r = ${L.ratio.toFixed(4)}` +
    (L.bound !== undefined ? ` · bound ‖F(θ₁) − F(θ₂)‖ = ${fmt(L.bound)}` : '');
  const count = Math.max(...data.actors.map((a) => a.frames));
  return {
    count, fps: Math.max(1, data.segments / 2), timeUnit: 'sample', time: false,
    show(k) {
      data.actors.forEach((a, i) => actors[i].set(a.positions, Math.min(k, a.frames - 1) * 3 * J));
      stage.render();
    },
    state(k) {
      const g = data.actors.findIndex((a) => a.curve === 'geodesic');
      return {
        scene: 'between', frame: k, frameCount: count, joints: sk.joints, positions: actors[g].drawn(),
        length_line: L.line, length_geodesic: L.geodesic, ratio: L.ratio, bound: L.bound,
        actors: data.actors.map((a, i) => ({ label: a.label, curve: a.curve, joints: sk.joints, positions: actors[i].drawn() })),
      };
    },
  };
}

function embeddingScene() {
  const left = el('div', { class: 'pane' }, main);
  const right = el('div', { class: 'pane' }, main);
  right.style.borderLeft = '1px solid #ddd';
  const sk = data.skeleton, J = sk.joints.length;
  const n = data.points.length;
  const groupOf = new Array(n);
  data.groups.forEach((g, gi) => { for (let i = g.start; i < g.start + g.count; ++i) groupOf[i] = gi; });
  const colors = data.groups.map((_, gi) => PALETTE[gi % PALETTE.length]);
  const stage = new Stage(right);
  const box = boundsOf([data.poses]);
  const actor = new Actor(sk, colors[0], heightOf(boundsOf([data.poses.slice(0, 3 * J)])));
  stage.add(actor);
  stage.frame(box);
  const caption = stage.label('', () => actor.top().add(new THREE.Vector3(0, heightOf(box) * 0.08, 0)));
  const plot = new Plot(left, data.points, data.groups, colors);
  legend(left, data.groups.map((g, gi) => [g.label, colors[gi]]));
  info.textContent = `classical MDS of ${n} frames under ${data.metric}` +
    (data.segments ? ` (${data.segments} segments)` : '') + ' · hover or click a point to see its pose';
  let player = null;
  plot.onpick = (i) => player && player.set(i);
  const labelOf = (i) => `${data.groups[groupOf[i]].label} @ ${data.frames[i]}`;
  return {
    count: n, fps: 12, timeUnit: 'point', time: false,
    attach(p) { player = p; },
    show(i) {
      actor.set(data.poses, i * 3 * J);
      actor.setColor(colors[groupOf[i]]);
      caption.el.textContent = labelOf(i);
      plot.highlight(i);
      stage.render();
    },
    state(i) {
      return {
        scene: 'embedding', frame: i, frameCount: n, joints: sk.joints, positions: actor.drawn(),
        point: { motion: data.groups[groupOf[i]].label, index: data.frames[i], xy: data.points[i] },
        metric: data.metric,
      };
    },
  };
}

function neighboursScene() {
  const pane = el('div', { class: 'pane' }, main);
  const stage = new Stage(pane);
  const sk = data.skeleton, J = sk.joints.length;
  const all = [];
  for (const q of data.queries) {
    all.push(q.positions);
    for (const nb of q.neighbours) all.push(nb.positions);
  }
  const one = boundsOf(all);
  const size = heightOf(one);
  const gap = (one.max.x - one.min.x) + 0.3 * size;
  const k = Math.max(...data.queries.map((q) => q.neighbours.length));
  const actors = [];
  const labels = [];
  for (let i = 0; i <= k; ++i) {
    const a = new Actor(sk, i === 0 ? PALETTE[0] : PALETTE[1], size);
    a.group.position.set(i * gap, 0, 0);
    stage.add(a);
    actors.push(a);
    labels.push(stage.label('', () => a.top().add(new THREE.Vector3(0, size * 0.08, 0))));
  }
  const box = one.clone();
  box.max.x += k * gap;
  stage.frame(box);
  info.textContent = `${data.queries.length} queries, k = ${k}` + (data.metric ? ` nearest under ${data.metric}` : ' nearest') +
    (data.source ? ` · ${data.source}` : '');
  return {
    count: data.queries.length, fps: 1, timeUnit: 'query', time: false,
    show(qi) {
      const q = data.queries[qi];
      actors[0].set(q.positions);
      labels[0].el.textContent = `query\n${q.label}`;
      for (let i = 1; i <= k; ++i) {
        const nb = q.neighbours[i - 1];
        actors[i].group.visible = !!nb;
        labels[i].el.style.display = nb ? '' : 'none';
        if (!nb) continue;
        actors[i].set(nb.positions);
        labels[i].el.textContent = `#${i}  ${nb.file.split('/').pop()} @ ${nb.index}\nd = ${fmt(nb.distance)}`;
      }
      stage.render();
    },
    state(qi) {
      const q = data.queries[qi];
      return {
        scene: 'neighbours', frame: qi, frameCount: data.queries.length, joints: sk.joints,
        positions: actors[0].drawn(), query: q.label,
        neighbours: q.neighbours.map((nb, i) => ({ row: nb.row, file: nb.file, index: nb.index, distance: nb.distance, positions: actors[i + 1].drawn() })),
      };
    },
  };
}

// ---------------------------------------------------------------- start

const scenes = { motion: motionScene, between: betweenScene, embedding: embeddingScene, neighbours: neighboursScene };
if (!scenes[data.scene]) throw new Error(`posegeo viewer: unknown scene '${data.scene}'`);
const scene = scenes[data.scene]();
const player = timeline(scene.count, scene.fps, (k) => {
  scene.show(k);
  if (hashFrame() !== null) writeState({ ...scene.state(k), page: pageIndex >= 0 ? pageIndex : undefined });
}, { unit: scene.timeUnit || 'frame', time: scene.time !== false });
if (scene.attach) scene.attach(player);
const start = hashFrame();
player.set(start === null ? 0 : start);
if (start === null && (data.scene === 'motion' || data.scene === 'between')) player.toggle(true);
window.addEventListener('hashchange', () => { const k = hashFrame(); if (k !== null) player.set(k); });
// For tests and the console: the state of any frame.
window.posegeo = { data, state: (k = player.frame) => { player.set(k); return scene.state(player.frame); }, errors };
