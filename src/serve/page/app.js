// shadelab serve: the page. One state object, kept in the URL (#...), turned
// into one POST /api/panels request for all its panels (each panel's image is
// the /api/render of its own request); panels update together, and while a
// state is in flight newer changes only mark it stale: the next request is
// for the latest state, never for the ones in between (no queue of stale
// renders piles up on the server).
"use strict";

const MODES = ["flat", "gouraud", "phong"];
const TITLES = { mask: "mask", flat: "flat", gouraud: "Gouraud", phong: "Phong" };
const DEFAULTS = {
  src: "shape", shape: "sphere:0,0,0,1", level: 16, model: "", size: "480x360",
  lighting: "blinn-phong", terms: "specular",
  ka: 0.1, kd: 0.7, ks: 0.6, m: 40, ia: 1,
  l1t: "point", l1p: [3, 4, 5], l1c: "#ffffff",
  l2t: "directional", l2p: [-1, -0.2, 0.8], l2c: "#404d66",
  eye: null, target: null,
};
const LIGHT_TYPES = ["point", "directional", "spot", "off"];

let info = null;          // GET /api/models
let state = null;
let framed = null;        // {eye, target} the server framed (before any orbit)
let inFlight = false, stale = false, inputTime = 0;
let shownState = null;    // the encoded state the panels show
let shownCamera = null;   // the camera the server resolved for them: {eye, target, near, far} as text
const shown = [];         // what the panels display: {label, request, blobUrl, headers}
// For tests and the latency benchmark: per shown state, the input-to-panels
// time and its stages (performance.now() marks, the server's Server-Timing).
const stats = { generations: 0, latencies: [], timings: [], errors: 0 };
const el = (id) => document.getElementById(id);

// ---------- state <-> URL ----------
function encodeState(s) {
  const q = new URLSearchParams();
  for (const [k, v] of Object.entries(s)) {
    if (v === null || v === undefined) continue;
    if (k === "params") { for (const [pk, pv] of Object.entries(v)) q.set("p." + pk, pv); continue; }
    q.set(k, Array.isArray(v) ? v.join(",") : String(v));
  }
  return q.toString();
}
function decodeState(text) {
  const s = structuredClone(DEFAULTS);
  s.params = {};
  const q = new URLSearchParams(text);
  for (const [k, v] of q) {
    if (k.startsWith("p.")) { s.params[k.slice(2)] = Number(v); continue; }
    if (!(k in DEFAULTS)) continue;
    const d = DEFAULTS[k];
    if (Array.isArray(d) || k === "eye" || k === "target") {
      const a = v.split(",").map(Number);
      if (a.length === 3 && a.every(Number.isFinite)) s[k] = a;
    } else if (typeof d === "number") {
      if (Number.isFinite(Number(v))) s[k] = Number(v);
    } else {
      s[k] = v;
    }
  }
  return s;
}

// ---------- requests ----------
const round = (v, n = 4) => Number(v.toFixed(n));
function hexToRgb(hex) {
  const n = parseInt(hex.slice(1), 16);
  return [round(((n >> 16) & 255) / 255, 4), round(((n >> 8) & 255) / 255, 4), round((n & 255) / 255, 4)];
}
function lightsOf(s) {
  const out = [];
  for (const i of [1, 2]) {
    const type = s["l" + i + "t"], p = s["l" + i + "p"], color = hexToRgb(s["l" + i + "c"]);
    if (type === "point") out.push({ type, position: p, color });
    else if (type === "directional") out.push({ type, direction: p, color });
    else if (type === "spot") {
      const t = s.target || (framed && framed.target) || [0, 0, 0];
      out.push({ type, position: p, axis: [t[0] - p[0], t[1] - p[1], t[2] - p[2]].map((v) => round(v)), color, cutoff: 25, exponent: 2 });
    }
  }
  return out;
}
function termsOf(s) {
  return { ambient: ["ambient"], diffuse: ["ambient", "diffuse"], specular: ["ambient", "diffuse", "specular"] }[s.terms];
}
function modelInfo(name) { return info.illumination.find((m) => m.name === name); }
// The scene JSON (docs/scene-format.md) of one panel, plus the server's extra keys.
function requestFor(s, mode, output) {
  const [w, h] = s.size.split("x").map(Number);
  const body = {
    image: { width: w, height: h },
    shading: { mode: s.terms === "mask" ? "mask" : mode, lighting: s.lighting },
    ambient: s.ia,
    material: { ka: s.ka, kd: s.kd, ks: s.ks, shininess: s.m },
    lights: lightsOf(s),
  };
  if (s.terms !== "mask") body.shading.terms = termsOf(s);
  const params = (modelInfo(s.lighting) || { params: [] }).params;
  if (params.length) {
    body.material.params = {};
    for (const p of params) body.material.params[p.name] = s.params[p.name] ?? p.default;
  }
  if (s.eye && s.target) body.camera = { eye: s.eye, target: s.target };
  if (s.src === "model" && s.model) body.model = s.model;
  else { body.shape = s.shape; body.level = s.level; if (output !== "mesh") body.output = output; }
  return body;
}
function panelsFor(s) {
  const mesh = MODES.map((m) => ({ kind: "mesh", mode: m, request: requestFor(s, m, "mesh") }));
  if (s.src === "model" && s.model) return mesh;
  const exact = { kind: "exact", mode: "exact", request: requestFor(s, "phong", "exact") };
  const heat = MODES.map((m) => ({ kind: "heatmap", mode: m, request: requestFor(s, m, "heatmap") }));
  return [...mesh, exact, ...heat];
}

// "name;dur=1.5, ..." (the Server-Timing header) -> {name: 1.5, ...}
function serverTiming(text) {
  const out = {};
  for (const part of (text || "").split(",")) {
    const m = part.trim().match(/^([\w-]+);dur=([\d.]+)$/);
    if (m) out[m[1]] = Number(m[2]);
  }
  return out;
}

// The /api/panels answer (multipart/form-data): part "panels" first, the
// JSON of each panel's headers and the bytes of its PNG part ([begin, end)
// from the end of the JSON), then the PNGs. The PNGs are slices of the
// body (no copy, no scan of the megabytes); only the first part is read.
async function readPanels(res) {
  const boundary = (res.headers.get("Content-Type") || "").match(/boundary=([\w-]+)/);
  const body = await res.blob();
  const head = new Uint8Array(await body.slice(0, 1 << 16).arrayBuffer());
  const text = new TextDecoder("latin1").decode(head);  // one character per byte: indices are byte offsets
  const begin = text.indexOf("\r\n\r\n") + 4, end = boundary ? text.indexOf("\r\n--" + boundary[1], begin) : -1;
  if (begin < 4 || end < 0) throw new Error("/api/panels: not the multipart answer expected");
  const meta = JSON.parse(new TextDecoder().decode(head.subarray(begin, end))).panels;
  return { meta, pngs: meta.map((p) => body.slice(end + p.bytes[0], end + p.bytes[1], "image/png")) };
}

// Every panel of a state in one POST /api/panels: the scene once, each
// panel's mode and output; each image is the /api/render of its panel's request.
async function renderPanels(panels, timing) {
  const body = structuredClone(panels[0].request);
  delete body.output;
  body.panels = panels.map((p) => ({ mode: p.request.shading.mode, output: p.kind }));
  timing.issued = performance.now();
  const res = await fetch("/api/panels", { method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) });
  if (!res.ok) {
    let msg = res.statusText;
    try { msg = (await res.json()).error; } catch (e) { /* not JSON */ }
    throw new Error(res.status + ": " + msg);
  }
  timing.server = serverTiming(res.headers.get("Server-Timing"));
  const { meta, pngs } = await readPanels(res);
  timing.received = performance.now();
  const results = panels.map((panel, k) => {
    const headers = meta[k].headers, h = (key) => headers["X-Shadelab-" + key] ?? null;
    return { ...panel, blob: pngs[k], triangles: Number(h("Triangles")), ms: Number(h("Ms")),
             rmse: h("Rmse"), maxError: h("Max-Error"), scale: h("Heatmap-Scale"), eye: h("Eye"), target: h("Target"),
             near: h("Near"), far: h("Far") };
  });
  timing.blobs = performance.now();
  return results;
}

function caption(p, all) {
  if (p.kind === "exact") return "<b>exact</b> (ray cast)\n" + state.shape + " · " + p.ms.toFixed(1) + " ms";
  const title = state.terms === "mask" ? "mask" : TITLES[p.mode];
  if (p.kind === "heatmap") return "<b>|" + title + " − exact|</b>\nRMSE " + Number(p.rmse).toFixed(4) + " · white = " + Number(p.scale).toPrecision(3);
  const heat = all.find((q) => q.kind === "heatmap" && q.mode === p.mode);
  const err = heat ? " · RMSE " + Number(heat.rmse).toFixed(4) : "";
  return "<b>" + title + "</b>\n" + p.triangles + " triangles" + err + " · " + p.ms.toFixed(1) + " ms";
}

async function update() {
  if (inFlight) { stale = true; return; }
  inFlight = true;
  stale = false;
  const s = structuredClone(state), t0 = inputTime;
  try {
    const timing = { input: t0 };
    const pending = renderPanels(panelsFor(s), timing);
    // The URL and the command box follow once the request is on its way:
    // replaceState can take milliseconds, which then overlap the server's
    // work instead of delaying the request.
    try {
      history.replaceState(null, "", "#" + encodeState(s));
    } catch (e) {
      // Browsers rate-limit replaceState (a dragged slider can exceed it):
      // the URL catches up with the next state; the panels must not wait.
    }
    updateCommand(s);
    const results = await pending;
    const urls = results.map((r) => URL.createObjectURL(r.blob));
    const imgs = urls.map((u) => Object.assign(new Image(), { src: u }));
    await Promise.all(imgs.map((i) => i.decode()));
    timing.decoded = performance.now();
    if (!framed && results[0].eye) framed = { eye: results[0].eye.split(",").map(Number), target: results[0].target.split(",").map(Number) };
    showPanels(results, urls, imgs);
    shownState = encodeState(s);
    shownCamera = { eye: results[0].eye, target: results[0].target, near: results[0].near, far: results[0].far };
    updateCommand(s);
    stats.generations++;
    timing.shown = performance.now();
    // The request's own marks: first byte and last byte of the answer.
    const entry = performance.getEntriesByName(new URL("/api/panels", location.href).href).at(-1);
    if (entry) Object.assign(timing, { requestStart: entry.requestStart, responseStart: entry.responseStart, responseEnd: entry.responseEnd });
    performance.clearResourceTimings();
    stats.latencies.push(timing.shown - t0);
    stats.timings.push(timing);
    setStatus(results.length + " panels · " + results.reduce((a, r) => a + r.ms, 0).toFixed(1) + " ms of rendering", false);
  } catch (e) {
    stats.errors++;
    setStatus(String(e.message || e), true);
  }
  inFlight = false;
  if (stale) update();
  else document.body.dataset.idle = String(stats.generations + stats.errors);
}

function showPanels(results, urls, imgs) {
  for (const old of shown) URL.revokeObjectURL(old.blobUrl);
  shown.length = 0;
  const box = el("panels");
  box.textContent = "";
  results.forEach((r, k) => {
    const fig = document.createElement("figure");
    fig.className = r.kind === "heatmap" ? "heat" : "";
    const img = imgs[k];
    img.alt = r.kind + " " + r.mode;
    img.dataset.kind = r.kind;
    img.dataset.mode = r.mode;
    img.dataset.request = JSON.stringify(r.request);
    img.draggable = false;
    if (r.kind !== "heatmap") attachDrag(img);
    const cap = document.createElement("figcaption");
    cap.innerHTML = caption(r, results);
    fig.append(img, cap);
    box.append(fig);
    shown.push({ label: cap.textContent, request: r.request, blobUrl: urls[k], img, kind: r.kind });
  });
  // Heatmaps go on the second row, under their mode's panel.
  box.style.gridTemplateColumns = "repeat(" + (results.length > 3 ? 4 : 3) + ", max-content)";
}

function setStatus(text, error) {
  const s = el("status");
  s.textContent = text;
  s.className = error ? "error" : "";
}

// ---------- controls ----------
function changed(mutate) {
  inputTime = performance.now();
  mutate(state);
  syncControls();
  update();
}
function bindRange(id, key, digits = 2) {
  const input = el(id);
  input.addEventListener("input", () => changed((s) => { s[key] = Number(input.value); }));
  return () => { input.value = state[key]; input.nextElementSibling.value = Number(state[key]).toFixed(digits); };
}
const syncers = [];

let paramsBuiltFor = null;  // rebuilt only when the model changes, not under a moving slider
function buildParams() {
  if (paramsBuiltFor === state.lighting) return;
  paramsBuiltFor = state.lighting;
  const box = el("params");
  box.textContent = "";
  const m = modelInfo(state.lighting);
  for (const p of m ? m.params : []) {
    const nudge = (p.max - p.min) / 1000;
    const lo = p.min_open ? p.min + nudge : p.min, hi = p.max_open ? p.max - nudge : p.max;
    const label = document.createElement("label");
    label.title = p.summary;
    label.textContent = p.name + " ";
    const input = Object.assign(document.createElement("input"), { type: "range", id: "param-" + p.name, min: lo, max: hi, step: (hi - lo) / 200 });
    input.value = state.params[p.name] ?? p.default;
    const out = document.createElement("output");
    out.value = Number(input.value).toFixed(3);
    input.addEventListener("input", () => changed((s) => { s.params[p.name] = Number(input.value); }));
    label.append(input, out);
    box.append(label);
  }
}

function buildLights() {
  const box = el("lights");
  for (const i of [1, 2]) {
    const div = document.createElement("div");
    div.className = "light";
    div.innerHTML = "<h3>light " + i + "</h3>";
    const type = Object.assign(document.createElement("select"), { id: "l" + i + "-type" });
    for (const t of LIGHT_TYPES) type.append(new Option(t, t));
    type.addEventListener("change", () => changed((s) => { s["l" + i + "t"] = type.value; }));
    const tl = document.createElement("label");
    tl.append("type ", type);
    div.append(tl);
    ["x", "y", "z"].forEach((axis, a) => {
      const input = Object.assign(document.createElement("input"), { type: "range", id: "l" + i + "-" + axis, min: -10, max: 10, step: 0.1 });
      input.addEventListener("input", () => changed((s) => { const p = [...s["l" + i + "p"]]; p[a] = Number(input.value); s["l" + i + "p"] = p; }));
      const label = document.createElement("label");
      label.append(axis + " ", input, document.createElement("output"));
      div.append(label);
      syncers.push(() => { input.value = state["l" + i + "p"][a]; input.nextElementSibling.value = Number(state["l" + i + "p"][a]).toFixed(2); });
    });
    const color = Object.assign(document.createElement("input"), { type: "color", id: "l" + i + "-color" });
    color.addEventListener("input", () => changed((s) => { s["l" + i + "c"] = color.value; }));
    const cl = document.createElement("label");
    cl.append("colour ", color);
    div.append(cl);
    syncers.push(() => { type.value = state["l" + i + "t"]; color.value = state["l" + i + "c"]; });
    box.append(div);
  }
}

function syncControls() {
  document.body.className = "source-" + state.src;
  for (const f of syncers) f();
}

// Dragging on a panel: orbit the camera about its target, or swing light 1
// about the target, by the pointer's motion (0.01 rad per pixel).
function orbit(v, dx, dy) {
  const r = Math.hypot(...v);
  let az = Math.atan2(v[0], v[2]), elv = Math.asin(Math.max(-1, Math.min(1, v[1] / r)));
  az -= dx * 0.01;
  elv = Math.max(-1.5, Math.min(1.5, elv + dy * 0.01));
  return [r * Math.cos(elv) * Math.sin(az), r * Math.sin(elv), r * Math.cos(elv) * Math.cos(az)];
}
function attachDrag(img) {
  img.addEventListener("pointerdown", (e) => {
    e.preventDefault();
    img.setPointerCapture(e.pointerId);
    let last = [e.clientX, e.clientY];
    const light = e.shiftKey || el("drag-light").checked;
    const move = (ev) => {
      const dx = ev.clientX - last[0], dy = ev.clientY - last[1];
      if (!dx && !dy) return;
      last = [ev.clientX, ev.clientY];
      const cam = state.eye ? { eye: state.eye, target: state.target } : framed;
      if (!cam) return;
      const t = cam.target;
      changed((s) => {
        if (light) {
          const p = s.l1p, directional = s.l1t === "directional";
          const v = directional ? p : [p[0] - t[0], p[1] - t[1], p[2] - t[2]];
          const w = orbit(v, -dx, -dy);
          s.l1p = (directional ? w : [w[0] + t[0], w[1] + t[1], w[2] + t[2]]).map((x) => round(Math.max(-10, Math.min(10, x)), 2));
        } else {
          const w = orbit([cam.eye[0] - t[0], cam.eye[1] - t[1], cam.eye[2] - t[2]], dx, dy);
          s.eye = [w[0] + t[0], w[1] + t[1], w[2] + t[2]].map((x) => round(x));
          s.target = t.map((x) => round(x));
        }
      });
    };
    const up = () => { img.removeEventListener("pointermove", move); img.removeEventListener("pointerup", up); };
    img.addEventListener("pointermove", move);
    img.addEventListener("pointerup", up);
  });
}

// ---------- share ----------
const num = (v) => String(round(Number(v), 4));
const vec = (a) => a.map(num).join(",");
const grey = (v) => vec([v, v, v]);
function lightFlag(l) {
  if (l.type === "point") return "point:" + vec(l.position) + ":" + vec(l.color);
  if (l.type === "directional") return "dir:" + vec(l.direction) + ":" + vec(l.color);
  return "spot:" + vec(l.position) + ":" + vec(l.axis) + ":" + vec(l.color) + ":" + l.cutoff + ":" + l.exponent;
}
function sceneFlags(s) {
  const flags = ["--size", s.size, "--lighting", s.lighting, "--ka", grey(s.ka), "--kd", grey(s.kd), "--ks", grey(s.ks),
                 "--shininess", num(s.m), "--ia", grey(s.ia)];
  const lights = lightsOf(s);
  if (lights.length) for (const l of lights) flags.push("--light", lightFlag(l));
  else flags.push("--light", "dir:0,0,1:0,0,0");
  // The camera exactly as the server resolved it (a mesh file is framed by
  // its own bounds, the analytic shape by its box: they differ).
  if (shownCamera) flags.push("--eye", shownCamera.eye, "--target", shownCamera.target, "--near", shownCamera.near, "--far", shownCamera.far);
  else if (s.eye && s.target) flags.push("--eye", vec(s.eye), "--target", vec(s.target));
  for (const p of (modelInfo(s.lighting) || { params: [] }).params) flags.push("--param", p.name + "=" + num(s.params[p.name] ?? p.default));
  return flags;
}
function shapeGen(s) {
  const [kind, rest] = s.shape.split(":");
  const n = rest.split(",").map(Number), c = vec(n.slice(0, 3)), L = s.level;
  if (kind === "sphere") return "shadelab gen sphere --center " + c + " --radius " + num(n[3]) + " --segments " + L + " --rings " + Math.max(2, Math.floor(L / 2)) + " -o mesh.obj";
  if (kind === "torus") return "shadelab gen torus --center " + c + " --major " + num(n[3]) + " --minor " + num(n[4]) + " --major-segments " + L + " --minor-segments " + Math.max(3, Math.floor(L / 2)) + " -o mesh.obj";
  return "shadelab gen plane --center " + c + " --size " + num(n[3]) + " --subdiv " + L + " -o mesh.obj";
}
// The command line reproducing the view: one `compare` sheet when all terms
// are on, else one `render` per panel (compare has no --terms).
function commandFor(s) {
  const flags = sceneFlags(s).join(" ");
  const model = s.src === "model" && s.model ? (info.models_dir ? info.models_dir + "/" : "") + s.model : null;
  if (s.terms === "specular") {
    const what = model ? model : "--shape " + s.shape + " --levels " + s.level;
    return "shadelab compare " + what + " " + flags + " -o figure.png";
  }
  const lines = [];
  let input = model;
  if (!model) {
    lines.push(shapeGen(s));
    input = "mesh.obj";
  }
  const terms = s.terms === "mask" ? "" : " --terms " + termsOf(s).join(",");
  const modes = s.terms === "mask" ? ["mask"] : MODES;
  for (const m of modes) lines.push("shadelab render " + input + " --mode " + m + terms + " " + flags + " -o " + m + ".png");
  return lines.join("\n");
}
function updateCommand(s) { el("command").value = commandFor(s); }

async function downloadFigure() {
  const pad = 8, capH = 34, titleH = 24;
  const cols = shown.length > 3 ? 4 : 3;
  const rows = shown.length > 4 ? 2 : 1;
  const cellW = Math.max(...shown.map((p) => p.img.naturalWidth)), cellH = Math.max(...shown.map((p) => p.img.naturalHeight));
  const canvas = document.createElement("canvas");
  canvas.width = pad + cols * (cellW + pad);
  canvas.height = titleH + rows * (cellH + capH + pad) + pad;
  const g = canvas.getContext("2d");
  g.fillStyle = "#16171b";
  g.fillRect(0, 0, canvas.width, canvas.height);
  g.fillStyle = "#e6e6e6";
  g.font = "14px sans-serif";
  g.fillText((state.src === "model" ? state.model : state.shape + " level " + state.level) + " · " + state.lighting +
             " · k_a " + state.ka + " k_d " + state.kd + " k_s " + state.ks + " m " + state.m + " I_a " + state.ia, pad, 17);
  shown.forEach((p, k) => {
    const col = k < 4 ? k : k - 4, row = k < 4 ? 0 : 1;
    const x = pad + col * (cellW + pad), y = titleH + row * (cellH + capH + pad);
    g.drawImage(p.img, x, y);
    g.fillStyle = "#c8c8c8";
    g.font = "12px sans-serif";
    p.label.split("\n").forEach((line, i) => g.fillText(line, x, y + cellH + 14 + 14 * i));
  });
  const blob = await new Promise((ok) => canvas.toBlob(ok, "image/png"));
  const a = Object.assign(document.createElement("a"), { href: URL.createObjectURL(blob), download: "shadelab-figure.png" });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
  document.body.dataset.figure = canvas.width + "x" + canvas.height;
}

async function copyCommand() {
  const text = commandFor(state);
  el("command").value = text;
  try {
    await navigator.clipboard.writeText(text);
    setStatus("command copied", false);
  } catch (e) {
    el("command").select();
    setStatus("select the command below and copy it (the clipboard was refused)", false);
  }
  document.body.dataset.copied = String(Number(document.body.dataset.copied || 0) + 1);
}

// ---------- start ----------
async function start() {
  const res = await fetch("/api/models");
  info = await res.json();
  state = decodeState(location.hash.slice(1));
  for (const s of info.shapes) el("shape").append(new Option(s.split(":")[0] + " (" + s + ")", s));
  for (const m of info.models) el("model").append(new Option(m, m));
  if (!info.models.length) el("source").querySelector("[value=model]").disabled = true;
  if (state.src === "model" && !state.model && info.models.length) state.model = info.models[0];
  for (const m of info.illumination) el("lighting").append(new Option(m.name, m.name));
  el("level").max = Math.min(128, info.limits.max_level);

  for (const [id, key] of [["source", "src"], ["shape", "shape"], ["model", "model"], ["size", "size"], ["terms", "terms"]]) {
    const input = el(id);
    input.addEventListener("change", () => changed((s) => {
      s[key] = input.value;
      if (key === "src" && s.src === "model" && !s.model) s.model = info.models[0] || "";
      if (key === "src" || key === "shape" || key === "model") { s.eye = s.target = null; framed = null; }
    }));
    syncers.push(() => { input.value = state[key]; });
  }
  el("lighting").addEventListener("change", () => changed((s) => { s.lighting = el("lighting").value; }));
  syncers.push(() => { el("lighting").value = state.lighting; buildParams(); });
  syncers.push(bindRange("level", "level", 0), bindRange("ka", "ka"), bindRange("kd", "kd"), bindRange("ks", "ks"),
               bindRange("m", "m", 0), bindRange("ia", "ia"));
  buildLights();
  el("reset-view").addEventListener("click", () => changed((s) => { s.eye = s.target = null; framed = null; }));
  el("download").addEventListener("click", downloadFigure);
  el("copy").addEventListener("click", copyCommand);
  el("controls").addEventListener("submit", (e) => e.preventDefault());
  syncControls();
  inputTime = performance.now();
  update();
}

// For tests and the latency benchmark.
window.shadelab = { get state() { return state; }, stats,
  settled: () => !inFlight && !stale && state !== null && shownState === encodeState(state), panels: () => shown.map((p) => ({ kind: p.kind, label: p.label, request: p.request })), commandFor: () => commandFor(state) };
start().catch((e) => setStatus("could not start: " + e, true));
