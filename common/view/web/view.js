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
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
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
}

function color(c) {
  const col = new THREE.Color();
  col.setRGB(c?.r ?? 1, c?.g ?? 1, c?.b ?? 1, THREE.SRGBColorSpace);
  return col;
}
function material(c, lit) {
  const opts = { color: color(c), transparent: (c?.a ?? 1) < 1, opacity: c?.a ?? 1 };
  if (opts.transparent) opts.depthWrite = false;
  return lit ? new THREE.MeshLambertMaterial(opts) : new THREE.MeshBasicMaterial(opts);
}
function applyPose(obj, pose) {
  const p = pose?.position, q = pose?.orientation;
  if (p) obj.position.set(p.x, p.y, p.z);
  if (q) obj.quaternion.set(q.x, q.y, q.z, q.w).normalize();
}

// A polyline as a three.js curve (linear between points, by arc length), for TubeGeometry.
class Polyline extends THREE.Curve {
  constructor(points) {
    super();
    this.points = points;
    this.cum = [0];
    for (let i = 1; i < points.length; i++) this.cum.push(this.cum[i - 1] + points[i].distanceTo(points[i - 1]));
  }
  getPoint(t, target = new THREE.Vector3()) {
    const total = this.cum[this.cum.length - 1];
    const s = Math.min(Math.max(t, 0), 1) * total;
    let i = 1;
    while (i < this.cum.length - 1 && this.cum[i] < s) i++;
    const seg = this.cum[i] - this.cum[i - 1];
    const u = seg > 0 ? (s - this.cum[i - 1]) / seg : 0;
    return target.copy(this.points[i - 1]).lerp(this.points[i], u);
  }
}

function lineObject(line) {
  const pts = (line.points || []).map((p) => new THREE.Vector3(p.x, p.y, p.z));
  if (pts.length < 2) return null;
  const curve = new Polyline(pts);
  const radius = Math.max((line.thickness || 0.004) / 2, 1e-4);
  const geom = new THREE.TubeGeometry(curve, Math.min(4 * pts.length, 1024), radius, 8, false);
  const mesh = new THREE.Mesh(geom, material(line.color, false));
  applyPose(mesh, line.pose);
  return mesh;
}

function arrowObject(a) {
  const group = new THREE.Group();
  const m = material(a.color, false);
  const shaft = new THREE.CylinderGeometry(a.shaft_diameter / 2, a.shaft_diameter / 2, a.shaft_length, 12);
  shaft.rotateZ(-Math.PI / 2);
  shaft.translate(a.shaft_length / 2, 0, 0);
  const head = new THREE.ConeGeometry(a.head_diameter / 2, a.head_length, 16);
  head.rotateZ(-Math.PI / 2);
  head.translate(a.shaft_length + a.head_length / 2, 0, 0);
  group.add(new THREE.Mesh(shaft, m), new THREE.Mesh(head, m));
  applyPose(group, a.pose);
  return group;
}

function entityObject(e) {
  const g = new THREE.Group();
  for (const l of e.lines || []) { const o = lineObject(l); if (o) g.add(o); }
  for (const s of e.spheres || []) {
    const o = new THREE.Mesh(new THREE.SphereGeometry(0.5, 16, 12), material(s.color, true));
    applyPose(o, s.pose); o.scale.set(s.size.x, s.size.y, s.size.z); g.add(o);
  }
  for (const c of e.cubes || []) {
    const o = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), material(c.color, true));
    applyPose(o, c.pose); o.scale.set(c.size.x, c.size.y, c.size.z); g.add(o);
  }
  for (const c of e.cylinders || []) {
    const geom = new THREE.CylinderGeometry(0.5 * (c.top_scale ?? 1), 0.5 * (c.bottom_scale ?? 1), 1, 24);
    geom.rotateX(Math.PI / 2);  // three's cylinders stand on y, Foxglove's on z
    const o = new THREE.Mesh(geom, material(c.color, true));
    applyPose(o, c.pose); o.scale.set(c.size.x, c.size.y, c.size.z); g.add(o);
  }
  for (const a of e.arrows || []) g.add(arrowObject(a));
  return g;
}

function dispose(obj) {
  obj.traverse((o) => { if (o.geometry) o.geometry.dispose(); if (o.material) o.material.dispose(); });
}

// Entities per topic; every SceneUpdate of ftwire replaces what it names, so only the newest
// pending update of each topic is applied per animation frame.
const entities = new Map();  // topic → Map(id → Object3D)
const pending = new Map();   // topic → newest SceneUpdate not yet drawn
function applySceneUpdate(topic, msg) {
  if (!entities.has(topic)) entities.set(topic, new Map());
  const mine = entities.get(topic);
  const remove = (id) => { const o = mine.get(id); if (o) { scene.remove(o); dispose(o); mine.delete(id); } };
  for (const d of msg.deletions || []) {
    if (d.type === 1) for (const id of [...mine.keys()]) remove(id);
    else remove(d.id);
  }
  for (const e of msg.entities || []) {
    remove(e.id);
    const o = entityObject(e);
    mine.set(e.id, o);
    scene.add(o);
    if (!framed && !fixed && topic === '/wire/shape') frameOn(o);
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
const chartCtx = chart.getContext('2d');
const history = [];  // {t (s), a[6]}
const windowS = 10;
let chartDirty = true;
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
    const msg = JSON.parse(decoder.decode(new Uint8Array(ev.data, 13)));
    stats.messages++;
    stats.byTopic[channel.topic] = (stats.byTopic[channel.topic] || 0) + 1;
    if (channel.schemaName === 'foxglove.SceneUpdate') pending.set(channel.topic, msg);
    else if (channel.topic === '/wire/ft') onWireState(msg);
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
  for (const [topic, msg] of pending) applySceneUpdate(topic, msg);
  pending.clear();
  if (controls) controls.update();
  renderer.render(scene, camera);
  if (chartDirty && !document.body.classList.contains('nochart')) drawChart();
  chartDirty = false;
  if (fresh) { stats.framesWithNewData++; fpsFrames++; }
  const now = performance.now();
  if (now - fpsT0 >= 1000) { fpsShown = (1000 * fpsFrames) / (now - fpsT0); fpsFrames = 0; fpsT0 = now; }
  statusEl.textContent = `${stats.connected ? 'live' : 'connecting…'} · ${wsUrl} · ${fpsShown.toFixed(0)} updates/s`;
}
window.addEventListener('resize', resize);
resize();
connect();
animate();
