// The match viewer: the field, the timeline and each robot's behaviour from the page data that
// behaviors/viewer/loader.py makes of a match log. Every text from the log reaches the page
// through textContent or an attribute, never as HTML.

const SPEEDS = [0.25, 0.5, 1, 2, 4, 8, 16];
const PAGE_FORMAT = 2;
const POLL_MS = 1000;
const TRANSITIONS_SHOWN = 8;
const RESULTS_SHOWN = 200;
const PANEL_MS = 100;  // the behaviour panels follow a running or scrubbed time this often
const TEAM_COLORS = { red: "#d7263d", blue: "#1b6fd8", yellow: "#e6b800", skyblue: "#35a7e8",
  black: "#222", white: "#eee", green: "#2a9d4b", orange: "#f08c00", purple: "#7b3fb5" };
const PALETTE = ["#d7263d", "#1b6fd8", "#2a9d4b", "#f08c00", "#7b3fb5", "#00897b"];
const STATE_COLORS = { INITIAL: "#b0bec5", READY: "#64b5f6", SET: "#ffd54f", PLAYING: "#66bb6a",
  FINISHED: "#455a64" };
const ROLE_PALETTE = ["#e6194b", "#3cb44b", "#4363d8", "#f58231", "#911eb4", "#42d4f4",
  "#f032e6", "#9a6324", "#808000", "#000075"];
const MARK_STYLE = { goal: ["#c79100", 1.0], kick: ["#607d8b", 0.45], penalty: ["#c62828", 0.8],
  unpenalized: ["#2e7d32", 0.6], ball_out: ["#1565c0", 0.6], ball_stuck: ["#6d4c41", 0.6] };

const $ = (id) => document.getElementById(id);

// -- data ----------------------------------------------------------------------------------

// The match as the page holds it: `match`, `marks`, `roles`, `links`, `end` and `error` as the
// loader sent them; `frames` (columns) decoded here; per robot index, `index` (its tables, trees,
// tree changes and cooperative states, and its records not read yet) and `behaviour` (its
// records decoded, made when the robot is first selected).
const model = { match: null, frames: null, marks: [], roles: [], index: {}, behaviour: {},
  links: [], end: null, error: null };
const derived = { roles: [], bands: [], links: new Map(), roleColors: new Map() };

// Append a chunk to the model: lists grow, objects merge, other values are replaced.
function append(target, chunk) {
  for (const key of Object.keys(chunk)) {
    const value = chunk[key];
    const have = target[key];
    if (Array.isArray(value) && Array.isArray(have)) {
      for (const item of value) have.push(item);
    } else if (isObject(value) && isObject(have)) {
      append(have, value);
    } else {
      target[key] = value;
    }
  }
}

function isObject(value) {
  return value !== null && typeof value === "object" && !Array.isArray(value);
}

// The index of the last element of the sorted `values` that is <= x (-1 when none).
function lastAtOrBefore(values, x, key = (v) => v) {
  let lo = 0;
  let hi = values.length - 1;
  let found = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (key(values[mid]) <= x) { found = mid; lo = mid + 1; } else { hi = mid - 1; }
  }
  return found;
}

// The value of a [cycle, value] change list at cycle k (undefined when none yet).
function valueAt(changes, k) {
  if (!changes) return undefined;
  const i = lastAtOrBefore(changes, k, (c) => c[0]);
  return i < 0 ? undefined : changes[i];
}

// -- decoding the log's frames and behaviour records (docs/match_log.md) --------------------

const decoder = { robotIndex: new Map(), played: 0, last: null };

// Frames arrive as columns (loader.py): flat lists appended to the model's; the clock, which
// counts the playing time of the half down, is the one column made here.
function takeFrames(columns) {
  if (!model.frames) {
    model.frames = { tick: [], time: [], state: [], half: [], score: [], clock: [], ball: [],
      robots: [], estimates: [] };
  }
  const f = model.frames;
  const n = columns.time.length;
  for (const name of ["tick", "time", "state", "half", "score", "ball", "robots", "estimates"]) {
    const column = columns[name];
    if (!Array.isArray(column)) throw new Error(`the page data is damaged (frames.${name})`);
    const target = f[name];
    for (let i = 0; i < column.length; i++) target.push(column[i]);
  }
  for (let i = 0; i < n; i++) {
    const time = columns.time[i];
    const state = columns.state[i];
    const half = columns.half[i];
    if (decoder.last) {
      const [lastTime, lastState, lastHalf] = decoder.last;
      if (half !== lastHalf) decoder.played = 0;
      else if (lastState === "PLAYING") decoder.played += time - lastTime;
    }
    decoder.last = [time, state, half];
    f.clock.push(Math.max(0, model.match.half_duration - decoder.played));
  }
}

function newBehaviour(tables) {
  return {
    tables: { team: String(tables.team ?? ""), agent: String(tables.agent ?? ""),
      inputs: tables.inputs ?? [], inputParams: isObject(tables.input_params) ? tables.input_params : {},
      outputs: tables.outputs ?? [], internals: tables.internals ?? [], coop: tables.coop ?? [],
      branches: tables.branches ?? [] },
    trees: new Map(),
    cycles: { tick: [], time: [], cycle: [], tree: [], times: [], params: [], branches: [] },
    transitions: [], read: [], inputs: {}, outputs: {}, internals: {}, calls: [], coop: [],
    priorities: [], priorityKey: "",
  };
}

// A cooperative message ([executing, entering, in_option], indices into the coop table).
function message(value) {
  const lists = Array.isArray(value) ? value : [];
  const list = (i) => (Array.isArray(lists[i]) ? lists[i] : []);
  return { executing: list(0), entering: list(1), inOption: list(2) };
}

// One cycle record (docs/match_log.md): its columns, and the lists of what changed, by cycle
// index k. Fields left out are those of the previous cycle (times: advanced by the time since).
function addCycle(b, robot, record, data) {
  const c = b.cycles;
  const k = c.time.length;
  let tree = data.tree ?? (k ? c.tree[k - 1] : undefined);  // left out: the previous cycle's
  if (isObject(tree)) {
    b.trees.set(tree.id, Array.isArray(tree.nodes) ? tree.nodes : []);
    tree = tree.id;
  }
  const elapsed = k ? Math.round(1000 * (record.time - c.time[k - 1])) : 0;
  c.tick.push(record.tick);
  c.time.push(record.time);
  c.cycle.push(data.cycle ?? k + 1);
  c.tree.push(tree);
  c.times.push(data.times ?? (k ? c.times[k - 1].map((t) => t + elapsed) : []));
  c.params.push(data.params ?? (k ? c.params[k - 1] : []));
  c.branches.push(data.branches ?? (k ? c.branches[k - 1] : []));
  for (const t of Array.isArray(data.transitions) ? data.transitions : []) {
    b.transitions.push([k, t.option, t.from, t.to, t.branch ?? -1, Boolean(t.activated),
      typeof t.blocked === "string" ? t.blocked : null]);
  }
  if (Array.isArray(data.read)) b.read.push([k, data.read]);
  for (const column of ["inputs", "outputs", "internals"]) {
    if (!isObject(data[column])) continue;
    const changes = b[column];
    for (const index in data[column]) (changes[index] ||= []).push([k, data[column][index]]);
  }
  if (Array.isArray(data.calls)) b.calls.push([k, data.calls]);
  if (isObject(data.coop)) b.coop.push([k, data.coop]);
  // priorities: in the cycles where this robot or a teammate enters a cooperative state
  const entering = data.priority !== undefined || data.priorities !== undefined;
  if (entering || b.priorityKey) {
    const priorities = { own: data.priority, received: isObject(data.priorities) ? data.priorities : {} };
    const key = entering ? JSON.stringify(priorities) : "";
    if (key !== b.priorityKey) {
      b.priorityKey = key;
      b.priorities.push([k, priorities]);
    }
  }
}

// A robot's behaviour records are read when the page first needs them (its panels): from the
// page file's element for that robot, or from the server (and again as a live log grows).
function decodeRecords(robot, records) {
  let b = model.behaviour[String(robot)];
  for (const record of records) {
    const data = record.data;
    if (!isObject(data)) continue;
    if (!b && isObject(data.behaviour)) b = model.behaviour[String(robot)] = newBehaviour(data.behaviour);
    if (b && data.kind === "cycle") addCycle(b, robot, record, data);
  }
  const index = model.index[String(robot)];
  index.loaded += records.length;
  view.dirty = true;
}

function loadRecords(robot) {
  const index = model.index[String(robot)];
  if (!index || index.loading || index.loaded >= index.available) return;
  const element = document.getElementById(`records-${robot}`);
  if (element) {
    decodeRecords(robot, JSON.parse(element.textContent));
    element.remove();
    return;
  }
  index.loading = true;
  fetch(`records?robot=${robot}&from=${index.loaded}`, { cache: "no-store" })
    .then((response) => {
      if (!response.ok) throw new Error(`the viewer server answered ${response.status}`);
      return response.json();
    })
    .then((records) => decodeRecords(robot, records))
    .catch((error) => showMessage(`Cannot read ${robotName(robot)}'s records: ${error.message}`))
    .finally(() => { index.loading = false; });
}

function behaviourOf(robot) {
  loadRecords(robot);
  return model.behaviour[String(robot)] || null;
}

// A chunk's part of each robot's behaviour: its index grows; records read are brought up to date.
function takeBehaviour(parts) {
  for (const [key, part] of Object.entries(parts)) {
    const index = (model.index[key] ||= { tables: null, trees: new Map(), treeSets: new Map(),
      shape: [], coop: [], available: 0, loaded: 0, loading: false });
    if (isObject(part.tables) && !index.tables) index.tables = part.tables;
    for (const [id, nodes] of part.trees || []) index.trees.set(id, Array.isArray(nodes) ? nodes : []);
    for (const item of part.shape || []) index.shape.push(item);
    for (const item of part.coop || []) index.coop.push(item);
    if (Number.isInteger(part.records)) index.available = Math.max(index.available, part.records);
    if (model.behaviour[key]) loadRecords(Number(key));
  }
}

function derive() {
  const match = model.match;
  const n = match.robots.length;
  derived.roles = Array.from({ length: n }, () => []);
  for (const [robot, time, role] of model.roles) {
    if (robot >= 0 && robot < n) derived.roles[robot].push([time, role]);
  }
  derived.bands = [];
  const frames = model.frames;
  if (frames) {
    let start = 0;
    for (let i = 1; i <= frames.time.length; i++) {
      if (i === frames.time.length || frames.state[i] !== frames.state[start]) {
        const end = i < frames.time.length ? frames.time[i] : frames.time[i - 1];
        derived.bands.push([frames.time[start], end, frames.state[start]]);
        start = i;
      }
    }
  }
  derived.links = new Map();
  for (const [team, kind, name, href] of model.links) derived.links.set(`${team}|${kind}|${name}`, href);
}

function endTime() {
  const times = model.frames ? model.frames.time : [];
  return times.length ? times[times.length - 1] : 0;
}

function teamColor(team) {
  const name = model.match.teams[team];
  return TEAM_COLORS[name] || PALETTE[team % PALETTE.length];
}

// Roles take the palette's colours in the order they first appear in the match.
function roleColor(role) {
  if (!derived.roleColors.has(role)) {
    derived.roleColors.set(role, ROLE_PALETTE[derived.roleColors.size % ROLE_PALETTE.length]);
  }
  return derived.roleColors.get(role);
}

function roleAt(robot, time) {
  const roles = derived.roles[robot] || [];
  const i = lastAtOrBefore(roles, time, (r) => r[0]);
  return i < 0 ? "" : roles[i][1];
}

function robotName(index) {
  const robot = model.match.robots[index];
  return robot ? robot.key : `robot ${index + 1}`;
}

// -- view state ----------------------------------------------------------------------------

const view = {
  time: 0, playing: false, speed: 1, selected: -1, dirty: true, lastFrame: null,
  showPose: [], showBall: [], labels: true, following: false,
  labelBoxes: [], robotsDrawn: [], draws: 0, drawMs: 0, results: [], resultIndex: -1,
  panelsAt: -Infinity, panelsStale: false,
  timings: {},  // ms: parse (the page file's data), fetch (the served data), decode
  panelKey: "",
};

// Go to `time`; the panels follow at once unless the scrubber is being dragged.
function seek(time, dragging = false) {
  view.time = Math.min(Math.max(time, 0), endTime());
  view.following = false;
  view.dirty = true;
  if (!dragging) view.panelsAt = -Infinity;
}

function select(index) {
  if (!model.match || index < 0 || index >= model.match.robots.length) return;
  view.selected = index;
  view.dirty = true;
  view.panelsAt = -Infinity;
}

function setPlaying(on) {
  view.playing = on;
  if (on && view.time >= endTime()) view.time = 0;
  $("play").textContent = on ? "Pause" : "Play";
  view.dirty = true;
}

function setSpeed(speed) {
  view.speed = speed;
  $("speed").value = String(speed);
}

// -- the field -----------------------------------------------------------------------------

function fieldTransform(canvas) {
  const f = model.match.field;
  const w = canvas.width;
  const h = canvas.height;
  const spanX = f.length + 2 * (f.border + f.goal_depth * 0.2);
  const spanY = f.width + 2 * (f.border + 0.3);
  const scale = Math.min(w / spanX, h / spanY);
  return { scale, cx: w / 2, cy: h / 2,
    x: (x) => w / 2 + x * scale, y: (y) => h / 2 - y * scale };
}

function sizeCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  const w = Math.max(1, Math.round(canvas.clientWidth * dpr));
  const h = Math.max(1, Math.round(canvas.clientHeight * dpr));
  if (canvas.width !== w || canvas.height !== h) {
    canvas.width = w;
    canvas.height = h;
    return true;
  }
  return false;
}

// The field is drawn once into its own canvas for each size, then copied every frame.
const fieldLayer = document.createElement("canvas");

function drawField(ctx, tf) {
  if (fieldLayer.width !== ctx.canvas.width || fieldLayer.height !== ctx.canvas.height) {
    fieldLayer.width = ctx.canvas.width;
    fieldLayer.height = ctx.canvas.height;
    drawFieldLines(fieldLayer.getContext("2d"), tf);
  }
  ctx.drawImage(fieldLayer, 0, 0);
}

function drawFieldLines(ctx, tf) {
  const f = model.match.field;
  const s = tf.scale;
  ctx.fillStyle = "#dfe5ea";
  ctx.fillRect(0, 0, ctx.canvas.width, ctx.canvas.height);
  const hl = f.length / 2 + f.border;
  const hw = f.width / 2 + f.border;
  ctx.fillStyle = "#3f8f3f";
  ctx.fillRect(tf.x(-hl), tf.y(hw), 2 * hl * s, 2 * hw * s);
  for (const goal of f.goals) {
    const sign = goal.x > 0 ? 1 : -1;
    ctx.fillStyle = TEAM_COLORS[goal.color] || "#ccc";
    const x0 = tf.x(goal.x);
    const x1 = tf.x(goal.x + sign * f.goal_depth);
    ctx.fillRect(Math.min(x0, x1), tf.y(goal.width / 2), Math.abs(x1 - x0), goal.width * s);
    ctx.fillStyle = "#fff";
    for (const py of [goal.width / 2, -goal.width / 2]) {
      ctx.beginPath();
      ctx.arc(tf.x(goal.x), tf.y(py), Math.max(2, f.post_radius * s), 0, 2 * Math.PI);
      ctx.fill();
    }
  }
  ctx.strokeStyle = "#f5f5f5";
  ctx.lineWidth = Math.max(1, f.line_width * s);
  ctx.beginPath();
  for (const [x0, y0, x1, y1] of f.lines) {
    ctx.moveTo(tf.x(x0), tf.y(y0));
    ctx.lineTo(tf.x(x1), tf.y(y1));
  }
  for (const [x, y, r] of f.circles) {
    ctx.moveTo(tf.x(x) + r * s, tf.y(y));
    ctx.arc(tf.x(x), tf.y(y), r * s, 0, 2 * Math.PI);
  }
  ctx.stroke();
  for (const beacon of f.beacons) {
    const r = Math.max(4, f.beacon_radius * s * 1.6);
    const [upper, lower] = beacon.colors;
    ctx.fillStyle = TEAM_COLORS[upper] || "#ccc";
    ctx.beginPath();
    ctx.arc(tf.x(beacon.x), tf.y(beacon.y), r, Math.PI, 2 * Math.PI);
    ctx.fill();
    ctx.fillStyle = TEAM_COLORS[lower] || "#ccc";
    ctx.beginPath();
    ctx.arc(tf.x(beacon.x), tf.y(beacon.y), r, 0, Math.PI);
    ctx.fill();
    ctx.strokeStyle = "#333";
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.arc(tf.x(beacon.x), tf.y(beacon.y), r, 0, 2 * Math.PI);
    ctx.stroke();
  }
}

function wrapAngle(a) {
  return a - 2 * Math.PI * Math.floor((a + Math.PI) / (2 * Math.PI));
}

// Robot rows at `time`, between the two logged frames around it (no blending across a jump).
function posesAt(time) {
  const frames = model.frames;
  const i = Math.max(0, lastAtOrBefore(frames.time, time));
  const j = Math.min(i + 1, frames.time.length - 1);
  const n = model.match.robots.length;
  const rows = frames.robots;
  const ai = 5 * n * i;
  const bi = 5 * n * j;
  const span = frames.time[j] - frames.time[i];
  const alpha = j > i && span > 0 ? Math.min(1, Math.max(0, (time - frames.time[i]) / span)) : 0;
  const poses = [];
  for (let r = 0; r < n; r++) {
    const a = ai + 5 * r;
    const b = bi + 5 * r;
    let [x, y, theta, pan] = [rows[a], rows[a + 1], rows[a + 2], rows[a + 3]];
    const jump = Math.hypot(rows[b] - x, rows[b + 1] - y) > 0.5;
    if (alpha > 0 && !jump) {
      x += alpha * (rows[b] - x);
      y += alpha * (rows[b + 1] - y);
      theta += alpha * wrapAngle(rows[b + 2] - theta);
      pan += alpha * (rows[b + 3] - pan);
    }
    poses.push({ x, y, theta, pan, penalized: rows[a + 4] !== 0 });
  }
  let [bx, by] = [frames.ball[2 * i], frames.ball[2 * i + 1]];
  const [nx, ny] = [frames.ball[2 * j], frames.ball[2 * j + 1]];
  if (alpha > 0 && Math.hypot(nx - bx, ny - by) < 1.0) {
    bx += alpha * (nx - bx);
    by += alpha * (ny - by);
  }
  return { frame: i, poses, ball: [bx, by] };
}

function drawRobot(ctx, tf, pose, robot, selected) {
  const size = model.match.robot;
  const s = tf.scale;
  const px = tf.x(pose.x);
  const py = tf.y(pose.y);
  const color = teamColor(robot.team);
  // head direction: a line from the centre along theta + pan
  const head = -(pose.theta + pose.pan);
  ctx.strokeStyle = "rgba(255,255,255,0.85)";
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.moveTo(px, py);
  ctx.lineTo(px + Math.cos(head) * 0.45 * s, py + Math.sin(head) * 0.45 * s);
  ctx.stroke();
  ctx.save();
  ctx.translate(px, py);
  ctx.rotate(-pose.theta);
  const l = Math.max(14, size.length * s);
  const w = Math.max(9, size.width * s);
  ctx.fillStyle = pose.penalized ? "#9e9e9e" : color;
  ctx.strokeStyle = selected ? "#ffeb3b" : "#111";
  ctx.lineWidth = selected ? 3 : 1;
  ctx.beginPath();
  ctx.rect(-l / 2, -w / 2, l, w);
  ctx.fill();
  ctx.stroke();
  // heading: a nose at the front
  ctx.fillStyle = "#111";
  ctx.beginPath();
  ctx.moveTo(l / 2, 0);
  ctx.lineTo(l / 2 - Math.min(6, l / 3), -w / 3);
  ctx.lineTo(l / 2 - Math.min(6, l / 3), w / 3);
  ctx.closePath();
  ctx.fill();
  ctx.restore();
  ctx.fillStyle = "#fff";
  ctx.font = `bold ${Math.round(Math.max(10, w * 0.9))}px system-ui, sans-serif`;
  ctx.textAlign = "center";
  ctx.textBaseline = "middle";
  ctx.fillText(pose.penalized ? `${robot.number}P` : String(robot.number), px, py);
  return { x: px, y: py, r: Math.hypot(l, w) / 2 };
}

function drawEstimates(ctx, tf, frame, poses) {
  const column = model.frames.estimates;
  const s = tf.scale;
  const size = model.match.robot;
  model.match.robots.forEach((robot, r) => {
    const o = 5 * (model.match.robots.length * frame + r);
    const pose = column[o] === null ? null : [column[o], column[o + 1], column[o + 2]];
    const ball = column[o + 3] === null ? null : [column[o + 3], column[o + 4]];
    const color = teamColor(robot.team);
    if (pose && view.showPose[r]) {
      const px = tf.x(pose[0]);
      const py = tf.y(pose[1]);
      ctx.setLineDash([4, 3]);
      ctx.strokeStyle = color;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.moveTo(tf.x(poses[r].x), tf.y(poses[r].y));
      ctx.lineTo(px, py);
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.save();
      ctx.translate(px, py);
      ctx.rotate(-pose[2]);
      ctx.strokeStyle = "#fff";
      ctx.lineWidth = 1.5;
      ctx.strokeRect(-size.length * s / 2, -size.width * s / 2, size.length * s, size.width * s);
      ctx.beginPath();
      ctx.moveTo(0, 0);
      ctx.lineTo(size.length * s * 0.7, 0);
      ctx.stroke();
      ctx.restore();
    }
    if (ball && view.showBall[r]) {
      const bx = tf.x(ball[0]);
      const by = tf.y(ball[1]);
      const radius = Math.max(4, model.match.field.ball_radius * s);
      ctx.strokeStyle = color;
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.arc(bx, by, radius, 0, 2 * Math.PI);
      ctx.stroke();
      if (r === view.selected) {  // the others' rings go unnamed: no numbers piled up
        ctx.fillStyle = color;
        ctx.font = "bold 11px system-ui, sans-serif";
        ctx.textAlign = "left";
        ctx.textBaseline = "bottom";
        ctx.fillText(String(robot.number), bx + radius, by - radius / 2);
      }
    }
  });
}

function overlaps(a, b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

function hitsCircle(box, c) {
  const nx = Math.max(box.x, Math.min(c.x, box.x + box.w));
  const ny = Math.max(box.y, Math.min(c.y, box.y + box.h));
  return Math.hypot(nx - c.x, ny - c.y) < c.r;
}

// Place each robot's label where it overlaps no other label, robot or the ball: the nearest
// free spot on rings around the robot (with a leader line when it is not next to it). A label
// with no free spot on the canvas is left out rather than drawn over another.
function drawLabels(ctx, bodies, texts, ballCircle) {
  const placed = [];
  const obstacles = [...bodies, ballCircle];
  ctx.font = "12px system-ui, sans-serif";
  const h = 16;
  const W = ctx.canvas.width;
  const H = ctx.canvas.height;
  const order = bodies.map((_, i) => i);
  if (view.selected >= 0) order.sort((a, b) => (b === view.selected) - (a === view.selected));
  for (const i of order) {
    const text = texts[i];
    if (!text) continue;
    const body = bodies[i];
    const w = ctx.measureText(text).width + 8;
    let spot = null;
    for (let ring = 0; ring < 8 && !spot; ring++) {
      const d = body.r + 4 + ring * 14;
      const steps = 8 + ring * 4;
      for (let k = 0; k < steps && !spot; k++) {
        const a = -Math.PI / 4 - (2 * Math.PI * k) / steps;
        const cx = body.x + Math.cos(a) * d;
        const cy = body.y + Math.sin(a) * d;
        const box = { x: Math.cos(a) >= 0 ? cx : cx - w, y: cy - h / 2, w, h };
        if (box.x < 0 || box.y < 0 || box.x + box.w > W || box.y + box.h > H) continue;
        if (placed.some((p) => overlaps(p, box))) continue;
        if (obstacles.some((c) => hitsCircle(box, c))) continue;
        spot = { box, ring };
      }
    }
    if (!spot) continue;
    const { box } = spot;
    placed.push(box);
    if (spot.ring > 0) {
      ctx.strokeStyle = "rgba(0,0,0,0.55)";
      ctx.lineWidth = 1;
      ctx.beginPath();
      ctx.moveTo(body.x, body.y);
      ctx.lineTo(Math.max(box.x, Math.min(body.x, box.x + box.w)), box.y + h / 2);
      ctx.stroke();
    }
    ctx.fillStyle = i === view.selected ? "rgba(255,243,196,0.95)" : "rgba(255,255,255,0.88)";
    ctx.fillRect(box.x, box.y, box.w, box.h);
    ctx.fillStyle = "#111";
    ctx.textAlign = "left";
    ctx.textBaseline = "middle";
    ctx.fillText(text, box.x + 4, box.y + h / 2 + 1);
  }
  return placed;
}

function drawScene() {
  const canvas = $("field");
  sizeCanvas(canvas);
  const ctx = canvas.getContext("2d");
  const tf = fieldTransform(canvas);
  drawField(ctx, tf);
  const { frame, poses, ball } = posesAt(view.time);
  view.lastFrame = frame;
  if (view.showPose.some(Boolean) || view.showBall.some(Boolean)) drawEstimates(ctx, tf, frame, poses);
  const bodies = poses.map((pose, r) =>
    drawRobot(ctx, tf, pose, model.match.robots[r], r === view.selected));
  const bx = tf.x(ball[0]);
  const by = tf.y(ball[1]);
  const br = Math.max(4, model.match.field.ball_radius * tf.scale);
  ctx.fillStyle = "#ff7a00";
  ctx.strokeStyle = "#5a2d00";
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.arc(bx, by, br, 0, 2 * Math.PI);
  ctx.fill();
  ctx.stroke();
  view.robotsDrawn = bodies;
  if (view.labels) {
    const texts = model.match.robots.map((robot, r) => {
      const role = roleAt(r, view.time);
      return role ? `${robot.key} ${role}` : robot.key;
    });
    view.labelBoxes = drawLabels(ctx, bodies, texts, { x: bx, y: by, r: br + 1 });
  } else {
    view.labelBoxes = [];
  }
  return frame;
}

// -- the scoreboard ------------------------------------------------------------------------

function teamBehaviour(team) {
  for (const [key, index] of Object.entries(model.index)) {
    const robot = model.match.robots[Number(key)];
    if (robot && robot.team === team && index.tables && index.tables.team) return String(index.tables.team);
  }
  return "";
}

function clockText(seconds) {
  const s = Math.max(0, Math.round(seconds));
  return `${Math.floor(s / 60)}:${String(s % 60).padStart(2, "0")}`;
}

function drawScoreboard(frame) {
  const f = model.frames;
  const [a, b] = [f.score[2 * frame], f.score[2 * frame + 1]];
  const [ta, tb] = model.match.teams;
  const na = teamBehaviour(0);
  const nb = teamBehaviour(1);
  $("score").textContent =
    `${ta}${na ? ` (${na})` : ""} ${a} : ${b}${nb ? ` (${nb})` : ""} ${tb}`;
  $("half").textContent = `half ${f.half[frame]} of ${model.match.halves}`;
  $("game-state").textContent = f.state[frame];
  $("clock").textContent = clockText(f.clock[frame]);
  $("match-time").textContent = `${view.time.toFixed(1)} s`;
}

// -- the timeline --------------------------------------------------------------------------

const marksLayer = document.createElement("canvas");

function markRows(height) {
  const n = model.match.robots.length;
  const stateRow = { y: 0, h: 10 };
  const eventRow = { y: 12, h: 22 };
  const robotTop = 36;
  const rowH = Math.max(3, Math.floor((height - robotTop) / Math.max(1, n)));
  return { stateRow, eventRow, robotTop, rowH };
}

function drawMarksLayer() {
  const canvas = $("marks");
  sizeCanvas(canvas);
  marksLayer.width = canvas.width;
  marksLayer.height = canvas.height;
  const ctx = marksLayer.getContext("2d");
  const dpr = window.devicePixelRatio || 1;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  const W = canvas.width / dpr;
  const H = canvas.height / dpr;
  const end = Math.max(endTime(), 1e-6);
  const x = (t) => (t / end) * W;
  ctx.fillStyle = "#f3f5f7";
  ctx.fillRect(0, 0, W, H);
  const rows = markRows(H);
  for (const [t0, t1, state] of derived.bands) {
    ctx.fillStyle = STATE_COLORS[state] || "#ccc";
    ctx.fillRect(x(t0), rows.stateRow.y, Math.max(1, x(t1) - x(t0)), rows.stateRow.h);
  }
  for (const [time, kind] of model.marks) {
    const style = MARK_STYLE[kind];
    if (!style) continue;
    const [color, height] = style;
    ctx.fillStyle = color;
    const h = rows.eventRow.h * height;
    ctx.fillRect(Math.round(x(time)) - (kind === "goal" ? 1 : 0), rows.eventRow.y + rows.eventRow.h - h,
      kind === "goal" ? 3 : 1, h);
  }
  derived.roles.forEach((roles, r) => {
    const y = rows.robotTop + r * rows.rowH;
    roles.forEach(([time, role], k) => {
      const next = k + 1 < roles.length ? roles[k + 1][0] : end;
      if (role) {
        ctx.fillStyle = roleColor(role);
        ctx.fillRect(x(time), y, Math.max(1, x(next) - x(time)), rows.rowH - 1);
      }
    });
  });
}

function drawTimeline() {
  const canvas = $("marks");
  if (sizeCanvas(canvas) || marksLayer.width !== canvas.width) drawMarksLayer();
  const ctx = canvas.getContext("2d");
  ctx.setTransform(1, 0, 0, 1, 0, 0);
  ctx.drawImage(marksLayer, 0, 0);
  const end = Math.max(endTime(), 1e-6);
  const cx = (view.time / end) * canvas.width;
  ctx.fillStyle = "#c62828";
  ctx.fillRect(Math.round(cx) - 1, 0, 2, canvas.height);
  const scrubber = $("scrubber");
  if (document.activeElement !== scrubber || view.playing) scrubber.value = String(view.time);
}

function markAt(event) {
  const canvas = $("marks");
  const rect = canvas.getBoundingClientRect();
  const px = event.clientX - rect.left;
  const py = event.clientY - rect.top;
  const end = Math.max(endTime(), 1e-6);
  const time = (px / rect.width) * end;
  const rows = markRows(rect.height);
  const near = (4 / rect.width) * end;
  if (py < rows.eventRow.y) {
    const band = derived.bands.find(([t0, t1]) => time >= t0 && time <= t1);
    return { time, text: band ? `${band[2]} ${band[0].toFixed(1)}-${band[1].toFixed(1)} s` : "" };
  }
  if (py < rows.robotTop) {
    let best = null;
    for (const [t, kind, text] of model.marks) {
      if (MARK_STYLE[kind] && Math.abs(t - time) <= near && (!best || Math.abs(t - time) < Math.abs(best[0] - time))) {
        best = [t, text];
      }
    }
    return best ? { time: best[0], text: `${best[0].toFixed(1)} s ${best[1]}` } : { time, text: "" };
  }
  const r = Math.floor((py - rows.robotTop) / rows.rowH);
  if (r >= 0 && r < derived.roles.length) {
    const role = roleAt(r, time);
    return { time, text: `${robotName(r)}: ${role || "no role"} (${time.toFixed(1)} s)` };
  }
  return { time, text: "" };
}

// -- the robot's behaviour -----------------------------------------------------------------

function link(text, href, className) {
  const el = document.createElement(href ? "a" : "span");
  el.textContent = text;
  if (className) el.className = className;
  if (href) {
    el.href = href;
    el.target = "_blank";
    el.rel = "noopener";
  }
  return el;
}

function docHref(team, kind, name) {
  return derived.links.get(`${team}|${kind}|${name}`);
}

function el(tag, text, className) {
  const node = document.createElement(tag);
  if (text !== undefined && text !== null) node.textContent = text;
  if (className) node.className = className;
  return node;
}

function show(value) {
  if (typeof value === "number") return Number.isInteger(value) ? String(value) : String(Math.round(value * 1000) / 1000);
  if (typeof value === "boolean") return value ? "true" : "false";
  if (value === undefined || value === null) return "-";
  return typeof value === "string" ? value : JSON.stringify(value);
}

function seconds(ms) {
  if (!Number.isFinite(ms)) return "-";
  return `${(ms / 1000).toFixed(1)} s`;
}

function nodeKeys(tree) {
  const stack = [];
  return tree.map((node) => {
    stack.length = node.depth;
    stack.push(node.option !== undefined ? `o:${node.option}:${node.state}` : `b:${node.behavior}`);
    return stack.join("/");
  });
}

// "because not `a`, `b` (file:line)" for a branch of the tables.
function because(branch) {
  const parts = [];
  if (!branch) return parts;
  if (branch.path.length) {
    parts.push(el("span", " because "));
    branch.path.forEach(([text, held], i) => {
      if (i) parts.push(el("span", ", "));
      if (!held) parts.push(el("span", "not "));
      parts.push(el("code", text));
    });
  } else {
    parts.push(el("span", " (no decision)"));
  }
  if (branch.file) parts.push(el("span", ` (${branch.file}:${branch.line})`, "where"));
  return parts;
}

function branchTitle(branch) {
  if (!branch) return "";
  const path = branch.path.map(([text, held]) => (held ? text : `not (${text})`)).join(", ");
  const where = branch.file ? ` (${branch.file}:${branch.line})` : "";
  return `decision: ${path || "none"} -> ${branch.to}${where}`;
}

function renderTree(b, k, team) {
  const list = $("tree");
  const tree = b.trees.get(b.cycles.tree[k]);
  const times = b.cycles.times[k];
  const params = b.cycles.params[k];
  const branches = b.cycles.branches[k];
  const before = k > 0 ? new Set(nodeKeys(b.trees.get(b.cycles.tree[k - 1]))) : new Set();
  const keys = nodeKeys(tree);
  let ti = 0;
  let pi = 0;
  let oi = 0;
  const items = tree.map((node, n) => {
    const li = el("li");
    li.style.paddingLeft = `${4 + node.depth * 14}px`;
    if (k > 0 && !before.has(keys[n])) li.classList.add("changed");
    const values = (node.params || []).map((name) => `${name}=${show(params[pi++])}`);
    if (node.option !== undefined) {
      li.dataset.option = node.option;
      li.dataset.state = node.state;
      const [stateTime, optionTime] = [times[ti], times[ti + 1]];
      ti += 2;
      li.append(link(node.option, docHref(team, "option", node.option), "option"));
      if (values.length) li.append(el("span", `(${values.join(", ")})`, "params"));
      li.append(el("span", " → "));
      li.append(link(node.state, docHref(team, "state", `${node.option}.${node.state}`), "state"));
      if (node.target) li.append(el("span", " [target]", "target"));
      li.append(el("span", `  state ${seconds(stateTime)} · option ${seconds(optionTime)}`, "times"));
      const branch = b.tables.branches[branches[oi++]];
      if (branch) li.title = branchTitle(branch);
    } else {
      li.classList.add("behavior");
      li.dataset.behavior = node.behavior;
      li.append(link(node.behavior, docHref(team, "behavior", node.behavior), "behavior"));
      li.append(el("span", `(${values.join(", ")})`, "params"));
      li.append(el("span", `  ${seconds(times[ti++])}`, "times"));
    }
    return li;
  });
  list.replaceChildren(...items);
}

// The last transitions up to cycle k, newest first; the same transition in a row of cycles
// (a state the team keeps refusing) is one item with its count.
function renderTransitions(b, k, team) {
  const all = b.transitions || [];
  const items = [];
  let i = lastAtOrBefore(all, k, (t) => t[0]);
  while (i >= 0 && items.length < TRANSITIONS_SHOWN) {
    const [cycle, option, from, to, branchIndex, activated, blocked] = all[i];
    const same = (t) => t[1] === option && t[2] === from && t[3] === to && t[4] === branchIndex
      && t[6] === blocked;
    let first = i;
    while (first > 0 && same(all[first - 1]) && all[first - 1][0] === all[first][0] - 1) first--;
    const li = el("li");
    const times = b.cycles.time;
    const count = i - first + 1;
    li.append(el("span", count > 1
      ? `${times[all[first][0]].toFixed(1)}-${times[cycle].toFixed(1)} s (${count} cycles)`
      : `${times[cycle].toFixed(1)} s`, "when"));
    li.append(link(option, docHref(team, "option", option), "option"));
    li.append(el("span", ": "));
    if (blocked) {
      li.append(el("span", "wanted "));
      li.append(link(blocked, docHref(team, "state", `${option}.${blocked}`), "state"));
      li.append(el("span", " (the team did not allow it yet), stays in "));
      li.append(link(from, docHref(team, "state", `${option}.${from}`), "state"));
    } else {
      li.append(link(from, docHref(team, "state", `${option}.${from}`), "state"));
      li.append(el("span", " → "));
      li.append(link(to, docHref(team, "state", `${option}.${to}`), "state"));
      if (activated) li.append(el("span", " (option activated)"));
    }
    li.append(...because(b.tables.branches[branchIndex]));
    items.push(li);
    i = first - 1;
  }
  if (!items.length) items.push(el("li", "none yet", "muted"));
  $("transitions").replaceChildren(...items);
}

function renderSymbols(b, k) {
  const inputs = [];
  const readChange = valueAt(b.read, k);
  const names = b.tables.inputs;
  for (const index of readChange ? readChange[1] : []) {
    const change = valueAt(b.inputs && b.inputs[String(index)], k);
    const tr = el("tr");
    if (change && change[0] === k) tr.className = "changed";
    tr.append(el("td", names[index] ?? `#${index}`), el("td", show(change && change[1]), "value"));
    inputs.push(tr);
  }
  const calls = valueAt(b.calls, k);
  if (calls && calls[0] === k) {
    for (const call of calls[1]) {
      if (!Array.isArray(call) || call.length !== 3) continue;
      const [index, args, value] = call;
      const params = b.tables.inputParams[String(index)] || [];
      const shownArgs = Array.isArray(args)
        ? args.map((v, i) => `${String(params[i] ?? `#${i}`).split(".").pop()}=${show(v)}`).join(", ") : "";
      const tr = el("tr");
      tr.append(el("td", `${names[index] ?? `#${index}`}(${shownArgs})`), el("td", show(value), "value"));
      inputs.push(tr);
    }
  }
  $("inputs").tBodies[0].replaceChildren(...inputs);
  const outputs = [];
  for (const [column, suffix] of [["outputs", ""], ["internals", " (internal)"]]) {
    b.tables[column].forEach((name, index) => {
      const change = valueAt(b[column][String(index)], k);
      if (!change) return;
      const tr = el("tr");
      if (change[0] === k) tr.className = "changed";
      tr.append(el("td", `${name}${suffix}`), el("td", show(change[1]), "value"));
      outputs.push(tr);
    });
  }
  $("outputs").tBodies[0].replaceChildren(...outputs);
}

// Names of cooperative states (indices into a robot's table `states`).
function coopNames(states, indices, field = "state") {
  if (!Array.isArray(indices)) return "";
  const names = indices.map((i) => (states[i] ? states[i][field] : `#${i}`));
  return [...new Set(names)].join(", ");
}

// A robot's cooperative state at `time` from its index, and (when its records were read) the
// priorities of that cycle.
function coopAt(robot, time) {
  const index = model.index[String(robot)];
  if (!index || !index.tables) return null;
  const i = lastAtOrBefore(index.coop, time, (c) => c[0]);
  if (i < 0) return null;
  const b = model.behaviour[String(robot)];
  const k = b ? lastAtOrBefore(b.cycles.time, time) : -1;
  const priorities = k < 0 ? undefined : valueAt(b.priorities, k);
  const states = Array.isArray(index.tables.coop) ? index.tables.coop : [];
  return { states, coop: index.coop[i][1], priorities: priorities ? priorities[1] : null };
}

function renderTeam() {
  const team = view.selected >= 0 ? model.match.robots[view.selected].team : 0;
  $("team-title").textContent = `Team ${model.match.teams[team] ?? ""} at ${view.time.toFixed(1)} s`;
  const rows = [];
  model.match.robots.forEach((robot, r) => {
    if (robot.team !== team) return;
    const found = coopAt(r, view.time);
    const sent = found ? message(found.coop.sent) : null;
    const tr = el("tr");
    tr.append(el("td", robot.key));
    tr.append(el("td", sent ? coopNames(found.states, sent.executing) || "-" : "-"));
    tr.append(el("td", sent ? coopNames(found.states, sent.entering) || "-" : "-"));
    tr.append(el("td", sent ? coopNames(found.states, sent.inOption, "option") || "-" : "-"));
    rows.push(tr);
  });
  $("team").tBodies[0].replaceChildren(...rows);
  const messages = [];
  const found = view.selected >= 0 ? coopAt(view.selected, view.time) : null;
  $("messages-title").textContent = view.selected >= 0
    ? `Messages ${robotName(view.selected)} received` : "Messages received (select a robot)";
  if (found && isObject(found.coop.received)) {
    const teamName = model.match.teams[team];
    const priorities = found.priorities ? found.priorities.received : {};
    for (const [number, value] of Object.entries(found.coop.received)) {
      const said = message(value);
      const parts = [`from ${teamName}${number}:`];
      const executing = coopNames(found.states, said.executing);
      const entering = coopNames(found.states, said.entering);
      parts.push(executing ? `executing ${executing}` : "executing nothing");
      if (entering) parts.push(`waits to enter ${entering}`);
      if (Object.hasOwn(priorities, number)) parts.push(`priority ${show(priorities[number])}`);
      messages.push(el("li", parts.join(" ")));
    }
  }
  if (found && found.priorities && found.priorities.own !== undefined) {
    messages.push(el("li", `${robotName(view.selected)} itself enters with priority ${show(found.priorities.own)}`));
  }
  if (found && Array.isArray(found.coop.engine)) {
    const counted = found.coop.engine.map((counts, i) => {
      const state = found.states[i];
      if (!state || !Array.isArray(counts)) return null;
      const [executing, entering] = counts;
      return `${state.state}: ${show(executing)} executing, ${show(entering)} entering`;
    }).filter(Boolean);
    if (counted.length) messages.push(el("li", `the engine counts ${counted.join("; ")}`, "muted"));
  }
  if (!messages.length) messages.push(el("li", "none", "muted"));
  $("messages").replaceChildren(...messages);
}

function renderRobotPanel() {
  const r = view.selected;
  const b = r >= 0 ? behaviourOf(r) : null;
  const k = b && b.cycles ? lastAtOrBefore(b.cycles.time, view.time) : -1;
  const key = `${r}|${k}|${model.links.length}|${b && b.cycles ? b.cycles.time.length : 0}`;
  const teamKey = `${key}|${view.time.toFixed(1)}`;
  if (teamKey !== view.panelKey) {
    view.panelKey = teamKey;
    renderTeam();
  }
  if (key === view.robotKey) return;
  view.robotKey = key;
  robotToggles().forEach((row) => row.classList.toggle("selected", Number(row.dataset.robot) === r));
  if (r < 0) return;
  const robot = model.match.robots[r];
  const title = $("robot-title");
  title.replaceChildren(el("span", robot.key));
  if (b && b.tables) {
    title.append(el("small", ` ${b.tables.team} · agent ${b.tables.agent}`));
  }
  if (!b || !b.cycles || k < 0) {
    const index = model.index[String(r)];
    $("robot-cycle").textContent = b ? "no cognition cycle yet at this time"
      : index ? `reading ${robot.key}'s behaviour records...`
      : "this log holds no behaviour records for this robot (play with the behaviour log on)";
    $("tree").replaceChildren();
    $("transitions").replaceChildren();
    $("inputs").tBodies[0].replaceChildren();
    $("outputs").tBodies[0].replaceChildren();
    return;
  }
  $("robot-cycle").textContent =
    `cycle ${b.cycles.cycle[k]} at ${b.cycles.time[k].toFixed(2)} s (tick ${b.cycles.tick[k]})`;
  renderTree(b, k, robot.team);
  renderTransitions(b, k, robot.team);
  renderSymbols(b, k);
}

// -- search --------------------------------------------------------------------------------

// What a tree holds, for the search: "o:option", "s:state" and "os:option.state", each with
// the option.state it stands for.
function treeNames(index, id) {
  let names = index.treeSets.get(id);
  if (!names) {
    names = new Map();
    for (const node of index.trees.get(id) || []) {
      if (node.option === undefined) continue;
      const label = `${node.option}.${node.state}`;
      for (const key of [`o:${node.option}`, `s:${node.state}`, `os:${label}`]) {
        if (!names.has(key)) names.set(key, label);
      }
    }
    index.treeSets.set(id, names);
  }
  return names;
}

// When any robot entered what `query` names: a state, option.state or an option (in a cycle
// whose tree holds it when the one before did not). A name that matches nothing exactly is
// looked for as a part of option.state.
function search(query) {
  const q = query.trim();
  if (!q) return [];
  const exact = (names) => {
    for (const key of q.includes(".") ? [`os:${q}`] : [`s:${q}`, `o:${q}`]) {
      if (names.has(key)) return names.get(key);
    }
    return null;
  };
  const lower = q.toLowerCase();
  const part = (names) => {
    for (const [key, label] of names) {
      if (key.startsWith("os:") && label.toLowerCase().includes(lower)) return label;
    }
    return null;
  };
  for (const match of [exact, part]) {
    const hits = [];
    for (const [key, index] of Object.entries(model.index)) {
      let before = null;
      for (const [time, tree] of index.shape) {  // the cycles where the tree changed
        const now = match(treeNames(index, tree));
        if (now && !before) hits.push({ robot: Number(key), time, label: now });
        before = now;
      }
    }
    if (hits.length) return hits.sort((a, b) => a.time - b.time || a.robot - b.robot);
  }
  return [];
}

function renderResults() {
  const hits = view.results;
  const q = $("search").value.trim();
  $("search-count").textContent = q
    ? `${hits.length} time${hits.length === 1 ? "" : "s"}${hits.length ? " (Enter: next)" : ""}` : "";
  const buttons = hits.slice(0, RESULTS_SHOWN).map((h, i) => {
    const button = el("button", `${h.time.toFixed(1)} s ${robotName(h.robot)} ${h.label}`);
    button.type = "button";
    if (i === view.resultIndex) button.className = "current";
    button.addEventListener("click", () => jumpTo(i));
    return el("li", null).appendChild(button).parentNode;
  });
  $("search-results").replaceChildren(...buttons);
}

function jumpTo(i) {
  const hit = view.results[i];
  if (!hit) return;
  view.resultIndex = i;
  setPlaying(false);
  seek(hit.time);
  select(hit.robot);
  renderResults();
}

// -- drawing and playing -------------------------------------------------------------------

// One redraw: field, scoreboard and timeline every frame; the behaviour panels (the costly
// part) at most every PANEL_MS while the time runs or is scrubbed, and once more when it stops.
function draw(panels = true) {
  const started = performance.now();
  const frame = drawScene();
  drawScoreboard(frame);
  drawTimeline();
  if (panels) {
    renderRobotPanel();
    view.panelsAt = started;
    view.panelsStale = false;
  } else {
    view.panelsStale = true;
  }
  view.dirty = false;
  view.draws += 1;
  view.drawMs += performance.now() - started;
}

let lastTick = null;
function tick(now) {
  if (view.playing && lastTick !== null) {
    view.time += ((now - lastTick) / 1000) * view.speed;
    if (view.time >= endTime()) {
      view.time = endTime();
      if (model.end || $("live").hidden) setPlaying(false);
    }
    view.dirty = true;
  }
  lastTick = now;
  if (model.frames && model.frames.time.length) {
    const panels = now - view.panelsAt >= PANEL_MS;
    if (view.dirty) draw(panels);
    else if (view.panelsStale && panels) draw(true);
  }
  requestAnimationFrame(tick);
}

function showMessage(text) {
  const box = $("message");
  box.textContent = text;
  box.hidden = !text;
}

function buildControls() {
  const speed = $("speed");
  speed.replaceChildren(...SPEEDS.map((s) => {
    const option = el("option", `${s}x`);
    option.value = String(s);
    return option;
  }));
  setSpeed(1);
  speed.addEventListener("change", () => setSpeed(Number(speed.value)));
  $("play").addEventListener("click", () => setPlaying(!view.playing));
  const scrubber = $("scrubber");
  scrubber.addEventListener("input", () => seek(Number(scrubber.value), true));
  scrubber.addEventListener("change", () => seek(Number(scrubber.value)));
  $("show-pose").addEventListener("change", (e) => { view.showPose.fill(e.target.checked); syncToggles(); });
  $("show-ball").addEventListener("change", (e) => { view.showBall.fill(e.target.checked); syncToggles(); });
  $("show-labels").addEventListener("change", (e) => { view.labels = e.target.checked; view.dirty = true; });
  const field = $("field");
  field.addEventListener("click", (event) => {
    const rect = field.getBoundingClientRect();
    const dpr = field.width / rect.width;
    const x = (event.clientX - rect.left) * dpr;
    const y = (event.clientY - rect.top) * dpr;
    let best = -1;
    let bestDistance = Infinity;
    view.robotsDrawn.forEach((body, r) => {
      const d = Math.hypot(body.x - x, body.y - y);
      if (d < Math.max(body.r * 1.6, 14 * dpr) && d < bestDistance) { best = r; bestDistance = d; }
    });
    if (best >= 0) select(best);
  });
  const marks = $("marks");
  const tooltip = $("tooltip");
  marks.addEventListener("mousemove", (event) => {
    if (!model.match) return;
    const { text } = markAt(event);
    tooltip.textContent = text;
    tooltip.hidden = !text;
    const box = $("timeline").getBoundingClientRect();
    tooltip.style.left = `${Math.min(event.clientX - box.left + 10, box.width - 260)}px`;
    tooltip.style.top = `${event.clientY - box.top - 28}px`;
  });
  marks.addEventListener("mouseleave", () => { tooltip.hidden = true; });
  marks.addEventListener("click", (event) => {
    if (!model.match) return;
    seek(markAt(event).time);
  });
  const input = $("search");
  input.addEventListener("input", () => {
    view.results = search(input.value);
    view.resultIndex = -1;
    renderResults();
  });
  $("search-form").addEventListener("submit", (event) => {
    event.preventDefault();
    view.results = search(input.value);
    if (!view.results.length) { renderResults(); return; }
    const after = view.results.findIndex((h) => h.time > view.time + 1e-6);
    jumpTo(after >= 0 ? after : 0);
  });
  document.addEventListener("keydown", onKey);
  window.addEventListener("resize", () => { drawMarksLayer(); view.dirty = true; });
}

function onKey(event) {
  const target = event.target;
  if (target instanceof HTMLInputElement && (target.type === "search" || target.type === "text")) return;
  if (target instanceof HTMLButtonElement && (event.key === " " || event.key === "Enter")) return;
  if (target instanceof HTMLSelectElement || event.ctrlKey || event.metaKey || event.altKey) return;
  if (!model.match) return;
  const step = 1 / model.match.log_rate_hz;
  if (event.key === " ") {
    setPlaying(!view.playing);
  } else if (event.key === "ArrowRight" || event.key === "ArrowLeft") {
    const sign = event.key === "ArrowRight" ? 1 : -1;
    setPlaying(false);
    seek(view.time + sign * (event.shiftKey ? 5 : step));
  } else if (event.key === "ArrowUp" || event.key === "ArrowDown") {
    const i = SPEEDS.indexOf(view.speed) + (event.key === "ArrowUp" ? 1 : -1);
    setSpeed(SPEEDS[Math.max(0, Math.min(SPEEDS.length - 1, i))]);
  } else if (event.key === "Home" || event.key === "End") {
    seek(event.key === "Home" ? 0 : endTime());
    view.following = event.key === "End" && !$("live").hidden;
  } else if (/^[1-9]$/.test(event.key)) {
    select(Number(event.key) - 1);
  } else if (event.key === "/") {
    $("search").focus();
  } else {
    return;
  }
  event.preventDefault();
}

function robotToggles() {
  return document.querySelectorAll("#robot-toggles .robot");
}

function syncToggles() {
  robotToggles().forEach((row) => {
    const r = Number(row.dataset.robot);
    row.querySelector("input.pose").checked = view.showPose[r];
    row.querySelector("input.ball").checked = view.showBall[r];
  });
  view.dirty = true;
}

function buildRobotToggles() {
  const rows = model.match.robots.map((robot, r) => {
    const row = el("div", null, "robot");
    row.dataset.robot = String(r);
    const key = el("span", `${r + 1} ${robot.key}`, "key");
    key.style.color = teamColor(robot.team);
    key.title = `select ${robot.key} (key ${r + 1})`;
    key.addEventListener("click", () => select(r));
    row.append(key, el("span", "", "role"));
    for (const which of ["pose", "ball"]) {
      const label = el("label", null);
      const box = el("input", null, which);
      box.type = "checkbox";
      box.checked = true;
      box.setAttribute("aria-label", `${robot.key} ${which} estimate`);
      box.addEventListener("change", () => {
        (which === "pose" ? view.showPose : view.showBall)[r] = box.checked;
        view.dirty = true;
      });
      label.append(box, el("span", which));
      row.append(label);
    }
    return row;
  });
  $("robot-toggles").replaceChildren(...rows);
}

function updateRoleCells() {
  robotToggles().forEach((row) => {
    row.querySelector(".role").textContent = roleAt(Number(row.dataset.robot), view.time);
  });
}

// -- loading -------------------------------------------------------------------------------

function takeChunks(chunks) {
  const t0 = performance.now();
  const wasAtEnd = view.following;
  for (const chunk of chunks) {
    if (!isObject(chunk)) throw new Error("the page data is damaged (a chunk is not an object)");
    if (chunk.match && chunk.match.format !== PAGE_FORMAT) {
      throw new Error(`this page reads viewer data version ${PAGE_FORMAT}, not ${chunk.match.format}`);
    }
    const { frames, behaviour, ...rest } = chunk;
    append(model, rest);
    if (!model.match) continue;
    if (behaviour) takeBehaviour(behaviour);
    if (frames) takeFrames(frames);
  }
  if (!model.match) return false;
  derive();
  const end = endTime();
  $("scrubber").max = String(end);
  if (wasAtEnd) {
    view.time = end;
    view.following = true;
  }
  drawMarksLayer();
  view.dirty = true;
  view.timings.decode = (view.timings.decode || 0) + performance.now() - t0;
  return true;
}

let started = false;
function startViewer() {
  if (started) return;
  started = true;
  const n = model.match.robots.length;
  view.showPose = new Array(n).fill(true);
  view.showBall = new Array(n).fill(true);
  $("source").textContent = `${model.match.source} · seed ${model.match.seed}`;
  document.title = `Match viewer: ${model.match.source}`;
  buildRobotToggles();
  if (!model.frames || !model.frames.time.length) {
    showMessage(model.error ? `The log cannot be read: ${model.error}` : "The log holds no frames yet.");
  }
  if (!Object.keys(model.index).length) {
    $("robot-cycle").textContent =
      "this log holds no behaviour records (play the match with the behaviour log on)";
  }
  setInterval(updateRoleCells, 250);
  requestAnimationFrame(tick);
  document.body.dataset.ready = "1";
}

async function fetchData(next) {
  const t0 = performance.now();
  const response = await fetch(`data?from=${next}`, { cache: "no-store" });
  if (!response.ok) throw new Error(`the viewer server answered ${response.status}`);
  const reply = await response.json();
  view.timings.fetch = (view.timings.fetch || 0) + performance.now() - t0;
  return reply;
}

// Take what the server has from chunk `next` on; while the match is played, ask again.
async function follow(next) {
  let reply;
  try {
    reply = await fetchData(next);
    if (next === 0) view.following = Boolean(reply.live);  // a match being played: its newest moment
    if (reply.chunks.length && takeChunks(reply.chunks)) startViewer();
  } catch (error) {
    showMessage(`Lost the viewer server (${error.message}); reload the page when it runs again.`);
    return;
  }
  $("live").hidden = !reply.live || Boolean(model.end);
  if (!model.match && !model.error) showMessage("Waiting for the match to start...");
  else if (model.match && !model.error && $("message").textContent.startsWith("Waiting")) showMessage("");
  if (model.error) {
    showMessage(`The log cannot be read${model.match ? " further" : ""}: ${model.error}`);
  } else if (reply.live && !model.end) {
    setTimeout(() => follow(reply.next), POLL_MS);
  }
}

async function main() {
  buildControls();
  const embedded = document.getElementById("match-data");
  if (!embedded) {
    await follow(0);
    if (!model.match && !model.error && $("live").hidden) showMessage("This match cannot be shown: the log holds no match.");
    return;
  }
  try {
    const t0 = performance.now();
    const chunks = JSON.parse(embedded.textContent);
    view.timings.parse = performance.now() - t0;
    takeChunks(chunks);
    if (!model.match) throw new Error(model.error || "the page holds no match");
    startViewer();
  } catch (error) {
    showMessage(`This match cannot be shown: ${error.message}`);
    document.body.dataset.ready = "error";
  }
}

function scaled(box, keys) {
  const canvas = $("field");
  const f = canvas.getBoundingClientRect().width / canvas.width;
  return Object.fromEntries(keys.map((k) => [k, box[k] * f]));
}

window.viewer = {
  get time() { return view.time; },
  get selected() { return view.selected; },
  get playing() { return view.playing; },
  get speed() { return view.speed; },
  // where the robots and labels were drawn, in CSS pixels of the field canvas
  get robots() { return view.robotsDrawn.map((b) => scaled(b, ["x", "y", "r"])); },
  get labelBoxes() { return view.labelBoxes.map((b) => scaled(b, ["x", "y", "w", "h"])); },
  get stats() { return { draws: view.draws, drawMs: view.drawMs, ...view.timings }; },
  seek: (t) => { setPlaying(false); seek(t); },
  draw,
};

main();
