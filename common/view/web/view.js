// ftwire live view page: a small Foxglove WebSocket client (foxglove.websocket.v1) that draws
// foxglove.SceneUpdate channels with three.js and charts the wire state a (channel /wire/ft).
// URL parameters: ws=URL (default: this page's server), chart=0 (3-D only),
// camera=front&cx=&cy=&cz=&ppm= (orthographic view along +y of the base wire frame, z up,
// centred on (cx, cy, cz) m at ppm pixels per metre: the fixed camera of the pixel test).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const params = new URLSearchParams(location.search);
const wsUrl = params.get('ws') || `ws://${location.host}/`;
if (params.get('chart') === '0') document.body.classList.add('nochart');

// Counters read by the tests (and shown in the HUD).
const stats = { messages: 0, framesWithNewData: 0, frames: 0, connected: false, byTopic: {} };
window.ftwireStats = stats;

// ---- three.js scene -------------------------------------------------------------------------
const container = document.getElementById('view');
const renderer = new THREE.WebGLRenderer({ antialias: false });
renderer.setPixelRatio(1);
container.appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x1b1d24);
scene.add(new THREE.AmbientLight(0xffffff, 1.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(1, -2, 3);
scene.add(sun);
const fixed = params.get('camera') === 'front';
let camera;
let controls = null;
let framed = false;
if (fixed) {
  camera = new THREE.OrthographicCamera(-1, 1, 1, -1, 0.01, 100);
  const c = new THREE.Vector3(+params.get('cx') || 0, +params.get('cy') || 0, +params.get('cz') || 0);
  camera.position.set(c.x, c.y - 10, c.z);
  camera.up.set(0, 0, 1);
  camera.lookAt(c);
} else {
  camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
  camera.up.set(0, 0, 1);
  camera.position.set(0.4, -1.4, 0.6);
  controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(0.4, 0, 0);
  controls.update();
  const grid = new THREE.GridHelper(2, 20, 0x3a3d48, 0x2a2d36);
  grid.rotation.x = Math.PI / 2;  // x–y plane of the base wire frame
  scene.add(grid);
  scene.add(new THREE.AxesHelper(0.1));
}

function resize() {
  const w = container.clientWidth, h = container.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = `${w}px`;
  renderer.domElement.style.height = `${h}px`;
  if (fixed) {
    const ppm = +params.get('ppm') || 500;
    camera.left = -w / 2 / ppm; camera.right = w / 2 / ppm;
    camera.top = h / 2 / ppm; camera.bottom = -h / 2 / ppm;
  } else {
    camera.aspect = w / Math.max(h, 1);
  }
  camera.updateProjectionMatrix();
  chartDirty = true;
  sceneDirty = true;
}

function color(c) {
  const col = new THREE.Color();
  col.setRGB(c?.r ?? 1, c?.g ?? 1, c?.b ?? 1, THREE.SRGBColorSpace);
  return col;
}
// Materials by colour and lighting, shared and never disposed: ftwire's colours are a fixed
// palette, and a material created per message (then disposed) makes three.js compile and link
// its shader program again every frame — the page's bottleneck in software WebGL.
const materials = new Map();
function material(c, lit) {
  const r = c?.r ?? 1, g = c?.g ?? 1, b = c?.b ?? 1, a = c?.a ?? 1;
  const key = `${lit ? 1 : 0}:${r}:${g}:${b}:${a}`;
  let m = materials.get(key);
  if (!m) {
    const opts = { color: color(c), transparent: a < 1, opacity: a };
    if (opts.transparent) opts.depthWrite = false;
    m = lit ? new THREE.MeshLambertMaterial(opts) : new THREE.MeshBasicMaterial(opts);
    materials.set(key, m);
  }
  return m;
}
function applyPose(obj, pose) {
  const p = pose?.position, q = pose?.orientation;
  if (p) obj.position.set(p.x, p.y, p.z);
  if (q) obj.quaternion.set(q.x, q.y, q.z, q.w).normalize();
}

// Unit shapes shared by every sphere, cube, cylinder and arrow (scaled per object).
const unitSphere = new THREE.SphereGeometry(0.5, 16, 12);
const unitBox = new THREE.BoxGeometry(1, 1, 1);
const cylinders = new Map();  // "top:bottom" scale → geometry
function unitCylinder(top, bottom) {
  const key = `${top}:${bottom}`;
  let g = cylinders.get(key);
  if (!g) {
    g = new THREE.CylinderGeometry(0.5 * top, 0.5 * bottom, 1, 24);
    g.rotateX(Math.PI / 2);  // three's cylinders stand on y, Foxglove's on z
    cylinders.set(key, g);
  }
  return g;
}
// Arrow parts along +x from 0 to 1, diameter 1.
const unitShaft = new THREE.CylinderGeometry(0.5, 0.5, 1, 12).rotateZ(-Math.PI / 2).translate(0.5, 0, 0);
const unitHead = new THREE.ConeGeometry(0.5, 1, 16).rotateZ(-Math.PI / 2).translate(0.5, 0, 0);

// A line strip as a tube (unlit, so positions only): a ring of vertices at every point, oriented
// by parallel transport along the polyline. Its buffers are kept and rewritten in place for the
// next update of the same entity, grown only when a line has more points than they hold.
const radial = 8;
class Tube {
  constructor() {
    this.capacity = 0;
    this.mesh = new THREE.Mesh(new THREE.BufferGeometry(), undefined);
    this.mesh.frustumCulled = false;  // its bounds change with every update
    this.t = new THREE.Vector3(); this.n = new THREE.Vector3(); this.b = new THREE.Vector3();
    this.tmp = new THREE.Vector3();
  }
  grow(rings) {
    this.capacity = Math.max(rings, 2 * this.capacity, 16);
    this.mesh.geometry.dispose();
    const g = new THREE.BufferGeometry();
    const pos = new THREE.BufferAttribute(new Float32Array(3 * radial * this.capacity), 3);
    pos.setUsage(THREE.DynamicDrawUsage);
    g.setAttribute('position', pos);
    const idx = new Uint32Array(6 * radial * (this.capacity - 1));
    let k = 0;
    for (let i = 0; i + 1 < this.capacity; i++) {
      for (let j = 0; j < radial; j++) {
        const a = i * radial + j, b = i * radial + (j + 1) % radial, c = a + radial, d = b + radial;
        idx[k++] = a; idx[k++] = c; idx[k++] = b; idx[k++] = b; idx[k++] = c; idx[k++] = d;
      }
    }
    g.setIndex(new THREE.BufferAttribute(idx, 1));
    this.mesh.geometry = g;
  }
  // Returns false (draws nothing) for fewer than two distinct points.
  set(line) {
    const src = line.points || [];
    const pts = [];
    for (const p of src) {
      const v = new THREE.Vector3(p.x, p.y, p.z);
      if (pts.length === 0 || v.distanceToSquared(pts[pts.length - 1]) > 1e-18) pts.push(v);
    }
    const n = pts.length;
    if (n < 2) return false;
    if (n > this.capacity) this.grow(n);
    const radius = Math.max((line.thickness || 0.004) / 2, 1e-4);
    const pos = this.mesh.geometry.attributes.position;
    const arr = pos.array;
    const { t, b, tmp } = this;
    const nrm = this.n;
    for (let i = 0; i < n; i++) {
      const prev = pts[Math.max(i - 1, 0)], next = pts[Math.min(i + 1, n - 1)];
      t.subVectors(next, prev).normalize();
      if (i === 0) {  // any normal of the first tangent (as three's Frenet frames pick it)
        const ax = Math.abs(t.x), ay = Math.abs(t.y), az = Math.abs(t.z);
        tmp.set(ax <= ay && ax <= az ? 1 : 0, ay < ax && ay <= az ? 1 : 0, az < ax && az < ay ? 1 : 0);
        nrm.crossVectors(t, tmp).normalize();
      } else {  // parallel transport of the previous normal
        nrm.addScaledVector(t, -nrm.dot(t));
        if (nrm.lengthSq() < 1e-12) { tmp.set(t.y, -t.x, 0); if (tmp.lengthSq() < 1e-12) tmp.set(0, t.z, -t.y); nrm.copy(tmp); }
        nrm.normalize();
      }
      b.crossVectors(t, nrm);
      const p = pts[i];
      for (let j = 0; j < radial; j++) {
        const th = (2 * Math.PI * j) / radial, c = Math.cos(th) * radius, s = Math.sin(th) * radius;
        const o = 3 * (i * radial + j);
        arr[o] = p.x + c * nrm.x + s * b.x; arr[o + 1] = p.y + c * nrm.y + s * b.y; arr[o + 2] = p.z + c * nrm.z + s * b.z;
      }
    }
    pos.needsUpdate = true;
    this.mesh.geometry.setDrawRange(0, 6 * radial * (n - 1));
    this.mesh.material = material(line.color, false);
    applyPose(this.mesh, line.pose);
    return true;
  }
  dispose() { this.mesh.geometry.dispose(); }
}

function part(geometry, mat, pose, size) {
  const o = new THREE.Mesh(geometry, mat);
  applyPose(o, pose);
  if (size) o.scale.set(size.x, size.y, size.z);
  return o;
}
function arrowObject(a) {
  const group = new THREE.Group();
  const m = material(a.color, false);
  const shaft = new THREE.Mesh(unitShaft, m);
  shaft.scale.set(a.shaft_length, a.shaft_diameter, a.shaft_diameter);
  const head = new THREE.Mesh(unitHead, m);
  head.position.set(a.shaft_length, 0, 0);
  head.scale.set(a.head_length, a.head_diameter, a.head_diameter);
  group.add(shaft, head);
  applyPose(group, a.pose);
  return group;
}

// One drawn entity: a group rebuilt from shared geometries and materials on every update (cheap),
// and its tubes, whose buffers it keeps.
class Entity {
  constructor() { this.group = new THREE.Group(); this.tubes = []; }
  set(e) {
    this.group.clear();
    const lines = e.lines || [];
    while (this.tubes.length > lines.length) this.tubes.pop().dispose();
    lines.forEach((l, i) => {
      if (!this.tubes[i]) this.tubes[i] = new Tube();
      if (this.tubes[i].set(l)) this.group.add(this.tubes[i].mesh);
    });
    for (const s of e.spheres || []) this.group.add(part(unitSphere, material(s.color, true), s.pose, s.size));
    for (const c of e.cubes || []) this.group.add(part(unitBox, material(c.color, true), c.pose, c.size));
    for (const c of e.cylinders || []) {
      this.group.add(part(unitCylinder(c.top_scale ?? 1, c.bottom_scale ?? 1), material(c.color, true), c.pose, c.size));
    }
    for (const a of e.arrows || []) this.group.add(arrowObject(a));
  }
  dispose() { for (const t of this.tubes) t.dispose(); this.tubes = []; }
}

// Entities per topic; every SceneUpdate of ftwire replaces what it names, so only the newest
// pending update of each topic is applied per animation frame.
const entities = new Map();  // topic → Map(id → Object3D)
const pending = new Map();   // topic → newest SceneUpdate not yet drawn
function applySceneUpdate(topic, msg) {
  if (!entities.has(topic)) entities.set(topic, new Map());
  const mine = entities.get(topic);
  const remove = (id) => { const o = mine.get(id); if (o) { scene.remove(o.group); o.dispose(); mine.delete(id); } };
  for (const d of msg.deletions || []) {
    if (d.type === 1) for (const id of [...mine.keys()]) remove(id);
    else remove(d.id);
  }
  for (const e of msg.entities || []) {
    let o = mine.get(e.id);
    if (!o) { o = new Entity(); mine.set(e.id, o); scene.add(o.group); }
    o.set(e);
    if (!framed && !fixed && topic === '/wire/shape') frameOn(o.group);
  }
}
function frameOn(obj) {
  const box = new THREE.Box3().setFromObject(obj);
  if (box.isEmpty()) return;
  const c = box.getCenter(new THREE.Vector3());
  const size = box.getSize(new THREE.Vector3()).length();
  controls.target.copy(c);
  camera.position.copy(c).add(new THREE.Vector3(0.35, -1.1, 0.5).multiplyScalar(Math.max(size, 0.3) * 1.3));
  controls.update();
  framed = true;
}

// ---- strip chart of a -------------------------------------------------------------------------
const chart = document.getElementById('chart');
const chartCtx = chart.getContext('2d', { willReadFrequently: true });
const history = [];  // {t (s), a[6]}
const windowS = 10;
let chartDirty = true;
let sceneDirty = true;  // the 3-D view needs drawing without new data (resize, camera moved)
const traceColors = ['#ff6b6b', '#ffd166', '#7bd88f', '#4cc9f0', '#b197fc', '#f78c6b'];
const traceNames = ['τ1', 'τ2', 'τ3', 'f1', 'f2', 'f3'];
function drawChart() {
  const w = chart.clientWidth, h = chart.clientHeight;
  if (chart.width !== w || chart.height !== h) { chart.width = w; chart.height = h; }
  const ctx = chartCtx;
  ctx.clearRect(0, 0, w, h);
  if (w === 0 || h === 0) return;
  const tNow = history.length ? history[history.length - 1].t : 0;
  const panels = [{ idx: [0, 1, 2], unit: 'N·m', y0: 0 }, { idx: [3, 4, 5], unit: 'N', y0: h / 2 }];
  for (const p of panels) {
    const ph = h / 2;
    let lo = Infinity, hi = -Infinity;
    for (const s of history) for (const i of p.idx) { const v = s.a[i]; if (Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }
    if (!Number.isFinite(lo)) { lo = -1; hi = 1; }
    if (hi - lo < 1e-6) { lo -= 0.5; hi += 0.5; }
    const pad = 0.08 * (hi - lo); lo -= pad; hi += pad;
    const X = (t) => 50 + (w - 60) * (1 - (tNow - t) / windowS);
    const Y = (v) => p.y0 + ph - 6 - (ph - 12) * (v - lo) / (hi - lo);
    ctx.strokeStyle = '#30333d'; ctx.beginPath(); ctx.moveTo(50, p.y0 + ph - 0.5); ctx.lineTo(w, p.y0 + ph - 0.5); ctx.stroke();
    ctx.fillStyle = '#9aa0ad'; ctx.font = '11px sans-serif';
    ctx.fillText(`${hi.toPrecision(3)}`, 4, p.y0 + 14); ctx.fillText(`${lo.toPrecision(3)}`, 4, p.y0 + ph - 6);
    ctx.fillText(p.unit, 4, p.y0 + ph / 2 + 4);
    p.idx.forEach((i, k) => {
      ctx.strokeStyle = traceColors[i]; ctx.lineWidth = 1.5; ctx.beginPath();
      let started = false;
      for (const s of history) {
        const v = s.a[i];
        if (!Number.isFinite(v)) { started = false; continue; }
        if (!started) { ctx.moveTo(X(s.t), Y(v)); started = true; } else ctx.lineTo(X(s.t), Y(v));
      }
      ctx.stroke();
      ctx.fillStyle = traceColors[i]; ctx.fillText(traceNames[i], w - 120 + 38 * k, p.y0 + 14);
    });
  }
  ctx.fillStyle = '#9aa0ad'; ctx.fillText(`a over the last ${windowS} s (wire frame)`, 60, h - 6);
}
function onWireState(msg) {
  const t = (msg.timestamp?.sec ?? 0) + (msg.timestamp?.nsec ?? 0) * 1e-9;
  history.push({ t, a: (msg.a || []).map((v) => (v === null ? NaN : v)) });
  while (history.length > 1 && history[history.length - 1].t - history[0].t > windowS) history.shift();
  if (history.length > 5000) history.shift();
  chartDirty = true;
}

// ---- Foxglove WebSocket client ------------------------------------------------------------------
const decoder = new TextDecoder();
let channels = new Map();  // channel id → channel; subscription id = channel id
function connect() {
  const ws = new WebSocket(wsUrl, ['foxglove.websocket.v1']);
  ws.binaryType = 'arraybuffer';
  ws.onopen = () => { stats.connected = true; };
  ws.onclose = () => { stats.connected = false; channels = new Map(); setTimeout(connect, 1000); };
  ws.onerror = () => {};  // onclose follows and reconnects
  ws.onmessage = (ev) => {
    if (typeof ev.data === 'string') {
      const m = JSON.parse(ev.data);
      if (m.op === 'advertise') {
        const subs = [];
        for (const c of m.channels) {
          if (c.encoding !== 'json') continue;
          channels.set(c.id, c);
          subs.push({ id: c.id, channelId: c.id });
        }
        ws.send(JSON.stringify({ op: 'subscribe', subscriptions: subs }));
      }
      return;
    }
    const view = new DataView(ev.data);
    if (view.byteLength < 13 || view.getUint8(0) !== 1) return;
    const channel = channels.get(view.getUint32(1, true));
    if (!channel) return;
    stats.messages++;
    stats.byTopic[channel.topic] = (stats.byTopic[channel.topic] || 0) + 1;
    // A SceneUpdate replaces the previous one of its topic: only the newest of each topic is kept,
    // unparsed, and parsed when the next animation frame draws it.
    if (channel.schemaName === 'foxglove.SceneUpdate') pending.set(channel.topic, new Uint8Array(ev.data, 13));
    else if (channel.topic === '/wire/ft') onWireState(JSON.parse(decoder.decode(new Uint8Array(ev.data, 13))));
  };
}

// ---- legend, HUD and the animation loop ------------------------------------------------------
const legend = [['estimate', '#ff8000'], ['truth', '#1abf33'], ['markers', '#2659ff'], ['obstacles', '#8c8c99'],
  ['path', '#9933d9'], ['goal', '#ff3399'], ['force', '#e61a1a'], ['torque', '#f2d91a']];
document.getElementById('legend').innerHTML =
  legend.map(([n, c]) => `<span class="k" style="background:${c}"></span>${n}`).join('');
const statusEl = document.getElementById('status');
let fpsFrames = 0, fpsT0 = performance.now(), fpsShown = 0;
function animate() {
  requestAnimationFrame(animate);
  stats.frames++;
  const fresh = pending.size > 0 || chartDirty;
  if (controls) controls.update();  // dispatches 'change' (sceneDirty) if the camera moved
  const drawScene = pending.size > 0 || sceneDirty;
  for (const [topic, bytes] of pending) applySceneUpdate(topic, JSON.parse(decoder.decode(bytes)));
  pending.clear();
  sceneDirty = false;
  if (drawScene) renderer.render(scene, camera);  // the canvas keeps showing the last frame
  if (chartDirty && !document.body.classList.contains('nochart')) drawChart();
  chartDirty = false;
  if (fresh) { stats.framesWithNewData++; fpsFrames++; }
  const now = performance.now();
  if (now - fpsT0 >= 1000) { fpsShown = (1000 * fpsFrames) / (now - fpsT0); fpsFrames = 0; fpsT0 = now; }
  const status = `${stats.connected ? 'live' : 'connecting…'} · ${wsUrl} · ${fpsShown.toFixed(0)} updates/s`;
  if (status !== statusText) { statusText = status; statusEl.textContent = status; }
}
let statusText = '';
if (controls) controls.addEventListener('change', () => { sceneDirty = true; });
window.addEventListener('resize', resize);
resize();
connect();
animate();
