// MultiBotGPT dashboard: live map, camera, log, command box, STOP, manual control, trials.
// Plain JS, no build step. Talks to multibot/ui/server.py (REST + one WebSocket).
"use strict";

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const cookieToken = (document.cookie.match(/(?:^|; )multibot_token=([^;]*)/) || [])[1];
const TOKEN = params.get("token") || (cookieToken && decodeURIComponent(cookieToken)) || null;
const withToken = (url) => TOKEN ? url + (url.includes("?") ? "&" : "?") + "token=" + encodeURIComponent(TOKEN) : url;

// grids: each UGV's map picture by robot name; drawn: what the last frame of the map showed
const ui = { world: null, state: null, trails: { uav: [], ugv: [] }, grids: {}, gridVersions: {},
             camRobot: null, drawn: null, connected: false, dirty: true, lastSeq: 0 };
window.multibot = ui;  // for tests and the curious operator

// ------------------------------------------------------------------ REST
async function api(path, body) {
  const opts = { method: body === undefined ? "GET" : "POST", headers: {} };
  if (TOKEN) opts.headers["X-Multibot-Token"] = TOKEN;
  if (body !== undefined) { opts.headers["Content-Type"] = "application/json"; opts.body = JSON.stringify(body); }
  const res = await fetch(path, opts);
  let data = {};
  try { data = await res.json(); } catch (e) { /* empty body */ }
  if (!res.ok && data.status === undefined) data.status = "error";
  if (!res.ok && !data.reason) data.reason = (data.detail && JSON.stringify(data.detail)) || res.statusText;
  return data;
}

// ------------------------------------------------------------------ log
function fmtTime(t) { return new Date(t * 1000).toLocaleTimeString([], { hour12: false }); }
function addLog(ev) {
  if (ev.seq && ev.seq <= ui.lastSeq) return;
  if (ev.seq) ui.lastSeq = ev.seq;
  const li = document.createElement("li");
  li.className = ev.kind === "command" ? "command" : ev.level;
  li.dataset.kind = ev.kind;
  const time = document.createElement("time");
  time.textContent = fmtTime(ev.time || Date.now() / 1000);
  li.append(time, document.createTextNode(ev.text));
  const log = $("log");
  const atBottom = log.scrollHeight - log.scrollTop - log.clientHeight < 40;
  log.append(li);
  while (log.children.length > 600) log.firstChild.remove();
  if (atBottom) log.scrollTop = log.scrollHeight;
}
function localNote(text, level = "warning") { addLog({ kind: "local", level, text, time: Date.now() / 1000 }); }

// ------------------------------------------------------------------ live connection
let backoff = 500;
function connect() {
  const proto = location.protocol === "https:" ? "wss:" : "ws:";
  const ws = new WebSocket(withToken(`${proto}//${location.host}/ws`));
  ws.onopen = () => { ui.connected = true; backoff = 500; setConn(); };
  ws.onclose = () => { ui.connected = false; setConn(); setTimeout(connect, backoff); backoff = Math.min(backoff * 2, 5000); };
  ws.onmessage = (msg) => {
    const data = JSON.parse(msg.data);
    if (data.type === "hello") { ui.world = data.world; data.log.forEach(addLog); ui.dirty = true; }
    else if (data.type === "state") { (data.events || []).forEach(addLog); onState(data); }
    else if (data.type === "events") (data.events || []).forEach(addLog);
  };
}
function setConn() { const c = $("conn"); c.textContent = ui.connected ? "live" : "offline"; c.className = "pill " + (ui.connected ? "on" : "off"); }

// ------------------------------------------------------------------ state -> page
const MODE_TEXT = { multibotgpt: "off in MultiBotGPT Control", mix: "you drive the UGV; MultiBotGPT flies the UAV", participant: "you drive both robots" };
// a fleet: a row per robot (uav and ugv have theirs in the page; uav1, uav2, ... get one each)
function robotRow(name) {
  let row = $("row-" + name);
  if (!row) {
    row = $("robots").querySelector("tbody").insertRow();
    row.id = "row-" + name;
    row.innerHTML = '<td></td><td class="st">–</td><td class="x">–</td><td class="y">–</td><td class="z">–</td><td class="yaw">–</td>';
    row.cells[0].textContent = name;
    for (const plain of ["uav", "ugv"]) { const p = $("row-" + plain); if (p && !(plain in ui.state.robots)) p.hidden = true; }
  }
  return row;
}

function onState(s) {
  ui.state = s; ui.dirty = true;
  $("clock").textContent = `t = ${s.t.toFixed(1)} s` + (s.realtime_factor && s.realtime_factor !== 1 ? ` (×${s.realtime_factor})` : "");
  const busy = $("busy");
  busy.textContent = !s.busy ? "idle" : (s.planning ? "planning…" : "running")
    + (s.queue.length ? ` · ${s.queue.length} queued` : "");
  busy.className = "pill " + (s.busy ? "busy" : "idle");
  if (document.activeElement !== $("mode")) $("mode").value = s.mode;
  for (const name of Object.keys(s.robots)) {
    const r = s.robots[name];
    const row = robotRow(name);
    row.querySelector(".st").textContent = r.state || "–";
    row.querySelector(".x").textContent = r.x.toFixed(2);
    row.querySelector(".y").textContent = r.y.toFixed(2);
    row.querySelector(".z").textContent = r.z.toFixed(2);
    row.querySelector(".yaw").textContent = (r.yaw * 180 / Math.PI).toFixed(0);
    row.dataset.x = r.x; row.dataset.y = r.y;
    const trail = (ui.trails[name] ||= []), last = trail[trail.length - 1];
    if (!last || Math.hypot(last[0] - r.x, last[1] - r.y) > 0.05) { trail.push([r.x, r.y]); if (trail.length > 800) trail.shift(); }
  }
  const cur = s.current, prog = $("progress");
  $("task").textContent = cur ? `${cur.index}/${cur.total} ${cur.task}` : "no task";
  prog.hidden = !cur;
  if (cur) {
    const known = typeof cur.progress === "number";
    prog.classList.toggle("indeterminate", !known);
    $("progress-bar").style.width = known ? `${Math.round(cur.progress * 100)}%` : "30%";
  }
  $("found").textContent = "landmarks found: " + (s.landmarks.length
    ? s.landmarks.map((l) => `${l.number} at (${l.x.toFixed(2)}, ${l.y.toFixed(2)})`).join(" · ") : "none");
  updateCameraChoice(s);
  const seen = (ui.camRobot && s.detections_by ? s.detections_by[ui.camRobot] : s.detections) || [];
  $("detections").textContent = seen.length
    ? seen.map((d) => `${d.number} (${Math.round(d.confidence * 100)}%)`).join(", ") : "no detections";
  const allowed = new Set(s.manual.allowed);
  document.querySelectorAll(".pad").forEach((p) => p.classList.toggle("disabled", !allowed.has(p.dataset.robot)));
  updatePadChoice(s.manual.robots || {});
  $("manual-who").textContent = MODE_TEXT[s.mode] || "";
  for (const [name, meta] of Object.entries(s.grids || {}))
    if (meta.version !== ui.gridVersions[name]) loadGrid(name, meta);
  updateTrial(s.trial);
}

function loadGrid(name, meta) {
  ui.gridVersions[name] = meta.version;
  const img = new Image();
  img.onload = () => { ui.grids[name] = { img, meta }; ui.dirty = true; };
  img.src = withToken(`/api/grid.png?robot=${encodeURIComponent(name)}&v=${meta.version}`);
}

// ------------------------------------------------------------------ map
const canvas = $("map"), ctx = canvas.getContext("2d");
function resize() {
  const r = canvas.getBoundingClientRect(), dpr = window.devicePixelRatio || 1;
  canvas.width = Math.max(1, Math.round(r.width * dpr)); canvas.height = Math.max(1, Math.round(r.height * dpr));
  ui.dirty = true;
}
new ResizeObserver(resize).observe(canvas);

function draw() {
  requestAnimationFrame(draw);
  if (!ui.dirty || !ui.world) return;
  ui.dirty = false;
  const W = canvas.width, H = canvas.height, size = ui.world.arena.size, half = size / 2;
  const pad = 0.04 * Math.min(W, H), scale = (Math.min(W, H) - 2 * pad) / size;
  const ox = W / 2, oy = H / 2;
  const X = (x) => ox + x * scale, Y = (y) => oy - y * scale;  // arena frame: y north = up
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.clearRect(0, 0, W, H);
  // floor and 1 m grid
  ctx.fillStyle = "#141b22"; ctx.fillRect(X(-half), Y(half), size * scale, size * scale);
  ctx.lineWidth = 1;
  for (let v = -Math.floor(half); v <= half; v += 1) {
    ctx.strokeStyle = v % 5 === 0 ? "#2b3744" : "#1b242d";
    ctx.beginPath(); ctx.moveTo(X(v), Y(-half)); ctx.lineTo(X(v), Y(half)); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(X(-half), Y(v)); ctx.lineTo(X(half), Y(v)); ctx.stroke();
  }
  // occupancy grids as they grow: every UGV's, one over the other (the merged map)
  const drawn = { robots: [], labels: [], paths: [], routes: [], grids: [] };
  for (const [name, grid] of Object.entries(ui.grids)) {
    const e = grid.meta.extent;  // [xmin, xmax, ymin, ymax], image north-up
    ctx.globalAlpha = 0.75; ctx.imageSmoothingEnabled = false;
    ctx.drawImage(grid.img, X(e[0]), Y(e[3]), (e[1] - e[0]) * scale, (e[3] - e[2]) * scale);
    ctx.globalAlpha = 1;
    drawn.grids.push(name);
  }
  // obstacles (boxes: centre x, y, size w, h, yaw)
  ctx.fillStyle = "#55606c"; ctx.strokeStyle = "#8a97a4";
  for (const o of ui.world.obstacles) {
    ctx.save(); ctx.translate(X(o.x), Y(o.y)); ctx.rotate(-(o.yaw || 0));
    ctx.fillRect(-o.w * scale / 2, -o.h * scale / 2, o.w * scale, o.h * scale);
    ctx.strokeRect(-o.w * scale / 2, -o.h * scale / 2, o.w * scale, o.h * scale);
    ctx.restore();
  }
  // arena walls
  ctx.strokeStyle = "#9fb0c0"; ctx.lineWidth = 2; ctx.strokeRect(X(-half), Y(half), size * scale, size * scale);
  // true stickers, faintly (simulator truth); hidden while a trial runs, not to give it away
  const sticker = 0.8 * scale;
  const trialOn = ui.state && ui.state.trial && ui.state.trial.running;
  ctx.font = `${Math.max(9, sticker * 0.7)}px sans-serif`; ctx.textAlign = "center"; ctx.textBaseline = "middle";
  for (const l of ($("truth").checked && !trialOn) ? ui.world.landmarks : []) {
    ctx.save(); ctx.translate(X(l.x), Y(l.y)); ctx.rotate(-(l.yaw || 0));
    ctx.setLineDash([3, 3]); ctx.strokeStyle = "#ffffff40"; ctx.lineWidth = 1;
    ctx.strokeRect(-sticker / 2, -sticker / 2, sticker, sticker); ctx.setLineDash([]);
    ctx.fillStyle = "#ffffff44"; ctx.fillText(String(l.number), 0, 0);
    ctx.restore();
  }
  const s = ui.state;
  if (s) {
    const many = Object.keys(s.robots).length > 2;
    // each UGV's planned path (in a fleet with its name at the goal)
    for (const [name, path] of Object.entries(s.paths || {})) {
      if (!path || path.length < 2) continue;
      ctx.strokeStyle = "#ab47bc"; ctx.lineWidth = 2.5; ctx.setLineDash([8, 5]);
      ctx.beginPath(); path.forEach((p, i) => (i ? ctx.lineTo(X(p[0]), Y(p[1])) : ctx.moveTo(X(p[0]), Y(p[1])))); ctx.stroke();
      ctx.setLineDash([]);
      const g = path[path.length - 1];
      ctx.fillStyle = "#ab47bc"; ctx.beginPath(); ctx.arc(X(g[0]), Y(g[1]), 5, 0, 2 * Math.PI); ctx.fill();
      if (many) { ctx.font = "11px sans-serif"; ctx.fillText(name, X(g[0]), Y(g[1]) - 10); drawn.labels.push(name + " goal"); }
      drawn.paths.push(name);
    }
    // each searching UAV's route: passed legs dim, the rest dotted
    for (const [name, r] of Object.entries(s.routes || {})) {
      if (!r.route || r.route.length < 2) continue;
      ctx.lineWidth = 1.5; ctx.setLineDash([2, 4]);
      r.route.forEach((p, i) => {
        if (!i) return;
        const q = r.route[i - 1];
        ctx.strokeStyle = i <= r.next ? "#4fc3f733" : "#4fc3f7aa";
        ctx.beginPath(); ctx.moveTo(X(q[0]), Y(q[1])); ctx.lineTo(X(p[0]), Y(p[1])); ctx.stroke();
      });
      ctx.setLineDash([]);
      drawn.routes.push(name);
    }
    // trails
    for (const [name, t] of Object.entries(ui.trails)) {
      if (t.length < 2) continue;
      const color = name.startsWith("uav") ? "#4fc3f766" : "#ffb74d66";
      ctx.strokeStyle = color; ctx.lineWidth = 1.5; ctx.beginPath();
      t.forEach((p, i) => (i ? ctx.lineTo(X(p[0]), Y(p[1])) : ctx.moveTo(X(p[0]), Y(p[1])))); ctx.stroke();
    }
    // landmarks found, prominently
    for (const l of s.landmarks) {
      const r = Math.max(9, 0.45 * scale);
      ctx.fillStyle = "#66bb6a"; ctx.strokeStyle = "#fff"; ctx.lineWidth = 2;
      ctx.beginPath(); ctx.arc(X(l.x), Y(l.y), r, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
      ctx.fillStyle = "#000"; ctx.font = `bold ${r * 1.2}px sans-serif`; ctx.fillText(String(l.number), X(l.x), Y(l.y) + 1);
      ctx.fillStyle = "#66bb6a"; ctx.font = "12px sans-serif";
      ctx.fillText(`(${l.x.toFixed(1)}, ${l.y.toFixed(1)})`, X(l.x), Y(l.y) + r + 10);
    }
    // the simulator's true poses, faintly, under the estimates (only a simulator knows them)
    if ($("truth").checked && s.truth) {
      ctx.setLineDash([3, 3]); ctx.strokeStyle = "#ffffff77"; ctx.lineWidth = 1.5;
      for (const p of Object.values(s.truth)) {
        ctx.beginPath(); ctx.arc(X(p.x), Y(p.y), Math.max(8, 0.4 * scale), 0, 2 * Math.PI); ctx.stroke();
      }
      ctx.setLineDash([]);
    }
    // the robots where the robot layer believes they are (its estimates)
    const names = Object.keys(s.robots);
    for (const n of names) if (!n.startsWith("uav")) drawUgv(s.robots[n], X, Y, scale, many ? n : "");
    for (const n of names) if (n.startsWith("uav")) drawUav(s.robots[n], X, Y, scale, many ? n : "");
    drawn.robots = names.filter((n) => s.robots[n]);
    if (many) drawn.labels.push(...drawn.robots);
  }
  ui.drawn = drawn;
}

function drawUgv(r, X, Y, scale, label) {
  if (!r) return;
  if (label) { ctx.fillStyle = "#ffb74d"; ctx.font = "11px sans-serif"; ctx.fillText(label, X(r.x), Y(r.y) + Math.max(14, 0.6 * scale)); }
  const L = Math.max(14, 0.6 * scale), Wd = Math.max(10, 0.45 * scale);
  ctx.save(); ctx.translate(X(r.x), Y(r.y)); ctx.rotate(-r.yaw);
  ctx.fillStyle = "#ffb74d"; ctx.strokeStyle = "#000"; ctx.lineWidth = 1.5;
  ctx.fillRect(-L / 2, -Wd / 2, L, Wd); ctx.strokeRect(-L / 2, -Wd / 2, L, Wd);
  ctx.fillStyle = "#000"; ctx.beginPath(); ctx.moveTo(L / 2, 0); ctx.lineTo(L / 6, -Wd / 3); ctx.lineTo(L / 6, Wd / 3); ctx.fill();
  ctx.restore();
}

function drawUav(r, X, Y, scale, label) {
  if (!r) return;
  const R = Math.max(12, 0.5 * scale), x = X(r.x), y = Y(r.y);
  if (label) { ctx.fillStyle = "#4fc3f7"; ctx.font = "11px sans-serif"; ctx.fillText(label, x, y + R + 12); }
  ctx.save(); ctx.translate(x, y); ctx.rotate(-r.yaw);
  ctx.strokeStyle = "#4fc3f7"; ctx.lineWidth = 2.5;
  ctx.beginPath(); ctx.moveTo(-R * .7, -R * .7); ctx.lineTo(R * .7, R * .7); ctx.moveTo(-R * .7, R * .7); ctx.lineTo(R * .7, -R * .7); ctx.stroke();
  for (const [a, b] of [[1, 1], [1, -1], [-1, 1], [-1, -1]]) { ctx.beginPath(); ctx.arc(a * R * .7, b * R * .7, R * .3, 0, 2 * Math.PI); ctx.stroke(); }
  ctx.fillStyle = "#4fc3f7"; ctx.beginPath(); ctx.moveTo(R * 1.3, 0); ctx.lineTo(R * .5, -R * .3); ctx.lineTo(R * .5, R * .3); ctx.fill();
  ctx.restore();
  ctx.fillStyle = "#4fc3f7"; ctx.font = "11px sans-serif"; ctx.textAlign = "left";
  ctx.fillText(`${r.z.toFixed(1)} m`, x + R + 4, y - R); ctx.textAlign = "center";
}
requestAnimationFrame(draw);

// ------------------------------------------------------------------ camera
// one UAV and one UGV: the UAV's camera; a fleet: a selector over every robot's camera
const cam = $("camera"), camChoice = $("camera-robot");
function updateCameraChoice(s) {
  const names = s.cameras || [];
  camChoice.hidden = names.length < 2;
  if (camChoice.options.length !== names.length || names.some((n, i) => camChoice.options[i].value !== n)) {
    camChoice.replaceChildren(...names.map((n) => new Option(n, n)));
    if (ui.camRobot && names.includes(ui.camRobot)) camChoice.value = ui.camRobot;
  }
  if (names.length < 2) { ui.camRobot = null; return; }
  if (!names.includes(ui.camRobot)) ui.camRobot = names[0];
  $("camera-title").textContent = ui.camRobot.startsWith("ugv") ? "Front camera" : "Downward camera";
}
camChoice.addEventListener("change", () => {
  ui.camRobot = camChoice.value; camChoice.blur();
  cam.classList.remove("live"); cam.removeAttribute("src"); delete cam.dataset.robot;
});
let camBusy = false;
setInterval(() => {
  const s = ui.state;
  if (camBusy || document.hidden || !s || !(s.camera || (s.cameras && s.cameras.length))) return;
  camBusy = true;
  const robot = ui.camRobot, img = new Image();
  img.onload = () => {
    camBusy = false;
    if (robot !== ui.camRobot) return;  // switched meanwhile: not this robot's frame
    cam.src = img.src; cam.classList.add("live");
    if (robot) cam.dataset.robot = robot;
  };
  img.onerror = () => { camBusy = false; };
  const which = robot ? `robot=${encodeURIComponent(robot)}&` : "";
  img.src = withToken(`/api/camera.jpg?${which}ts=${Date.now()}`);
}, 300);

// ------------------------------------------------------------------ commands and STOP
$("command-form").addEventListener("submit", async (ev) => {
  ev.preventDefault();
  const input = $("command"), text = input.value.trim();
  if (!text) return;
  input.value = "";
  const res = await api("/api/command", { text });
  if (res.status === "error") localNote(`not sent: ${res.reason}`, "error");
});
async function stopAll() {
  const b = $("stop"); b.classList.add("flash"); setTimeout(() => b.classList.remove("flash"), 250);
  keys.clear(); document.querySelectorAll(".keys button.held").forEach((x) => x.classList.remove("held"));
  const res = await api("/api/stop", {});
  if (res.status !== "stopped") localNote(`STOP failed: ${res.reason}`, "error");
}
$("stop").addEventListener("click", stopAll);
$("truth").addEventListener("change", () => { ui.dirty = true; });
$("mode").addEventListener("change", async (ev) => {
  const res = await api("/api/mode", { mode: ev.target.value });
  if (res.status !== "ok") localNote(`mode not changed: ${res.reason}`, "error");
  ev.target.blur();
});

// ------------------------------------------------------------------ manual control
const keys = new Set();
const UAV_KEYS = new Set(["w", "a", "s", "d", "r", "f", "q", "e"]);
const UGV_KEYS = new Set(["ArrowUp", "ArrowDown", "ArrowLeft", "ArrowRight"]);
const SPEED = { uav: 2.0, uavZ: 0.8, uavYaw: 0.8, ugv: 0.8, ugvTurn: 1.0 };  // [m/s], [rad/s]
const typing = () => ["INPUT", "SELECT", "TEXTAREA"].includes(document.activeElement.tagName);
const normKey = (k) => (k.length === 1 ? k.toLowerCase() : k);
function manualAllowed(kind) { return ui.state && ui.state.manual.allowed.includes(kind); }
// which robot each pad drives (a pad per type; a fleet: a selector, the first robot by default)
const padRobot = { uav: "uav", ugv: "ugv" };
function updatePadChoice(robots) {
  document.querySelectorAll(".pad-robot").forEach((sel) => {
    const kind = sel.dataset.type, names = robots[kind] || [];
    sel.hidden = names.length < 2;
    if (sel.options.length !== names.length || names.some((n, i) => sel.options[i].value !== n)) {
      sel.replaceChildren(...names.map((n) => new Option(n, n)));
      if (names.includes(padRobot[kind])) sel.value = padRobot[kind];
    }
    if (names.length && !names.includes(padRobot[kind])) { padRobot[kind] = names[0]; sel.value = names[0]; }
  });
}
document.querySelectorAll(".pad-robot").forEach((sel) => sel.addEventListener("change", async () => {
  const kind = sel.dataset.type, before = padRobot[kind];
  padRobot[kind] = sel.value; sel.blur();
  if (wasMoving[kind]) {  // the robot driven so far stops now, not at its dead-man timeout
    wasMoving[kind] = false;
    await api("/api/manual", { robot: before, vx: 0, vy: 0, vz: 0, wz: 0 });
  }
}));

document.addEventListener("keydown", (ev) => {
  if (ev.key === "Escape") { ev.preventDefault(); stopAll(); return; }
  if (typing()) return;
  const k = normKey(ev.key);
  if ((k === "t" || k === "g") && !ev.repeat && manualAllowed("uav")) {
    api("/api/manual", { robot: padRobot.uav, action: k === "t" ? "takeoff" : "land" })
      .then((res) => { if (res.status !== "ok") localNote(res.reason, "error"); });
    return;
  }
  if (UAV_KEYS.has(k) || UGV_KEYS.has(k)) { ev.preventDefault(); keys.add(k); }
});
document.addEventListener("keyup", (ev) => keys.delete(normKey(ev.key)));
window.addEventListener("blur", () => keys.clear());
document.querySelectorAll(".keys button[data-key]").forEach((b) => {
  const down = (ev) => { ev.preventDefault(); keys.add(b.dataset.key); b.classList.add("held"); };
  const up = () => { keys.delete(b.dataset.key); b.classList.remove("held"); };
  b.addEventListener("pointerdown", down); b.addEventListener("pointerup", up);
  b.addEventListener("pointerleave", up); b.addEventListener("pointercancel", up);
});
document.querySelectorAll(".keys button[data-action]").forEach((b) => b.addEventListener("click", async () => {
  const res = await api("/api/manual", { robot: padRobot.uav, action: b.dataset.action });
  if (res.status !== "ok") localNote(res.reason, "error");
}));

const wasMoving = { uav: false, ugv: false };  // per pad (robot type)
function manualCommand(kind) {
  const h = (k) => (keys.has(k) ? 1 : 0), robot = padRobot[kind];
  if (kind === "uav") return { robot, vx: SPEED.uav * (h("d") - h("a")), vy: SPEED.uav * (h("w") - h("s")),
                                vz: SPEED.uavZ * (h("r") - h("f")), wz: SPEED.uavYaw * (h("q") - h("e")) };
  return { robot, vx: SPEED.ugv * (h("ArrowUp") - h("ArrowDown")), wz: SPEED.ugvTurn * (h("ArrowLeft") - h("ArrowRight")) };
}
setInterval(async () => {
  for (const kind of ["uav", "ugv"]) {
    if (!manualAllowed(kind)) { wasMoving[kind] = false; continue; }
    const cmd = manualCommand(kind), moving = cmd.vx || cmd.vy || cmd.vz || cmd.wz;
    if (moving || wasMoving[kind]) {
      wasMoving[kind] = !!moving;
      const res = await api("/api/manual", cmd);
      if (res.status !== "ok") { localNote(res.reason, "error"); keys.clear(); }
    }
  }
}, 100);

// ------------------------------------------------------------------ trials and questionnaire
let answered = null;
function updateTrial(t) {
  const running = t && t.running;
  $("trial-start").disabled = !!running;
  $("trial-done").disabled = $("trial-abort").disabled = !running;
  $("timer").textContent = t ? `${t.elapsed.toFixed(1)} s` : "0.0 s";
  $("trial-state").textContent = !t ? "none running"
    : running ? `#${t.trial} ${t.condition_name}` + (t.target ? ` · find ${t.target}, bring the UGV there` : "")
    : `#${t.trial} ${t.success ? "done" : "given up"} in ${t.elapsed.toFixed(1)} s`;
  if (t && !running && t.awaiting_answers && answered !== t.trial && !$("questionnaire").open) {
    $("q-trial").textContent = "#" + t.trial; $("q-time").textContent = `${t.elapsed.toFixed(1)} s`;
    $("questionnaire").showModal();
  }
}
$("trial-start").addEventListener("click", async () => {
  const res = await api("/api/trial/start", { condition: $("mode").value, participant: $("participant").value });
  if (res.status !== "ok") localNote(res.reason, "error");
});
$("trial-done").addEventListener("click", () => api("/api/trial/finish", { success: true }));
$("trial-abort").addEventListener("click", () => api("/api/trial/finish", { success: false, reason: "given up" }));
for (const id of ["q-perf", "q-cons"]) $(id).addEventListener("input", (e) => { $(id + "-out").textContent = e.target.value; });
$("q-form").addEventListener("submit", async (ev) => {
  if (ev.submitter && ev.submitter.value === "skip") {  // kept without scores in the results file
    answered = ui.state && ui.state.trial ? ui.state.trial.trial : answered;
    localNote("questionnaire skipped: the trial's time is kept without scores", "warning");
    return;
  }
  const res = await api("/api/trial/answer", { self_evaluation: +$("q-perf").value, consumption: +$("q-cons").value });
  if (res.status === "ok") { answered = res.trial.trial; localNote(`trial #${res.trial.trial} saved to ${res.results}`, "success"); }
  else localNote(res.reason, "error");
});

connect();
