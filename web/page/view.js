// The live view: follows the daemon's estimates (Server-Sent Events from /events) with a 3D body
// and the numbers beside it. Conventions as everywhere in imutrack (docs/conventions.md): q is
// Hamilton, scalar first, and maps body-frame vectors to the world frame, whose z is up. three.js
// draws with y up, so the world is one group turned -90° about x (world z to screen up), and the
// body's quaternion within it is q itself.
"use strict";

const view = {
  latest: null,      // the newest ATT object shown
  device: null,      // the newest DEVICE object shown
  flags: {},         // status bit (decimal string) -> name, from /flags.json
  events: 0,         // ATT events received
  connected: false,  // the event stream is open
  body: null,        // the three.js object whose quaternion is q
  world: null,
  webgl: false,
};
window.imutrackView = view;

const $ = (id) => document.getElementById(id);
const DEG_PER_RAD = 180 / Math.PI;
const fixed = (x, digits) => (x === null || x === undefined ? "–" : x.toFixed(digits));
const triple = (v, scale, digits) => v.map((x) => fixed(x === null ? null : x * scale, digits)).join(", ");

function statusWords(status) {
  if (status === 0) return "ok";
  const words = [];
  for (const [bit, name] of Object.entries(view.flags)) {
    if (status & Number(bit)) words.push(name);
  }
  return words.length ? words.join(", ") : String(status);
}

// A heading error means something only where the field is the heading's reference: in 9D, while
// the field is accepted (a disturbed field's is the disturbance's size, not the estimate's).
function hasHeadingReference(att) {
  const mode = view.device && view.device.tracker ? view.device.tracker.mode : null;
  const rejected = Object.entries(view.flags)
                       .some(([bit, name]) => name === "mag_rejected" && (att.status & Number(bit)));
  return mode === "9d" && !rejected;
}

function buildScene() {
  const host = $("scene");
  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    host.textContent = "No WebGL in this browser: the numbers still follow the stream.";
    return;
  }
  view.webgl = true;
  renderer.setPixelRatio(window.devicePixelRatio);
  host.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1c1f24);
  const camera = new THREE.PerspectiveCamera(40, 1, 0.1, 100);
  camera.position.set(4.5, 3.2, 5.5);
  camera.lookAt(0, 0, 0);
  scene.add(new THREE.AmbientLight(0xffffff, 0.45));
  const sun = new THREE.DirectionalLight(0xffffff, 0.8);
  sun.position.set(3, 6, 4);
  scene.add(sun);

  const world = new THREE.Group();
  world.rotation.x = -Math.PI / 2;  // world z (up) to three's y (up)
  scene.add(world);
  const grid = new THREE.GridHelper(8, 16, 0x55606b, 0x363c44);
  grid.rotation.x = Math.PI / 2;  // the grid lies in three's xz plane: the world's xy plane
  grid.position.z = -1.0;
  world.add(grid);

  // A sensor board: long along body x, thin along body z, its +x end marked.
  const body = new THREE.Group();
  const board = new THREE.Mesh(new THREE.BoxGeometry(2.0, 1.2, 0.25),
                               new THREE.MeshLambertMaterial({ color: 0x3d7ab8 }));
  body.add(board);
  const nose = new THREE.Mesh(new THREE.BoxGeometry(0.3, 0.5, 0.3),
                              new THREE.MeshLambertMaterial({ color: 0xe0a030 }));
  nose.position.x = 1.0;
  body.add(nose);
  body.add(new THREE.AxesHelper(2.4));
  world.add(body);
  view.body = body;
  view.world = world;
  // Drag to turn the camera about the body, wheel or pinch to come closer (if the daemon found
  // three.js's orbit controls).
  const controls = THREE.OrbitControls ? new THREE.OrbitControls(camera, renderer.domElement) : null;
  if (controls) controls.enableDamping = true;
  view.controls = controls;

  const resize = () => {
    const w = host.clientWidth || 1, h = host.clientHeight || 1;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  };
  window.addEventListener("resize", resize);
  resize();
  const draw = () => {
    if (controls) controls.update();
    renderer.render(scene, camera);
    requestAnimationFrame(draw);
  };
  requestAnimationFrame(draw);
}

function showEstimate(att) {
  view.latest = att;
  ++view.events;
  const [w, x, y, z] = att.q;
  if (view.body && w !== null) view.body.quaternion.set(x, y, z, w);  // three.js: x, y, z, w
  $("time").textContent = fixed(att.time, 3);
  $("roll").textContent = fixed(att.roll, 2);
  $("pitch").textContent = fixed(att.pitch, 2);
  $("yaw").textContent = fixed(att.yaw, 2);
  $("q").textContent = att.q.map((c) => fixed(c, 5)).join(", ");
  $("omega").textContent = triple(att.omega, DEG_PER_RAD, 3);
  $("bias").textContent = triple(att.bias, DEG_PER_RAD, 3);
  $("status").textContent = statusWords(att.status);
  $("errors").textContent = fixed(att.inclination_error, 2) + " / " +
                            (hasHeadingReference(att) ? fixed(att.heading_error, 2) : "–");
  const scale = att.scale_error;  // a fraction; absent before protocol 1.2
  $("scale").textContent = fixed(scale === null || scale === undefined ? scale : 100 * scale, 3);
}

function showDevice(d) {
  view.device = d;
  $("device").textContent = d.path + " (" + d.protocol + ")";
  $("device-state").textContent = d.connected ? "connected, " + d.backend
                                              : "disconnected" + (d.error ? ": " + d.error : "");
  $("rate").textContent = fixed(d.rate_hz, 1);
  $("samples").textContent = d.samples;
  $("reconnects").textContent = d.reconnects;
  $("frames").textContent = d.decoder.frames + " / " + d.decoder.checksum_errors;
  $("skipped").textContent = d.decoder.bytes_skipped;
  $("clients").textContent = d.clients + " / " + d.dropped_lines;
}

function showConnection(up) {
  view.connected = up;
  const badge = $("connection");
  badge.textContent = up ? "live" : "reconnecting";
  badge.className = up ? "up" : "down";
}

function follow() {
  // EventSource connects again by itself (after the daemon restarted, say), within the
  // "retry" the daemon sends.
  const source = new EventSource("events");
  source.onopen = () => showConnection(true);
  source.onerror = () => showConnection(false);
  source.addEventListener("att", (e) => showEstimate(JSON.parse(e.data)));
  source.addEventListener("device", (e) => showDevice(JSON.parse(e.data)));
}

buildScene();
fetch("flags.json").then((r) => r.json()).then((f) => { view.flags = f; }).catch(() => {});
follow();
