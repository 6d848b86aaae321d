// The plan viewer's script: draws the scene that pipeline/src/PlanViewer.cpp embedded as JSON (workcell,
// obstacles, map cells, tasks, tours' collision-free paths) and moves the tool along the sampled
// trajectory. Z is up; metres and seconds. Open with #t=SECONDS to start at that time.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

// The same palette as plan.svg (pipeline/src/PlanPicture.cpp), so both pictures of a plan agree.
const TOUR_COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#ff7f0e', '#9467bd', '#8c564b', '#e377c2', '#17becf', '#bcbd22', '#7f7f7f'];
const BACKGROUND = '#f3f4f6';
const TOOL_COLOUR = '#f0a020';

const plan = JSON.parse(document.getElementById('plan-scene').textContent);
// Thinner over an element's nail lines, so the nails and pass arrows under a path still show.
const PATH_RADIUS = (plan.lines || []).length ? 0.005 : 0.014;
const root = document.documentElement;
const tourColour = (tour) => TOUR_COLOURS[tour % TOUR_COLOURS.length];
const vec = (p) => new THREE.Vector3(p[0], p[1], p[2]);

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(window.devicePixelRatio || 1);
document.getElementById('view').appendChild(renderer.domElement);
const scene = new THREE.Scene();
scene.background = new THREE.Color(BACKGROUND);
scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8070, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(-0.4, -0.7, 1.0);
scene.add(sun);

const workspaceMin = vec(plan.workspace.min), workspaceMax = vec(plan.workspace.max);
const workspaceSize = new THREE.Vector3().subVectors(workspaceMax, workspaceMin);
const workspaceCentre = new THREE.Vector3().addVectors(workspaceMin, workspaceMax).multiplyScalar(0.5);

// A continued plan's obstacles that appeared since the plan it continues: red, like plan.svg.
const ADDED_MATERIAL = new THREE.MeshLambertMaterial({ color: 0xe06060, transparent: true, opacity: 0.8 });

// Obstacles grey by height like plan.svg: taller is darker.
function obstacleMaterial(top) {
  const share = Math.min(Math.max(top / Math.max(workspaceMax.z, 1e-9), 0), 1);
  const grey = (225 - 150 * share) / 255;
  return new THREE.MeshLambertMaterial({ color: new THREE.Color().setRGB(grey, grey, grey, THREE.SRGBColorSpace) });
}

function outlined(mesh, colour = 0x333333) {
  const edges = new THREE.LineSegments(new THREE.EdgesGeometry(mesh.geometry, 30), new THREE.LineBasicMaterial({ color: colour }));
  mesh.add(edges);
  return mesh;
}

function addWorkspace() {
  const box = new THREE.BoxGeometry(workspaceSize.x, workspaceSize.y, workspaceSize.z);
  const edges = new THREE.LineSegments(new THREE.EdgesGeometry(box), new THREE.LineBasicMaterial({ color: 0x555555 }));
  edges.position.copy(workspaceCentre);
  scene.add(edges);
  const floor = new THREE.Mesh(new THREE.PlaneGeometry(workspaceSize.x, workspaceSize.y),
    new THREE.MeshLambertMaterial({ color: 0xfbfbf7, side: THREE.DoubleSide }));
  floor.position.set(workspaceCentre.x, workspaceCentre.y, workspaceMin.z - 0.002);
  scene.add(floor);
}

function addObstacles() {
  for (const b of plan.boxes) {
    const min = vec(b.min), max = vec(b.max);
    const size = new THREE.Vector3().subVectors(max, min);
    const mesh = outlined(new THREE.Mesh(new THREE.BoxGeometry(size.x, size.y, size.z), b.added ? ADDED_MATERIAL : obstacleMaterial(max.z)),
      b.added ? 0xd00000 : 0x333333);
    mesh.position.addVectors(min, max).multiplyScalar(0.5);
    mesh.name = b.label;
    scene.add(mesh);
  }
  for (const c of plan.cylinders) {
    const height = c.z[1] - c.z[0];
    const geometry = new THREE.CylinderGeometry(c.radius, c.radius, height, 40).rotateX(Math.PI / 2);  // y-axis -> z-axis
    const mesh = outlined(new THREE.Mesh(geometry, c.added ? ADDED_MATERIAL : obstacleMaterial(c.z[1])), c.added ? 0xd00000 : 0x333333);
    mesh.position.set(c.centre[0], c.centre[1], 0.5 * (c.z[0] + c.z[1]));
    mesh.name = c.label;
    scene.add(mesh);
  }
  for (const m of plan.meshes || []) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', new THREE.Float32BufferAttribute(m.triangles, 3));
    geometry.computeVertexNormals();
    const material = obstacleMaterial(m.top);
    material.side = THREE.DoubleSide;  // CAD exports do not always face outwards
    const mesh = outlined(new THREE.Mesh(geometry, material), 0x333333);
    mesh.name = m.label;
    scene.add(mesh);
  }
  if (plan.voxels.length) {
    // One instanced cube per occupied map cell: thousands of cells stay one draw call.
    const cells = new THREE.InstancedMesh(new THREE.BoxGeometry(1, 1, 1), new THREE.MeshLambertMaterial(), plan.voxels.length);
    const place = new THREE.Matrix4(), colour = new THREE.Color();
    plan.voxels.forEach(([x, y, z, size], i) => {
      place.makeScale(size, size, size).setPosition(x, y, z);
      cells.setMatrixAt(i, place);
      const share = Math.min(Math.max((z - workspaceMin.z) / Math.max(workspaceSize.z, 1e-9), 0), 1);
      cells.setColorAt(i, colour.setHSL(0.58 - 0.5 * share, 0.35, 0.55, THREE.SRGBColorSpace));
    });
    scene.add(cells);
  }
}

function addTasks() {
  const dropLines = [];
  for (const t of plan.tasks) {
    const radius = 0.02 + 0.008 * Math.sqrt(Math.max(t.demand_nails, 0));
    // A continued plan also shows the work done before it (grey) and the tasks cancelled (red).
    const colour = t.state === 'done' ? '#bbbbbb' : t.state === 'cancelled' ? '#aa0000' : t.tours.length ? tourColour(t.tours[0]) : '#f5c542';
    const marker = new THREE.Mesh(new THREE.SphereGeometry(radius, 20, 12), new THREE.MeshLambertMaterial({ color: colour }));
    marker.position.copy(vec(t.position));
    marker.name = 'task ' + t.id;
    scene.add(marker);
    dropLines.push(vec(t.position), new THREE.Vector3(t.position[0], t.position[1], plan.travel_height_m));
  }
  scene.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(dropLines), new THREE.LineBasicMaterial({ color: 0x999999 })));
  const storage = outlined(new THREE.Mesh(new THREE.BoxGeometry(0.14, 0.14, 0.14), new THREE.MeshLambertMaterial({ color: 0x202020 })), 0x000000);
  storage.position.copy(vec(plan.storage));
  scene.add(storage);
}

// Each tour's travel polyline as thin unlit tubes (a WebGL line is one pixel wide whatever its
// width): one instanced cylinder per piece, one draw call per tour.
function addTourPaths() {
  const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 10);
  const up = new THREE.Vector3(0, 1, 0), place = new THREE.Matrix4(), turn = new THREE.Quaternion();
  plan.tours.forEach((tour, k) => {
    const pieces = Math.max(tour.path.length - 1, 0);
    if (!pieces) return;
    const tubes = new THREE.InstancedMesh(unitCylinder, new THREE.MeshBasicMaterial({ color: tourColour(k) }), pieces);
    for (let i = 0; i < pieces; ++i) {
      const a = vec(tour.path[i]), b = vec(tour.path[i + 1]);
      const along = new THREE.Vector3().subVectors(b, a);
      const length = along.length();
      turn.setFromUnitVectors(up, length > 0 ? along.normalize() : up);
      place.compose(a.add(b).multiplyScalar(0.5), turn, new THREE.Vector3(PATH_RADIUS, length, PATH_RADIUS));
      tubes.setMatrixAt(i, place);
    }
    tubes.name = 'tour ' + (k + 1);
    scene.add(tubes);
  });
}

// An element's members and boards on the table (plan.solids): drawn, not avoided, so translucent
// wood; the boards being nailed a little stronger.
const MEMBER_MATERIAL = new THREE.MeshLambertMaterial({ color: 0xc8a070, transparent: true, opacity: 0.55 });
const BOARD_MATERIAL = new THREE.MeshLambertMaterial({ color: 0xe6d3a3, transparent: true, opacity: 0.3, depthWrite: false });
const NAILED_BOARD_MATERIAL = new THREE.MeshLambertMaterial({ color: 0xe6c98a, transparent: true, opacity: 0.5, depthWrite: false });
function addSolids() {
  for (const s of plan.solids || []) {
    if (s.outline.length < 3) continue;
    const shape = new THREE.Shape(s.outline.map(([x, y]) => new THREE.Vector2(x, y)));
    const geometry = new THREE.ExtrudeGeometry(shape, { depth: Math.max(s.z[1] - s.z[0], 1e-4), bevelEnabled: false });
    const material = !s.board ? MEMBER_MATERIAL : s.highlighted ? NAILED_BOARD_MATERIAL : BOARD_MATERIAL;
    const mesh = outlined(new THREE.Mesh(geometry, material), s.board ? 0x8a7040 : 0x6a4a20);
    mesh.position.z = s.z[0];
    mesh.name = s.label;
    scene.add(mesh);
  }
}

// An element's nail lines (plan.lines): each nail a dot, yellow until its shot is done, then its
// tour's colour (setTime updates them); an arrow per pass in the direction nailed.
const REMAINING_NAIL = new THREE.Color('#f5c542');  // as a task not yet visited
const lineNails = [];  // [shot time, tour] per dot of nailDots
let nailDots = null;
function addLines() {
  const lines = plan.lines || [];
  const rails = [];
  for (const line of lines) {
    for (const n of line.nails) lineNails.push([n[3], n[4]]);
    const first = line.nails[0], last = line.nails[line.nails.length - 1];
    rails.push(new THREE.Vector3(first[0], first[1], first[2]), new THREE.Vector3(last[0], last[1], last[2]));
    for (const [from, to, tour] of line.passes) {
      const a = vec(line.nails[from]), b = vec(line.nails[to]);
      const along = new THREE.Vector3().subVectors(b, a);
      const length = along.length();
      if (length < 1e-6) continue;
      const head = Math.min(0.06, 0.4 * length);
      const arrow = new THREE.ArrowHelper(along.normalize(), a.setZ(a.z + 0.02), length, new THREE.Color(tourColour(tour)), head, 0.5 * head);
      arrow.name = 'pass of ' + line.label;
      scene.add(arrow);
    }
  }
  if (!lineNails.length) return;
  scene.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(rails), new THREE.LineBasicMaterial({ color: 0x777777 })));
  nailDots = new THREE.InstancedMesh(new THREE.SphereGeometry(0.018, 10, 6), new THREE.MeshBasicMaterial(), lineNails.length);
  const place = new THREE.Matrix4();
  let i = 0;
  for (const line of lines) for (const n of line.nails) nailDots.setMatrixAt(i++, place.makeTranslation(n[0], n[1], n[2] + 0.004));
  nailDots.name = 'nails';
  scene.add(nailDots);
}

// Colours the nails shot by `t`; returns how many.
function showNailsShot(t) {
  if (!nailDots) return 0;
  let shot = 0;
  const colour = new THREE.Color();
  lineNails.forEach(([time, tour], i) => {
    const done = time >= 0 && time <= t;
    shot += done;
    nailDots.setColorAt(i, done ? colour.set(tourColour(tour)) : REMAINING_NAIL);
  });
  nailDots.instanceColor.needsUpdate = true;
  return shot;
}

// The tool body above its tip (the tip is the trajectory's point), as the workcell describes it.
function makeTool() {
  const t = plan.tool;
  const geometry = t.shape === 'cylinder'
    ? new THREE.CylinderGeometry(t.radius_m, t.radius_m, t.height_m, 32).rotateX(Math.PI / 2)
    : new THREE.BoxGeometry(t.size_m[0], t.size_m[1], t.size_m[2]);
  const height = t.shape === 'cylinder' ? t.height_m : t.size_m[2];
  geometry.translate(0, 0, height / 2);
  const tool = outlined(new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ color: TOOL_COLOUR })), 0x6a4000);
  const tip = new THREE.Mesh(new THREE.SphereGeometry(0.015, 12, 8), new THREE.MeshBasicMaterial({ color: 0xc00000 }));
  tool.add(tip);
  tool.name = 'tool';
  scene.add(tool);
  return tool;
}

addWorkspace();
addObstacles();
addTasks();
addSolids();
addLines();
addTourPaths();
const tool = makeTool();

// What the camera frames: the workspace, or an element's plan's table with the element, its
// storage and the tours' paths on it (a long table would leave the element a speck).
function framedBox() {
  if (!(plan.solids || []).length) return [workspaceMin, workspaceMax];
  const box = new THREE.Box3();
  for (const s of plan.solids) for (const [x, y] of s.outline) box.expandByPoint(new THREE.Vector3(x, y, s.z[1]));
  box.expandByPoint(vec(plan.storage));
  for (const tour of plan.tours) for (const p of tour.path) box.expandByPoint(vec(p));
  box.expandByPoint(new THREE.Vector3(box.min.x, box.min.y, workspaceMin.z));
  return [box.min, box.max];
}

// Camera: from the front left, above, just far enough that all eight corners of what it frames are in view.
const camera = new THREE.PerspectiveCamera(40, window.innerWidth / Math.max(window.innerHeight, 1), 0.01, 1000);
camera.up.set(0, 0, 1);
const [frameMin, frameMax] = framedBox();
const frameCentre = new THREE.Vector3().addVectors(frameMin, frameMax).multiplyScalar(0.5);
function fitCamera() {
  const back = new THREE.Vector3(-0.35, -0.85, 0.75).normalize();  // from the target towards the camera
  const right = new THREE.Vector3().crossVectors(camera.up, back).normalize();
  const up = new THREE.Vector3().crossVectors(back, right);
  const tanV = Math.tan(THREE.MathUtils.degToRad(camera.fov / 2)), tanH = tanV * camera.aspect;
  let distance = 0;
  for (const x of [frameMin.x, frameMax.x]) for (const y of [frameMin.y, frameMax.y]) for (const z of [frameMin.z, frameMax.z]) {
    const corner = new THREE.Vector3(x, y, z).sub(frameCentre);
    const towards = corner.dot(back);
    distance = Math.max(distance, towards + Math.abs(corner.dot(right)) / tanH, towards + Math.abs(corner.dot(up)) / tanV);
  }
  camera.position.copy(frameCentre).addScaledVector(back, 1.15 * distance);
  camera.lookAt(frameCentre);
}
fitCamera();
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(frameCentre);
controls.update();

// --- time: samples are [t, x, y, z, kind, task, tour]; the tool moves linearly between them.
const samples = plan.trajectory.samples;
const kinds = plan.trajectory.kinds;
const duration = plan.trajectory.duration_s;
const slider = document.getElementById('time');
const readout = document.getElementById('readout');
const playButton = document.getElementById('play');
const speedSelect = document.getElementById('speed');
slider.max = String(duration);
let now = 0, playing = false, lastFrame = null, animation = 0;  // animation: the pending frame request

function sampleBefore(t) {  // the last sample at or before t
  let lo = 0, hi = samples.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (samples[mid][0] <= t) lo = mid; else hi = mid - 1;
  }
  return lo;
}

function describe(sample) {
  const kind = kinds[sample[4]], node = sample[5] === 0 ? 'storage' : 'task ' + sample[5], tour = 'tour ' + (sample[6] + 1);
  const what = { travel: 'travel to ' + node, approach: 'approach ' + node, retract: 'retract from ' + node,
                 nail: 'nail at ' + node, pass: 'pass along ' + node, refill: 'refill at storage' }[kind] || kind + ' ' + node;
  return what + ', ' + tour;
}

function setTime(t) {
  now = Math.min(Math.max(t, 0), duration);
  const i = sampleBefore(now);
  const a = samples[i], b = samples[Math.min(i + 1, samples.length - 1)];
  const share = b[0] > a[0] ? (now - a[0]) / (b[0] - a[0]) : 0;
  tool.position.set(a[1] + share * (b[1] - a[1]), a[2] + share * (b[2] - a[2]), a[3] + share * (b[3] - a[3]));
  slider.value = String(now);
  readout.textContent = 't ' + now.toFixed(1) + ' / ' + duration.toFixed(1) + ' s · ' + describe(a);
  readout.dataset.segment = kinds[a[4]];
  readout.dataset.task = String(a[5]);
  readout.dataset.tour = String(a[6]);
  if (nailDots) {
    const shot = showNailsShot(now);
    readout.textContent += ' · ' + shot + ' / ' + lineNails.length + ' nails set';
    readout.dataset.nailsSet = String(shot);
  }
}

function render() { renderer.render(scene, camera); }

function resize() {
  const width = window.innerWidth, height = window.innerHeight;
  renderer.setSize(width, height);
  camera.aspect = width / Math.max(height, 1);
  camera.updateProjectionMatrix();
  render();
}

function frame(stamp) {
  if (!playing) return;
  if (lastFrame !== null) setTime(now + (stamp - lastFrame) / 1000 * Number(speedSelect.value));
  lastFrame = stamp;
  render();
  if (now >= duration) setPlaying(false);
  else animation = requestAnimationFrame(frame);
}

function setPlaying(on) {
  cancelAnimationFrame(animation);  // a quick pause-play must not leave two frame loops running
  playing = on;
  playButton.textContent = on ? 'pause' : 'play';
  if (on) {
    if (now >= duration) setTime(0);
    lastFrame = null;
    animation = requestAnimationFrame(frame);
  }
}

slider.addEventListener('input', () => { setPlaying(false); setTime(Number(slider.value)); render(); });
playButton.addEventListener('click', () => setPlaying(!playing));
window.addEventListener('keydown', (e) => {
  // A focused control handles space itself (the play button clicks): toggling here too would undo it.
  if (e.code === 'Space' && !['BUTTON', 'SELECT', 'INPUT'].includes(e.target.tagName)) { e.preventDefault(); setPlaying(!playing); }
});
controls.addEventListener('change', render);
window.addEventListener('resize', resize);

function fillLegend() {
  const legend = document.getElementById('legend');
  const title = document.createElement('h1');
  title.textContent = plan.title;
  legend.appendChild(title);
  const list = document.createElement('ul');
  plan.tours.forEach((tour, k) => {
    const item = document.createElement('li');
    const chip = document.createElement('span');
    chip.className = 'chip';
    chip.style.background = tourColour(k);
    item.append(chip, 'tour ' + (k + 1) + ': ' + tour.nails + ' nails');
    list.appendChild(item);
  });
  legend.appendChild(list);
  for (const line of plan.legend) {
    const note = document.createElement('div');
    note.textContent = line;
    legend.appendChild(note);
  }
  const help = document.createElement('div');
  help.className = 'note';
  help.textContent = 'drag: orbit · right-drag: pan · wheel: zoom · orange: tool';
  legend.appendChild(help);
}

fillLegend();
const startAt = Number((new URLSearchParams(location.hash.slice(1))).get('t'));
setTime(Number.isFinite(startAt) ? startAt : 0);
resize();
// Ready once a frame has been drawn; the counts say what the page built from the scene.
requestAnimationFrame(() => {
  root.dataset.tours = String(plan.tours.length);
  root.dataset.samples = String(samples.length);
  root.dataset.voxels = String(plan.voxels.length);
  root.dataset.obstacles = String(plan.boxes.length + plan.cylinders.length + (plan.meshes || []).length);
  root.dataset.solids = String((plan.solids || []).length);
  root.dataset.lines = String((plan.lines || []).length);
  root.dataset.nails = String(lineNails.length);
  root.dataset.viewerState = 'ready';
});
