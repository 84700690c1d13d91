// The 3-D replay of an rbd report (crates/sim/src/report/, docs/report.md).
//
// The page's JSON (#scene) holds the robot's shapes in its body frames and, per run, the world
// pose of every body at each replayed frame (base64 Float32Array: per frame and body, position
// x y z then quaternion x y z w). This script builds one robot per run with three.js, moves
// them to the poses of the current instant, draws the desired path and each tip's trace, and
// moves a time cursor over the figures' time panels. World z is up, as in the URDF.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/OrbitControls.js';
import { STLLoader } from 'three/addons/STLLoader.js';
import { OBJLoader } from 'three/addons/OBJLoader.js';

const data = JSON.parse(document.getElementById('scene').textContent);
const GREY = [0.72, 0.74, 0.78, 1];
const TRANSLUCENT = 0.28;

function bytes(base64) {
  const text = atob(base64);
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) out[i] = text.charCodeAt(i);
  return out;
}
const floats = (base64) => new Float32Array(bytes(base64).buffer);

const runs = data.runs.map((run) => ({
  ...run, times: floats(run.times), poses: floats(run.poses), tip: floats(run.tip), visible: true,
}));
const duration = Math.max(data.duration, ...runs.map((r) => (r.frames ? r.times[r.frames - 1] : 0)));

// --- the scene: renderer, camera, lights, floor grid --------------------------------------
const viewer = document.getElementById('viewer');
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setSize(viewer.clientWidth, viewer.clientHeight);
viewer.appendChild(renderer.domElement);
const world = new THREE.Scene();
world.background = new THREE.Color(0xf3f4f6);
world.add(new THREE.HemisphereLight(0xffffff, 0x8090a0, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(3, -4, 6);
world.add(sun);

// the extent of what the completed runs reach (a diverged run may fly far before it stops),
// for the camera, the grid and the capsule radius
const box = new THREE.Box3();
const completed = runs.filter((r) => r.status === 'completed');
for (const run of completed.length ? completed : runs) {
  for (let k = 0; k < run.poses.length; k += 7) {
    box.expandByPoint(new THREE.Vector3(run.poses[k], run.poses[k + 1], run.poses[k + 2]));
  }
  for (let k = 0; k < run.tip.length; k += 3) {
    box.expandByPoint(new THREE.Vector3(run.tip[k], run.tip[k + 1], run.tip[k + 2]));
  }
}
for (const p of data.desired) box.expandByPoint(new THREE.Vector3(...p));
if (box.isEmpty()) box.expandByPoint(new THREE.Vector3(0, 0, 0));
const center = box.getCenter(new THREE.Vector3());
const size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.2);
const radius = Math.min(Math.max(size * 0.018, 0.008), 0.08);

const cells = Math.ceil(size * 1.5);
const grid = new THREE.GridHelper(cells, cells * 4, 0xb0b4bc, 0xd8dbe0);
grid.rotation.x = Math.PI / 2; // GridHelper lies in x-z; the floor here is x-y
grid.position.set(center.x, center.y, Math.min(box.min.z, 0));
world.add(grid);

const camera = new THREE.PerspectiveCamera(40, viewer.clientWidth / viewer.clientHeight, size / 500, size * 50);
camera.up.set(0, 0, 1);
camera.position.copy(center).add(new THREE.Vector3(0.6, -1.1, 0.75).multiplyScalar(size));
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(center);
controls.update();

// --- the robot: shapes and capsules on one group per body -----------------------------------
// a mesh file without normals is shaded from its faces
function withNormals(geometry) {
  if (!geometry.getAttribute('normal')) geometry.computeVertexNormals();
  return geometry;
}
const meshes = data.meshes.map((mesh) => {
  const raw = bytes(mesh.data);
  if (mesh.format === 'stl') return withNormals(new STLLoader().parse(raw.buffer));
  // an OBJ's groups as a list of geometries; its materials are the URDF's
  const geometries = [];
  new OBJLoader().parse(new TextDecoder().decode(raw)).traverse((o) => {
    if (o.isMesh) geometries.push(withNormals(o.geometry));
  });
  return geometries;
});

function shapeGeometries(shape) {
  const [a, b, c] = shape.size;
  switch (shape.kind) {
    case 'box': return [new THREE.BoxGeometry(a, b, c)];
    case 'sphere': return [new THREE.SphereGeometry(a, 24, 16)];
    case 'cylinder': return [new THREE.CylinderGeometry(a, a, b, 24).rotateX(Math.PI / 2)];
    default: {
      const mesh = meshes[shape.mesh];
      return Array.isArray(mesh) ? mesh : [mesh];
    }
  }
}

// a capsule from `from` to `to` (a sphere when they coincide); three.js capsules run along y
function capsule(from, to) {
  const a = new THREE.Vector3(...from);
  const b = new THREE.Vector3(...to);
  const length = a.distanceTo(b);
  if (length < 1e-9) return new THREE.SphereGeometry(radius * 1.4, 16, 12).translate(...from);
  const geometry = new THREE.CapsuleGeometry(radius, length, 4, 12);
  const turn = new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 1, 0), b.clone().sub(a).normalize());
  const middle = a.clone().add(b).multiplyScalar(0.5);
  return geometry.applyQuaternion(turn).translate(middle.x, middle.y, middle.z);
}

function makeRobot(run) {
  const bodies = [];
  const parts = []; // [mesh, the URDF colour]
  for (let b = 0; b < data.bodies; b++) {
    const group = new THREE.Group();
    world.add(group);
    bodies.push(group);
  }
  for (const shape of data.shapes) {
    const holder = new THREE.Group();
    holder.position.set(...shape.position);
    holder.quaternion.set(...shape.quaternion);
    holder.scale.set(...shape.scale);
    for (const geometry of shapeGeometries(shape)) {
      const mesh = new THREE.Mesh(geometry, new THREE.MeshStandardMaterial());
      holder.add(mesh);
      parts.push([mesh, shape.rgba || GREY]);
    }
    bodies[shape.body].add(holder);
  }
  for (const segment of data.segments) {
    const mesh = new THREE.Mesh(capsule(segment.from, segment.to), new THREE.MeshStandardMaterial());
    bodies[segment.body].add(mesh);
    parts.push([mesh, null]);
  }
  // the tip's trace, drawn up to the current frame
  const points = new THREE.BufferGeometry();
  points.setAttribute('position', new THREE.BufferAttribute(run.tip, 3));
  const trace = new THREE.Line(points, new THREE.LineBasicMaterial({ color: run.color }));
  world.add(trace);
  return { bodies, parts, trace };
}

// the solid robot in its URDF colours (capsules in its method's colour), the others translucent
// in their method's colour
function style(run, solid) {
  for (const [mesh, rgba] of run.robot.parts) {
    const m = mesh.material;
    if (solid && rgba) m.color.setRGB(rgba[0], rgba[1], rgba[2], THREE.SRGBColorSpace);
    else m.color.set(run.color);
    m.transparent = !solid || (rgba !== null && rgba[3] < 1);
    m.opacity = solid ? (rgba ? rgba[3] : 1) : TRANSLUCENT;
    m.depthWrite = solid;
    m.needsUpdate = true;
  }
}

if (data.desired.length > 1) {
  const geometry = new THREE.BufferGeometry().setFromPoints(data.desired.map((p) => new THREE.Vector3(...p)));
  const path = new THREE.Line(geometry, new THREE.LineDashedMaterial({ color: 0x333333, dashSize: size / 80, gapSize: size / 120 }));
  path.computeLineDistances();
  world.add(path);
}
for (const run of runs) run.robot = makeRobot(run);
let solid = runs.findIndex((r) => r.status === 'completed');
if (solid < 0) solid = 0;

// --- time: the instant shown, the controls, the cursor on the figures ------------------------
const ui = {
  play: document.getElementById('play'),
  time: document.getElementById('time'),
  clock: document.getElementById('clock'),
  speed: document.getElementById('speed'),
};
ui.time.max = String(duration);
let t = 0;
let playing = true;

// the last frame at or before t
function frameAt(run, time) {
  let lo = 0;
  let hi = run.frames - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (run.times[mid] <= time) lo = mid; else hi = mid - 1;
  }
  return lo;
}

const cursors = [];
for (const figure of document.querySelectorAll('figure.plot')) {
  const svg = figure.querySelector('svg');
  const axes = JSON.parse(figure.dataset.axes || '[]');
  for (const axis of axes) {
    const line = document.createElementNS('http://www.w3.org/2000/svg', 'line');
    line.setAttribute('y1', axis.y0);
    line.setAttribute('y2', axis.y1);
    line.setAttribute('class', 'cursor');
    svg.appendChild(line);
    cursors.push([line, axis]);
  }
  // a click on a time panel shows that instant
  svg.addEventListener('click', (event) => {
    const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(svg.getScreenCTM().inverse());
    const axis = axes.find((a) => p.x >= a.x0 && p.x <= a.x1 && p.y >= a.y0 && p.y <= a.y1);
    if (axis) {
      setPlaying(false);
      show((p.x - axis.x0) / (axis.x1 - axis.x0) * axis.t_end);
    }
  });
}

function show(time) {
  t = Math.min(Math.max(time, 0), duration);
  for (const run of runs) {
    const visible = run.visible && run.frames > 0;
    run.robot.trace.visible = visible;
    for (const body of run.robot.bodies) body.visible = visible;
    if (!visible) continue;
    const frame = frameAt(run, t);
    const base = frame * data.bodies * 7;
    run.robot.bodies.forEach((body, b) => {
      const k = base + b * 7;
      body.position.set(run.poses[k], run.poses[k + 1], run.poses[k + 2]);
      body.quaternion.set(run.poses[k + 3], run.poses[k + 4], run.poses[k + 5], run.poses[k + 6]);
    });
    run.robot.trace.geometry.setDrawRange(0, frame + 1);
  }
  ui.time.value = String(t);
  ui.clock.textContent = `${t.toFixed(3)} s`;
  for (const [line, axis] of cursors) {
    const x = axis.x0 + Math.min(t / axis.t_end, 1) * (axis.x1 - axis.x0);
    line.setAttribute('x1', x);
    line.setAttribute('x2', x);
  }
  renderer.render(world, camera);
}

// while playing, one step per display frame; paused, the page is idle (it draws on input)
let last = 0;
let ticking = false;
function tick(now) {
  if (!playing) {
    ticking = false;
    return;
  }
  const dt = last ? Math.min((now - last) / 1000, 0.1) : 0;
  last = now;
  let next = t + dt * Number(ui.speed.value);
  if (next > duration) next = 0; // loop
  show(next);
  requestAnimationFrame(tick);
}

function setPlaying(on) {
  playing = on;
  ui.play.textContent = on ? 'pause' : 'play';
  if (on && !ticking) {
    ticking = true;
    last = 0;
    requestAnimationFrame(tick);
  }
}

ui.play.addEventListener('click', () => {
  if (!playing && t >= duration) t = 0;
  setPlaying(!playing);
});
ui.time.addEventListener('input', () => {
  setPlaying(false);
  show(Number(ui.time.value));
});
document.addEventListener('keydown', (event) => {
  if (event.code === 'Space' && event.target === document.body) {
    event.preventDefault();
    ui.play.click();
  }
});
controls.addEventListener('change', () => renderer.render(world, camera));
window.addEventListener('resize', () => {
  camera.aspect = viewer.clientWidth / viewer.clientHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(viewer.clientWidth, viewer.clientHeight);
  renderer.render(world, camera);
});

// one row per method: shown or not, and which one is drawn solid
const list = document.getElementById('methods');
runs.forEach((run, i) => {
  const row = document.createElement('label');
  row.className = 'method';
  row.innerHTML = `<input type="checkbox" checked> <span class="swatch" style="background:${run.color}"></span>`
    + `<span class="name"></span> <input type="radio" name="solid" title="draw solid"> solid`;
  row.querySelector('.name').textContent = `${run.method} (${run.status})`;
  const [visible, radio] = row.querySelectorAll('input');
  radio.checked = i === solid;
  visible.addEventListener('change', () => { run.visible = visible.checked; show(t); });
  radio.addEventListener('change', () => {
    solid = i;
    runs.forEach((r, j) => style(r, j === solid));
    show(t);
  });
  list.appendChild(row);
  style(run, i === solid);
});

// #t=SECONDS shows that instant; &paused holds it there
function fromFragment() {
  const params = new URLSearchParams(window.location.hash.slice(1));
  if (params.has('t')) show(Number(params.get('t')) || 0);
  setPlaying(!params.has('paused'));
}
window.addEventListener('hashchange', fromFragment);
fromFragment();
show(t);

const frames = runs.reduce((n, r) => n + r.frames, 0);
window.reportStatus(`ok: ${runs.length} runs, ${frames} frames, ${data.shapes.length} shapes, `
  + `${data.segments.length} capsules, t=${t.toFixed(3)}${playing ? '' : ' paused'}`);
