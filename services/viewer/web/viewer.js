// The viewer's page: the messages of services/viewer (viewer_json.hpp) drawn with three.js, z up,
// metres. window.mcViewer.info() gives what is shown as data (for the tests and the benchmark).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { mergeGeometries } from 'three/addons/utils/BufferGeometryUtils.js';
import URDFLoader from 'urdf-loader';

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

const FORCE_SCALE = 0.001;  // [m/N]: 100 N is a 10 cm arrow

// ---------------------------------------------------------------- scene graph
const view = document.getElementById('view');
// No MSAA: without a GPU (SwiftShader) it costs most of the frame; the lines stay readable.
const renderer = new THREE.WebGLRenderer({ antialias: false });
// Without a GPU (a software rasteriser such as SwiftShader) the frame is filled at half the
// resolution and scaled up: a quarter of the pixels, the frame rate of a live robot kept.
const gl = renderer.getContext();
const info = gl.getExtension('WEBGL_debug_renderer_info');
const glRenderer = info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
const software = /swiftshader|llvmpipe|software/i.test(glRenderer);
renderer.setPixelRatio(software ? 0.5 : window.devicePixelRatio);
view.appendChild(renderer.domElement);
const world = new THREE.Scene();
world.background = new THREE.Color(0x20242a);
const camera = new THREE.PerspectiveCamera(50, 1, 0.02, 200);
camera.position.set(-2.2, -2.6, 2.0);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.set(0.8, 0, 0.6);
controls.update();
world.add(new THREE.HemisphereLight(0xffffff, 0x404040, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.4);
sun.position.set(2, -3, 5);
world.add(sun);
const grid = new THREE.GridHelper(10, 20, 0x555555, 0x383838);
grid.rotation.x = Math.PI / 2;
world.add(grid);

// One group per layer, each with its toggle.
const layers = {};
const layerPanel = document.getElementById('layers');
for (const [name, label, on] of [['robot', 'robot', true], ['com', 'CoM and its ground projection', true],
  ['forces', 'contact forces', true], ['cones', 'friction cones', false], ['scene', 'scene', true],
  ['depth', 'depth camera points', true], ['surfaces', 'support surfaces', true], ['obstacles', 'obstacles', true], ['footsteps', 'footsteps', true],
  ['plan', 'planned CoM path and contacts', true], ['ghost', 'stance ghost', true]]) {
  const group = new THREE.Group();
  group.name = name;
  group.visible = on;
  world.add(group);
  layers[name] = group;
  const box = document.createElement('label');
  box.innerHTML = `<input type="checkbox" ${on ? 'checked' : ''} data-layer="${name}"> ${label}`;
  box.querySelector('input').addEventListener('change', (e) => { group.visible = e.target.checked; });
  layerPanel.appendChild(box);
}

function clear(group) {
  for (const child of [...group.children]) {
    group.remove(child);
    child.traverse((o) => { if (o.geometry) o.geometry.dispose(); });
  }
}
const colourOf = (id) => new THREE.Color().setHSL((id * 0.618034) % 1, 0.65, 0.55);
const v3 = (a) => new THREE.Vector3(a[0], a[1], a[2]);
const quat = (q) => new THREE.Quaternion(q[1], q[2], q[3], q[0]);  // (w, x, y, z) -> three's (x, y, z, w)
function place(object, p, q) {
  object.position.copy(v3(p));
  object.quaternion.copy(quat(q));
  return object;
}

// Static geometry merged into one draw call per layer and kind (a software rasteriser pays per
// draw): parts of {geometry, matrix, colour} to one geometry with vertex colours.
function merged(parts) {
  const list = parts.map(({ geometry, matrix, colour }) => {
    let g = geometry.index ? geometry.toNonIndexed() : geometry.clone();
    for (const name of Object.keys(g.attributes)) if (name !== 'position' && name !== 'normal') g.deleteAttribute(name);
    if (!g.attributes.normal) g.computeVertexNormals();
    g.applyMatrix4(matrix);
    const c = new Float32Array(g.attributes.position.count * 3);
    for (let i = 0; i < c.length; i += 3) { c[i] = colour.r; c[i + 1] = colour.g; c[i + 2] = colour.b; }
    g.setAttribute('color', new THREE.BufferAttribute(c, 3));
    return g;
  });
  return list.length ? mergeGeometries(list, false) : null;
}
// Line loops (arrays of points) to one set of segments with vertex colours.
function mergedLoops(loops) {
  const p = [], c = [];
  for (const { points, colour } of loops) {
    for (let k = 0; k < points.length; ++k) {
      const a = points[k], b = points[(k + 1) % points.length];
      p.push(a.x, a.y, a.z, b.x, b.y, b.z);
      c.push(colour.r, colour.g, colour.b, colour.r, colour.g, colour.b);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(p, 3));
  g.setAttribute('color', new THREE.Float32BufferAttribute(c, 3));
  return g;
}
const matrixOf = (p, q) => new THREE.Matrix4().compose(v3(p), quat(q), new THREE.Vector3(1, 1, 1));

// ---------------------------------------------------------------- state of the page
const shown = {
  connected: false, robot: null, links: 0, joints: 0, jointNames: [], shapes: 0, surfaces: 0, surfaceIds: [],
  voxels: 0, depthPoints: 0, footsteps: 0, planPoints: 0, stances: 0, statesApplied: 0, lastUtime: 0, base: null, com: null,
  contacts: 0, mode: '', services: [], latencies: [], frames: 0, fps: 0, stateBytes: 0, bytesSince: 0,
  stateBytesPerS: 0, layerMessages: 0, connections: 0, received: {}, playback: null,
};
let pendingState = null;
let plan = null;
let ghost = null;  // the robot posed at a stance of the plan, never drawn itself
let ghostMesh = null, ghostStance = null;
const ghostColour = new THREE.Color(0x6fb6ff);

// ---------------------------------------------------------------- messages
const handlers = {
  model(m) {
    clear(layers.robot);
    clear(layers.ghost);
    const robot = new URDFLoader().parse(m.urdf);
    robot.traverse((o) => {
      if (o.isMesh) o.material = new THREE.MeshLambertMaterial({ color: 0xb8bec8 });
    });
    layers.robot.add(robot);
    shown.robot = robot;
    shown.base = null;  // until a state has posed this robot
    shown.statesApplied = 0;
    shown.links = Object.keys(robot.links).length;
    shown.joints = Object.values(robot.joints).filter((j) => j.jointType !== 'fixed').length;
    ghost = robot.clone();
    ghostStance = null;
    ghostMesh = null;
  },
  joint_names(m) { shown.jointNames = m.names; },
  state(m) { pendingState = m; },
  scene(m) {
    clear(layers.scene);
    const grey = new THREE.Color(0x8a8f98), dark = new THREE.Color(0x30343a);
    const solids = [], edges = [];
    for (const s of m.shapes) {
      let g;
      if (s.type === 'box') g = new THREE.BoxGeometry(s.size[0], s.size[1], s.size[2]);
      else if (s.type === 'cylinder') g = new THREE.CylinderGeometry(s.size[0], s.size[0], s.size[2], 32).rotateX(Math.PI / 2);
      else g = new THREE.SphereGeometry(s.size[0], 24, 16);
      const matrix = matrixOf(s.p, s.q);
      solids.push({ geometry: g, matrix, colour: grey });
      edges.push({ geometry: new THREE.EdgesGeometry(g), matrix });
    }
    const solid = merged(solids);
    if (solid) layers.scene.add(new THREE.Mesh(solid, new THREE.MeshLambertMaterial({ vertexColors: true })));
    const lines = [];
    for (const { geometry, matrix } of edges) {
      const pos = geometry.attributes.position;
      for (let i = 0; i < pos.count; ++i) lines.push(new THREE.Vector3().fromBufferAttribute(pos, i).applyMatrix4(matrix));
    }
    if (lines.length) {
      layers.scene.add(new THREE.LineSegments(new THREE.BufferGeometry().setFromPoints(lines),
        new THREE.LineBasicMaterial({ color: dark })));
    }
    shown.shapes = m.shapes.length;
  },
  surfaces(m) {
    clear(layers.surfaces);
    const fills = [], loops = [];
    for (const s of m.surfaces) {
      // In the surface's plane: e1, e2 from its normal, the boundary as a (possibly concave) shape.
      const n = v3(s.normal).normalize(), c = v3(s.centroid);
      const e1 = new THREE.Vector3().crossVectors(Math.abs(n.z) < 0.9 ? new THREE.Vector3(0, 0, 1) : new THREE.Vector3(1, 0, 0), n).normalize();
      const e2 = new THREE.Vector3().crossVectors(n, e1);
      const pts = s.boundary.map((b) => { const d = v3(b).sub(c); return new THREE.Vector2(d.dot(e1), d.dot(e2)); });
      if (pts.length < 3) continue;
      const colour = colourOf(s.id);
      const matrix = new THREE.Matrix4().makeBasis(e1, e2, n).setPosition(c.clone().addScaledVector(n, 0.004));  // above the scene's face
      fills.push({ geometry: new THREE.ShapeGeometry(new THREE.Shape(pts)), matrix, colour });
      loops.push({ points: s.boundary.map((b) => v3(b).addScaledVector(n, 0.005)), colour });
    }
    const fill = merged(fills);
    if (fill) {
      layers.surfaces.add(new THREE.Mesh(fill, new THREE.MeshBasicMaterial({ vertexColors: true, transparent: true,
        opacity: 0.45, side: THREE.DoubleSide, depthWrite: false })));
      layers.surfaces.add(new THREE.LineSegments(mergedLoops(loops), new THREE.LineBasicMaterial({ vertexColors: true })));
    }
    shown.surfaces = m.surfaces.length;
    shown.surfaceIds = m.surfaces.map((s) => s.id);
  },
  depth(m) {
    clear(layers.depth);
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute(m.points, 3));
    layers.depth.add(new THREE.Points(g, new THREE.PointsMaterial({ color: 0x9fe0ff, size: 3, sizeAttenuation: false })));
    shown.depthPoints = m.points.length / 3;
    const mean = [0, 0, 0];
    for (let i = 0; i < m.points.length; ++i) mean[i % 3] += m.points[i] / shown.depthPoints;
    shown.depthMean = mean;
  },
  obstacles(m) {
    clear(layers.obstacles);
    const count = m.voxels.length / 3;
    shown.voxels = count;
    if (!count) return;
    const r = m.resolution;
    const mesh = new THREE.InstancedMesh(new THREE.BoxGeometry(r, r, r),
      new THREE.MeshLambertMaterial({ color: 0xd06040, transparent: true, opacity: 0.5 }), count);
    const t = new THREE.Matrix4();
    for (let i = 0; i < count; ++i) mesh.setMatrixAt(i, t.makeTranslation(m.voxels[3 * i], m.voxels[3 * i + 1], m.voxels[3 * i + 2]));
    layers.obstacles.add(mesh);
  },
  footsteps(m) {
    clear(layers.footsteps);
    const sole = new THREE.BoxGeometry(0.22, 0.11, 0.006);
    const left = new THREE.Color(0x4f8fff), right = new THREE.Color(0xff5a5a);
    const g = merged(m.steps.map((s) => ({ geometry: sole, matrix: matrixOf(s.p, s.q), colour: s.foot === 'left' ? left : right })));
    if (g) layers.footsteps.add(new THREE.Mesh(g, new THREE.MeshLambertMaterial({ vertexColors: true })));
    shown.footsteps = m.steps.length;
  },
  plan(m) {
    clear(layers.plan);
    plan = m;
    ghostStance = null;
    if (m.path.length > 1) {
      const path = new THREE.Line(new THREE.BufferGeometry().setFromPoints(m.path.map((w) => new THREE.Vector3(w[1], w[2], w[3]))),
        new THREE.LineBasicMaterial({ color: 0xffd24a }));
      path.name = 'com path';
      layers.plan.add(path);
    }
    const drawn = new Set();
    for (const set of m.sets) {
      for (const c of set) {
        const key = `${c.end_effector} ${c.p.join(',')}`;
        if (drawn.has(key)) continue;
        drawn.add(key);
        const w = c.rect_max[0] - c.rect_min[0], h = c.rect_max[1] - c.rect_min[1];
        const rect = place(new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints([
          new THREE.Vector3(c.rect_min[0], c.rect_min[1], 0.003), new THREE.Vector3(c.rect_max[0], c.rect_min[1], 0.003),
          new THREE.Vector3(c.rect_max[0], c.rect_max[1], 0.003), new THREE.Vector3(c.rect_min[0], c.rect_max[1], 0.003)]),
        new THREE.LineBasicMaterial({ color: w > 0 && h > 0 ? 0xffffff : 0xffa0ff })), c.p, c.q);
        rect.name = `contact ${c.label}`;
        layers.plan.add(rect);
      }
    }
    const marker = new THREE.Mesh(new THREE.SphereGeometry(0.025), new THREE.MeshBasicMaterial({ color: 0xffd24a }));
    marker.name = 'plan marker';
    marker.visible = false;
    layers.plan.add(marker);
    shown.planPoints = m.path.length;
    shown.stances = m.stances.length;
    scrubTo(Number(scrub.value) / 1000);
  },
  playback(m) {  // a log the viewer plays (scripts/mc view LOG)
    shown.playback = m;
    document.getElementById('playback').hidden = false;
    document.getElementById('play').textContent = m.playing ? 'pause' : 'play';
    if (!seekDragging) document.getElementById('seek').value = m.duration > 0 ? Math.round(1000 * m.time / m.duration) : 0;
    document.getElementById('log_time').textContent = `${m.time.toFixed(1)} / ${m.duration.toFixed(1)} s`;
  },
  status(m) {
    shown.services = m.services;
    const table = document.getElementById('services');
    table.innerHTML = m.services.map((s) => {
      const stale = s.age > 3;
      return `<tr><td>${s.name}</td><td class="${stale ? 'error' : s.state}">${stale ? 'silent' : s.state}</td>` +
        `<td>${s.age.toFixed(1)} s</td><td>${escapeHtml(s.message).slice(0, 90)}</td></tr>`;
    }).join('');
    const c = m.controller;
    shown.mode = c ? c.mode : '';
    document.getElementById('mode').textContent = c ? `controller: ${c.mode}` : 'controller: -';
    document.getElementById('controller').textContent = c
      ? `plan ${c.plan_time.toFixed(2)} s, contacts ${c.contacts.join(' ')}, eq. (26) residual ${c.qp_residual.toFixed(2)} N, ` +
        `CoM error ${(Math.hypot(...c.com_error) * 1000).toFixed(1)} mm${c.message ? ' - ' + c.message : ''}`
      : '';
    const ms = m.mission;
    document.getElementById('mission').textContent = ms
      ? `mission: ${ms.state}, ${ms.steps_taken} steps, ${ms.distance_to_goal.toFixed(2)} m to go${ms.message ? ' - ' + ms.message : ''}` : '';
  },
};
function escapeHtml(s) { return s.replace(/[&<>"]/g, (ch) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' })[ch]); }

// ---------------------------------------------------------------- playing a log
let seekDragging = false;
function command(c) { if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(c)); }
document.getElementById('play').addEventListener('click', () => command({ cmd: shown.playback && shown.playback.playing ? 'pause' : 'play' }));
document.getElementById('speed').addEventListener('change', (e) => command({ cmd: 'speed', value: Number(e.target.value) }));
const seek = document.getElementById('seek');
seek.addEventListener('input', () => { seekDragging = true; });
seek.addEventListener('change', () => {
  seekDragging = false;
  if (shown.playback) command({ cmd: 'seek', time: Number(seek.value) / 1000 * shown.playback.duration });
});

// ---------------------------------------------------------------- the plan's timeline
const scrub = document.getElementById('scrub');
scrub.addEventListener('input', () => scrubTo(Number(scrub.value) / 1000));
function scrubTo(fraction) {
  const marker = layers.plan.getObjectByName('plan marker');
  if (!plan || !plan.path.length || !marker) { document.getElementById('scrub_time').textContent = '-'; return; }
  const t = fraction * plan.duration;
  let i = 0;
  while (i + 1 < plan.path.length && plan.path[i + 1][0] <= t) ++i;
  const w = plan.path[i];
  marker.position.set(w[1], w[2], w[3]);
  marker.visible = true;
  document.getElementById('scrub_time').textContent = `${t.toFixed(2)} / ${plan.duration.toFixed(2)} s, contact set ${w[4]}`;
  if (ghost && plan.stances.length) {
    let best = plan.stances[0];
    for (const s of plan.stances) if (Math.abs(s.time - t) < Math.abs(best.time - t)) best = s;
    if (best !== ghostStance) {  // the posed ghost baked into one mesh: one draw call
      ghostStance = best;
      place(ghost, best.p, best.q);
      plan.joint_names.forEach((name, k) => { if (ghost.joints[name]) ghost.setJointValue(name, best.joints[k]); });
      ghost.updateMatrixWorld(true);
      const parts = [];
      ghost.traverse((o) => { if (o.isMesh && !o.isURDFCollider) parts.push({ geometry: o.geometry, matrix: o.matrixWorld, colour: ghostColour }); });
      if (ghostMesh) { layers.ghost.remove(ghostMesh); ghostMesh.geometry.dispose(); }
      const g = merged(parts);
      ghostMesh = g ? new THREE.Mesh(g, new THREE.MeshLambertMaterial({ vertexColors: true, transparent: true, opacity: 0.35 })) : null;
      if (ghostMesh) layers.ghost.add(ghostMesh);
    }
  }
}

// ---------------------------------------------------------------- the robot's state, per frame
const comMarker = new THREE.Mesh(new THREE.SphereGeometry(0.03), new THREE.MeshBasicMaterial({ color: 0x30e0a0 }));
const comShadow = new THREE.Mesh(new THREE.CircleGeometry(0.03, 24), new THREE.MeshBasicMaterial({ color: 0x30e0a0 }));
const comLine = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]),
  new THREE.LineDashedMaterial({ color: 0x30e0a0, dashSize: 0.03, gapSize: 0.02 }));
layers.com.add(comMarker, comShadow, comLine);
layers.com.visible = true;
const arrows = [], cones = [];
function applyState(m) {
  const robot = shown.robot;
  if (robot) {
    place(robot, m.p, m.q);
    shown.jointNames.forEach((name, k) => { if (robot.joints[name]) robot.setJointValue(name, m.j[k]); });
  }
  if (m.com) {
    comMarker.position.set(m.com[0], m.com[1], m.com[2]);
    comShadow.position.set(m.com[0], m.com[1], 0.002);
    comLine.geometry.setFromPoints([comMarker.position, comShadow.position]);
    comLine.computeLineDistances();
  }
  comMarker.visible = comShadow.visible = comLine.visible = !!m.com;
  // Contact forces as arrows along the normal, length in FORCE_SCALE; on demand, friction cones of
  // the touched shape's mu (c[7], from the SCENE; none when unknown).
  m.contacts.forEach((c, i) => {
    if (!arrows[i]) {
      arrows[i] = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 0.1, 0xff40c0, 0.03, 0.02);
      layers.forces.add(arrows[i]);
      cones[i] = new THREE.Mesh(new THREE.ConeGeometry(0.05, 0.1, 24, 1, true).translate(0, -0.05, 0).rotateX(Math.PI),
        new THREE.MeshBasicMaterial({ color: 0xff40c0, transparent: true, opacity: 0.2, side: THREE.DoubleSide }));
      layers.cones.add(cones[i]);
    }
    const origin = new THREE.Vector3(c[0], c[1], c[2]), n = new THREE.Vector3(c[3], c[4], c[5]);
    arrows[i].position.copy(origin);
    arrows[i].setDirection(n);
    arrows[i].setLength(Math.max(0.005, c[6] * FORCE_SCALE), 0.03, 0.02);
    arrows[i].visible = true;
    cones[i].position.copy(origin);
    cones[i].quaternion.setFromUnitVectors(new THREE.Vector3(0, -1, 0), n.clone().negate());
    cones[i].scale.set(c[7] / 0.5, 1, c[7] / 0.5);  // the geometry's radius / height is 0.5
    cones[i].visible = c[7] > 0;
  });
  for (let i = m.contacts.length; i < arrows.length; ++i) arrows[i].visible = cones[i].visible = false;
  shown.contacts = m.contacts.length;
  shown.statesApplied += 1;
  shown.lastUtime = m.utime;
  shown.base = m.p;
  shown.com = m.com;
}

function resize() {
  const w = view.clientWidth, h = view.clientHeight;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = `${w}px`;
  renderer.domElement.style.height = `${h}px`;
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
}
window.addEventListener('resize', resize);
resize();

let fpsSince = performance.now(), framesSince = 0;
function frame() {
  requestAnimationFrame(frame);
  const state = pendingState;
  pendingState = null;
  const t0 = performance.now();
  if (state) applyState(state);
  renderer.render(world, camera);
  shown.frameMs = 0.95 * (shown.frameMs || 0) + 0.05 * (performance.now() - t0);  // the page's own work per frame
  if (state) {  // from the viewer's reception of the state to this frame drawn (same clock)
    shown.latencies.push((Date.now() * 1000 - state.received_us) / 1000);
    if (shown.latencies.length > 600) shown.latencies.shift();
  }
  ++framesSince;
  ++shown.frames;
  const now = performance.now();
  if (now - fpsSince >= 1000) {
    shown.fps = framesSince * 1000 / (now - fpsSince);
    shown.stateBytesPerS = shown.bytesSince * 1000 / (now - fpsSince);
    framesSince = 0;
    shown.bytesSince = 0;
    fpsSince = now;
  }
}
requestAnimationFrame(frame);

// ---------------------------------------------------------------- the connection
let socket = null;
function connect() {
  const ws = new WebSocket(`ws://${location.host}/`, 'mc-viewer');
  socket = ws;
  ++shown.connections;
  const connection = document.getElementById('connection');
  ws.onopen = () => { shown.connected = true; connection.textContent = `connected to ${location.host}`; connection.className = 'ok'; };
  ws.onclose = () => {
    shown.connected = false;
    connection.textContent = 'disconnected: reconnecting';
    connection.className = 'down';
    setTimeout(connect, 1000);  // the viewer sends every layer again on the new connection
  };
  ws.onmessage = (e) => {
    const m = JSON.parse(e.data);
    if (m.type === 'state') { shown.stateBytes += e.data.length; shown.bytesSince += e.data.length; } else ++shown.layerMessages;
    shown.received[m.type] = (shown.received[m.type] || 0) + 1;
    const handler = handlers[m.type];
    if (handler) handler(m);
  };
}
connect();

function median(a) {
  if (!a.length) return null;
  const s = [...a].sort((x, y) => x - y);
  return s[Math.floor(s.length / 2)];
}
window.mcViewer = {
  info: () => ({
    connected: shown.connected, links: shown.links, joints: shown.joints, shapes: shown.shapes,
    surfaces: shown.surfaces, surfaceIds: shown.surfaceIds, voxels: shown.voxels, depthPoints: shown.depthPoints, depthMean: shown.depthMean, frameMs: shown.frameMs, footsteps: shown.footsteps,
    planPoints: shown.planPoints, stances: shown.stances, statesApplied: shown.statesApplied, lastUtime: shown.lastUtime,
    base: shown.base, com: shown.com, contacts: shown.contacts, mode: shown.mode,
    coneMu: cones.filter((c) => c.visible).map((c) => c.scale.x * 0.5),
    services: shown.services.map((s) => s.name), frames: shown.frames, fps: shown.fps,
    latencyP50Ms: median(shown.latencies), stateBytesPerS: shown.stateBytesPerS, layerMessages: shown.layerMessages,
    robotWorldPosition: shown.robot ? (shown.robot.updateMatrixWorld(true), shown.robot.getWorldPosition(new THREE.Vector3()).toArray()) : null,
    connections: shown.connections, received: { ...shown.received }, playback: shown.playback, glRenderer, pixelRatio: renderer.getPixelRatio(),
  }),
  reconnect: () => { if (socket) socket.close(); },
  command,  // {cmd: 'play' | 'pause'}, {cmd: 'speed', value}, {cmd: 'seek', time} while a log plays  // the page connects again a second later
  scrubTo,
  layer: (name, on) => { layers[name].visible = on; },
};
