#include "host/render/viewer_page.h"

namespace sigcl::render {

// three.js r111 (Debian's libjs-three): BufferGeometry, CylinderBufferGeometry,
// MeshLambertMaterial.
// Time: the audio's clock while it plays, else the page's; `?t=S` seeks and pauses.
const char* const kViewerPage = R"html(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>sigcl motion</title>
<style>
html,body{margin:0;height:100%;background:#f4f4f0;overflow:hidden;
font:14px "DejaVu Sans",sans-serif}
#bar{position:absolute;left:0;right:0;bottom:0;padding:8px;background:rgba(255,255,255,.85);
display:flex;gap:8px;align-items:center}
#seek{flex:1}#info{position:absolute;left:8px;top:8px;color:#222}#jmi{color:#d80}
</style></head><body>
<div id="info"><span id="title"></span> <span id="clock"></span> <span id="jmi"></span></div>
<div id="bar"><button id="play">Play</button><input id="seek" type="range" min="0" step="0.001"
value="0"></div>
<audio id="audio" preload="auto"></audio>
<script>@THREE_JS@</script>
<script>
"use strict";
const DATA = @DATA@;
const MOTION_B64 = "@MOTION@";
const AUDIO_B64 = "@AUDIO@";
function decodeFloats(b64) {
  const bin = atob(b64), bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Float32Array(bytes.buffer);
}
const motion = decodeFloats(MOTION_B64);
const J = DATA.parents.length, duration = Math.max(DATA.frames - 1, 1) / DATA.fps;
const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
renderer.setPixelRatio(window.devicePixelRatio);
renderer.setSize(window.innerWidth, window.innerHeight);
document.body.insertBefore(renderer.domElement, document.body.firstChild);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xf4f4f0);
scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 0.9));
const sun = new THREE.DirectionalLight(0xffffff, 0.6);
sun.position.set(1, 3, 2);
scene.add(sun);
// Fixed camera fitted to the whole motion; drag to turn around the body.
const lo = [1e9, 1e9, 1e9], hi = [-1e9, -1e9, -1e9];
for (let i = 0; i < motion.length; ++i) {
  lo[i % 3] = Math.min(lo[i % 3], motion[i]); hi[i % 3] = Math.max(hi[i % 3], motion[i]);
}
const centre = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
const extent = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.5);
const grid = new THREE.GridHelper(4, 16, 0x999999, 0xcccccc);
grid.position.set(centre.x, lo[1], centre.z);
scene.add(grid);
const camera = new THREE.PerspectiveCamera(35, window.innerWidth / window.innerHeight, 0.05, 100);
let azimuth = 0.5, distance = extent * 2.6;
function placeCamera() {
  camera.position.set(centre.x + distance * Math.sin(azimuth), centre.y + 0.2 * extent,
                      centre.z + distance * Math.cos(azimuth));
  camera.lookAt(centre);
}
placeCamera();
let dragX = null;
renderer.domElement.addEventListener("pointerdown", e => { dragX = e.clientX; });
window.addEventListener("pointerup", () => { dragX = null; });
window.addEventListener("pointermove", e => {
  if (dragX === null) return;
  azimuth -= (e.clientX - dragX) * 0.01; dragX = e.clientX; placeCamera(); draw();
});
function sideColour(name) {
  return name.startsWith("left") ? 0x2659cc : name.startsWith("right") ? 0xcc3326 : 0x404040;
}
const ACTIVE = 0xff9900, radius = 0.012 * extent;
const jointGeo = new THREE.SphereBufferGeometry(1, 12, 8);
const boneGeo = new THREE.CylinderBufferGeometry(1, 1, 1, 8);
const joints = [], bones = [];
for (let j = 0; j < J; ++j) {
  const colour = sideColour(DATA.names[j]);
  const m = new THREE.Mesh(jointGeo, new THREE.MeshLambertMaterial({color: colour}));
  scene.add(m); joints.push(m);
  if (DATA.parents[j] < 0) { bones.push(null); continue; }
  const b = new THREE.Mesh(boneGeo, new THREE.MeshLambertMaterial({color: colour}));
  scene.add(b); bones.push(b);
}
const up = new THREE.Vector3(0, 1, 0), a = new THREE.Vector3(), b = new THREE.Vector3();
function pose(frame) {
  const base = frame * J * 3;
  const active = new Array(J).fill(false), running = [];
  for (const h of DATA.highlights)
    if (frame >= h.begin && frame < h.end) {
      running.push(h.name);
      for (const j of h.joints) active[j] = true;
    }
  for (let j = 0; j < J; ++j) {
    a.set(motion[base + 3 * j], motion[base + 3 * j + 1], motion[base + 3 * j + 2]);
    const colour = active[j] ? ACTIVE : sideColour(DATA.names[j]);
    joints[j].position.copy(a);
    joints[j].scale.setScalar(active[j] ? 1.6 * radius : radius);
    joints[j].material.color.setHex(colour);
    const p = DATA.parents[j];
    if (p < 0) continue;
    b.set(motion[base + 3 * p], motion[base + 3 * p + 1], motion[base + 3 * p + 2]);
    const bone = bones[j], len = a.distanceTo(b);
    bone.position.copy(a).add(b).multiplyScalar(0.5);
    bone.scale.set(0.6 * radius, Math.max(len, 1e-6), 0.6 * radius);
    bone.quaternion.setFromUnitVectors(up, b.clone().sub(a).normalize());
    bone.material.color.setHex(colour);
  }
  document.getElementById("jmi").textContent = running.length ? "JMI: " + running.join(", ") : "";
}
const audio = document.getElementById("audio"), seek = document.getElementById("seek");
const playButton = document.getElementById("play");
if (AUDIO_B64) audio.src = "data:audio/wav;base64," + AUDIO_B64;
seek.max = duration;
document.getElementById("title").textContent = DATA.title;
let time = 0, playing = false, startedAt = 0;
function now() { return performance.now() / 1000; }
function draw() {
  const frame = Math.min(DATA.frames - 1, Math.max(0, Math.round(time * DATA.fps)));
  pose(frame);
  seek.value = time;
  document.getElementById("clock").textContent =
      time.toFixed(2) + " s / " + duration.toFixed(2) + " s";
  renderer.render(scene, camera);
}
function tick() {
  if (!playing) return;
  time = AUDIO_B64 && !audio.paused ? audio.currentTime : now() - startedAt;
  if (time >= duration) { time = duration; setPlaying(false); }
  draw();
  if (playing) requestAnimationFrame(tick);
}
function setPlaying(on) {
  playing = on;
  playButton.textContent = on ? "Pause" : "Play";
  if (on) {
    if (time >= duration) time = 0;
    startedAt = now() - time;
    if (AUDIO_B64) { audio.currentTime = time; audio.play().catch(() => {}); }
    requestAnimationFrame(tick);
  } else if (AUDIO_B64) {
    audio.pause();
  }
}
playButton.addEventListener("click", () => setPlaying(!playing));
seek.addEventListener("input", () => { time = parseFloat(seek.value); startedAt = now() - time;
  if (AUDIO_B64) audio.currentTime = time; draw(); });
window.addEventListener("resize", () => {
  camera.aspect = window.innerWidth / window.innerHeight; camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight); draw();
});
const query = new URLSearchParams(window.location.search);
if (query.has("t")) time = Math.min(duration, Math.max(0, parseFloat(query.get("t")) || 0));
draw();
</script></body></html>
)html";

}  // namespace sigcl::render
