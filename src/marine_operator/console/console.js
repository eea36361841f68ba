// The marine console: a DP operator's page on the live view's Foxglove WebSocket.
//
// It speaks Foxglove's WebSocket protocol (foxglove/ws-protocol, docs/spec.md):
// it subscribes to the JSON channels /console/guidance and /console/state,
// advertises /pilot/command (geometry_msgs/msg/Twist, JSON) and calls the
// services /pilot/take_command and /ship_controller/set_mode. The run's token
// is in the URL's fragment (#token=...), the view's port in ?ws=PORT.
//
// Frames: the pad is the body frame as the pilot sees it from above (up is
// ahead, right is starboard). The Twist is REP 103 (x ahead, y to port, z up),
// so starboard sway and a starboard turn are negative y and negative z.
"use strict";

const SUBPROTOCOLS = ["foxglove.sdk.v1", "foxglove.websocket.v1"];
const MESSAGE_DATA = 1, SERVICE_CALL_RESPONSE = 3; // server binary opcodes
const CLIENT_MESSAGE_DATA = 1, SERVICE_CALL_REQUEST = 2; // client binary opcodes
const PILOT_TOPIC = "/pilot/command";
const TWIST = "geometry_msgs/msg/Twist";
const TAKE_COMMAND = "/pilot/take_command";
const SET_MODE = "/ship_controller/set_mode";
const STATION = ""; // the station of /pilot/command, where this page's commands arrive (pilot_topic)
const TOPIC_STATION = "pilot_topic";
const PILOT_MODES = ["auto_position", "auto_heading", "joystick"];
const SEND_PERIOD_MS = 100; // 10 Hz: inside the controller's 100 Hz burst limit, well inside its dead man
const MIN_GAP_MS = 40; // a drag sends at most 25 Hz
const LOAD_ORANGE = 0.6, LOAD_RED = 0.8; // thrust load colours, as K-Pos draws them
const DIAL_ALARM_R = 80; // dial radius of the alarm limit (SVG units)
const GAUGE_ALARM_X = 80; // heading gauge: half-width of the alarm limit
const UTILIZATION_CAP = 10; // guidance's cap: the command is not producible exactly in its direction
const LEVEL_NAMES = {1: "warning", 2: "alarm"};
const STATE_NAMES = ["green", "amber", "red"];

const params = new URLSearchParams(location.search);
const token = new URLSearchParams(location.hash.slice(1)).get("token") || "";
const wsPort = params.get("ws") || "8765";

const el = (id) => document.getElementById(id);
const text = (id, value) => { el(id).textContent = value; };

const link = {
  ws: null, channels: new Map(), subscriptions: new Map(), services: new Map(),
  calls: new Map(), nextCall: 1, pilotChannel: 1, inCommand: false,
};
const stick = {surge: 0, sway: 0, yaw: 0, lastSent: 0, dragging: false, gamepad: false, piloting: false};
const alarms = new Map(); // "name@raised_s" -> alarm, the latest state of each

// --- the WebSocket ---------------------------------------------------------
function connect() {
  const host = location.hostname.includes(":") ? `[${location.hostname}]` : location.hostname;
  const ws = new WebSocket(`ws://${host}:${wsPort}`, SUBPROTOCOLS);
  ws.binaryType = "arraybuffer";
  link.ws = ws;
  ws.onopen = () => lamp("link", "on", "online");
  ws.onclose = () => {
    lamp("link", "off", "offline");
    setCommand(false);
    link.channels.clear(); link.subscriptions.clear(); link.services.clear();
    setTimeout(connect, 1000);
  };
  ws.onmessage = (event) => {
    if (typeof event.data === "string") onText(JSON.parse(event.data));
    else onBinary(new DataView(event.data));
  };
}

function onText(msg) {
  switch (msg.op) {
    case "serverInfo":
      advertisePilot();
      break;
    case "advertise": {
      const subscribe = [];
      for (const ch of msg.channels) {
        if (["/console/guidance", "/console/state", "/console/consequence"].includes(ch.topic)) {
          const id = link.subscriptions.size + 1;
          link.subscriptions.set(id, ch.topic);
          subscribe.push({id, channelId: ch.id});
        }
      }
      if (subscribe.length) send(JSON.stringify({op: "subscribe", subscriptions: subscribe}));
      break;
    }
    case "advertiseServices":
      for (const s of msg.services) link.services.set(s.name, s.id);
      if (link.services.has(TAKE_COMMAND) && token && !link.inCommand) takeCommand();
      break;
    case "status":
      text("status", `server: ${msg.message}`);
      break;
    case "serviceCallFailure": {
      const done = link.calls.get(msg.callId);
      link.calls.delete(msg.callId);
      if (done) done({accepted: false, reason: msg.message});
      break;
    }
  }
}

function onBinary(view) {
  const op = view.getUint8(0);
  if (op === MESSAGE_DATA) {
    const topic = link.subscriptions.get(view.getUint32(1, true));
    const body = JSON.parse(new TextDecoder().decode(new Uint8Array(view.buffer, 13)));
    if (topic === "/console/guidance") showGuidance(body);
    else if (topic === "/console/state") showState(body);
    else if (topic === "/console/consequence") showConsequence(body);
  } else if (op === SERVICE_CALL_RESPONSE) {
    const callId = view.getUint32(5, true);
    const encodingLength = view.getUint32(9, true);
    const payload = new Uint8Array(view.buffer, 13 + encodingLength);
    const done = link.calls.get(callId);
    link.calls.delete(callId);
    if (done) done(JSON.parse(new TextDecoder().decode(payload)));
  }
}

function send(data) {
  if (link.ws && link.ws.readyState === WebSocket.OPEN) link.ws.send(data);
}

function advertisePilot() {
  const channel = {id: link.pilotChannel, topic: PILOT_TOPIC, encoding: "json", schemaName: TWIST};
  send(JSON.stringify({op: "advertise", channels: [channel]}));
}

function call(service, request) {
  return new Promise((resolve) => {
    const serviceId = link.services.get(service);
    if (serviceId === undefined) {
      resolve({accepted: false, reason: `${service} is not offered (is the run started with --pilot?)`});
      return;
    }
    const callId = link.nextCall++;
    link.calls.set(callId, resolve);
    const encoding = new TextEncoder().encode("json");
    const payload = new TextEncoder().encode(JSON.stringify(request));
    const frame = new Uint8Array(13 + encoding.length + payload.length);
    const view = new DataView(frame.buffer);
    view.setUint8(0, SERVICE_CALL_REQUEST);
    view.setUint32(1, serviceId, true);
    view.setUint32(5, callId, true);
    view.setUint32(9, encoding.length, true);
    frame.set(encoding, 13);
    frame.set(payload, 13 + encoding.length);
    send(frame);
  });
}

// --- command and modes -----------------------------------------------------
function setCommand(inCommand) {
  link.inCommand = inCommand;
  lamp("command", inCommand ? "on" : "off", inCommand ? "in command" : "not in command");
}

async function takeCommand() {
  const reply = await call(TAKE_COMMAND, {token});
  setCommand(Boolean(reply.accepted));
  text("reply", reply.accepted ? reply.reason : `refused: ${reply.reason}`);
}

async function setMode(mode) {
  const reply = await call(SET_MODE, {mode, station: STATION});
  text("reply", reply.accepted ? `${mode}: ${reply.reason || "accepted"}` : `${mode} refused: ${reply.reason}`);
}

function publishStick(now) {
  // Sent whether or not this page holds command: the server counts and refuses what it must.
  const twist = {
    linear: {x: stick.surge, y: -stick.sway, z: 0},
    angular: {x: 0, y: 0, z: -stick.yaw},
  };
  const payload = new TextEncoder().encode(JSON.stringify(twist));
  const frame = new Uint8Array(5 + payload.length);
  new DataView(frame.buffer).setUint8(0, CLIENT_MESSAGE_DATA);
  new DataView(frame.buffer).setUint32(1, link.pilotChannel, true);
  frame.set(payload, 5);
  send(frame);
  stick.lastSent = now;
}

function showStick() {
  text("cmd-surge", stick.surge.toFixed(2));
  text("cmd-sway", stick.sway.toFixed(2));
  text("cmd-yaw", stick.yaw.toFixed(2));
  const pad = el("pad").getBoundingClientRect();
  const knob = el("knob");
  knob.style.left = `${(0.5 + stick.sway / 2) * pad.width}px`;
  knob.style.top = `${(0.5 - stick.surge / 2) * pad.height}px`;
}

function stickChanged() {
  showStick();
  const now = performance.now();
  if (now - stick.lastSent >= MIN_GAP_MS) publishStick(now);
}

const clamp = (v) => Math.max(-1, Math.min(1, v));

function padPointer(event) {
  const r = el("pad").getBoundingClientRect();
  stick.sway = clamp(((event.clientX - r.left) / r.width) * 2 - 1);
  stick.surge = clamp(1 - ((event.clientY - r.top) / r.height) * 2);
  stickChanged();
}

function setupStick() {
  const pad = el("pad");
  pad.addEventListener("pointerdown", (event) => {
    // No text selection from the drag: a second drag that starts on a selection becomes the
    // browser's drag-and-drop, and the pointer is cancelled under it (the stick then reads zero).
    event.preventDefault();
    stick.dragging = true;
    pad.setPointerCapture(event.pointerId);
    padPointer(event);
  });
  pad.addEventListener("pointermove", (event) => { if (stick.dragging) padPointer(event); });
  const release = () => {
    if (!stick.dragging) return;
    stick.dragging = false;
    stick.surge = stick.sway = 0; // a pad springs back, as a joystick does
    stickChanged();
  };
  pad.addEventListener("pointerup", release);
  pad.addEventListener("pointercancel", release);
  const yaw = el("yaw");
  yaw.addEventListener("input", () => { stick.yaw = Number(yaw.value); stickChanged(); });
  yaw.addEventListener("change", () => { yaw.value = "0"; stick.yaw = 0; stickChanged(); });
  window.addEventListener("gamepadconnected", (e) => { text("gamepad", `gamepad: ${e.gamepad.id}`); });
  window.addEventListener("gamepaddisconnected", () => { text("gamepad", "no gamepad"); stick.gamepad = false; });
  // Held at 10 Hz while this page's station pilots (the controller's dead man), or while the stick is off zero.
  setInterval(() => {
    const now = performance.now();
    const moved = stick.surge !== 0 || stick.sway !== 0 || stick.yaw !== 0;
    if ((stick.piloting || moved) && now - stick.lastSent >= SEND_PERIOD_MS) publishStick(now);
  }, SEND_PERIOD_MS / 2);
  requestAnimationFrame(pollGamepad);
}

function pollGamepad() {
  // The Gamepad API's standard mapping: axes 0/1 the left stick (x right, y down), 2 the right stick's x.
  const pads = navigator.getGamepads ? Array.from(navigator.getGamepads()).filter(Boolean) : [];
  if (pads.length && !stick.dragging) {
    const axes = pads[0].axes;
    const dead = (v) => (Math.abs(v) < 0.05 ? 0 : v);
    const surge = -dead(axes[1] || 0), sway = dead(axes[0] || 0), yaw = dead(axes[2] || 0);
    if (surge !== stick.surge || sway !== stick.sway || yaw !== stick.yaw || !stick.gamepad) {
      Object.assign(stick, {surge, sway, yaw, gamepad: true});
      stickChanged();
    }
  }
  requestAnimationFrame(pollGamepad);
}

// --- what the ship does ----------------------------------------------------
function lamp(id, cls, label) {
  const e = el(id);
  e.className = `lamp ${cls}`;
  e.textContent = label;
}

function showState(s) {
  text("sim-time", s.t_s.toFixed(2));
  text("mode", s.mode);
  text("commanded-by", s.commanded_by || "none");
  stick.piloting = s.commanded_by === TOPIC_STATION && PILOT_MODES.includes(s.mode);
  for (const b of document.querySelectorAll("#modes button")) b.classList.toggle("active", b.dataset.mode === s.mode);
  const [u, v, r] = s.pilot_command;
  text("pilot-used", `${u.toFixed(2)} ${v.toFixed(2)} ${r.toFixed(2)}${s.pilot_fresh ? "" : " (no command: dead man)"}`);
  text("pilot-refused", String(s.pilot_refused));
  text("pilot-ignored", String(s.pilot_ignored));
  text("pilot-clamped", String(s.pilot_clamped));
  showDial(s);
}

let limits = null;

function showDial(s) {
  if (!limits) return;
  // The deviation in the ship's frame, bow up: rotate the NED error by -psi.
  const dx = s.eta[0] - s.setpoint[0], dy = s.eta[1] - s.setpoint[1], psi = s.eta[2];
  const ahead = Math.cos(psi) * dx + Math.sin(psi) * dy;
  const starboard = -Math.sin(psi) * dx + Math.cos(psi) * dy;
  const scale = DIAL_ALARM_R / limits.position_alarm_m;
  const reach = Math.hypot(ahead, starboard) * scale;
  const shrink = reach > 100 ? 100 / reach : 1; // past the dial: on its edge
  el("ship-dot").setAttribute("cx", (starboard * scale * shrink).toFixed(1));
  el("ship-dot").setAttribute("cy", (-ahead * scale * shrink).toFixed(1));
}

function showGuidance(g) {
  limits = g;
  text("guidance-t", g.t_s.toFixed(1));
  const state = STATE_NAMES[g.limit_state] || "red";
  lamp("limit-state", state, `limits ${state}`);
  text("position-deviation", (g.position_deviation_m * 1e3).toFixed(1));
  text("position-warning", `${(g.position_warning_m * 1e3).toFixed(1)} mm`);
  text("position-alarm", `${(g.position_alarm_m * 1e3).toFixed(1)} mm`);
  text("heading-deviation", g.heading_deviation_deg.toFixed(2));
  text("heading-warning", `${g.heading_warning_deg.toFixed(1)} deg`);
  text("heading-alarm", `${g.heading_alarm_deg.toFixed(1)} deg`);
  text("utilization", (g.command_utilization * 100).toFixed(1));
  text("utilization-note", g.command_utilization >= UTILIZATION_CAP
    ? "(the thrusters in use cannot produce its direction exactly)"
    : g.command_utilization > 1 ? "(beyond capability)" : "");
  el("ring-warning").setAttribute("r", (DIAL_ALARM_R * g.position_warning_m / g.position_alarm_m).toFixed(1));
  const band = GAUGE_ALARM_X * g.heading_warning_deg / g.heading_alarm_deg;
  el("heading-warning-band").setAttribute("x", (-band).toFixed(1));
  el("heading-warning-band").setAttribute("width", (2 * band).toFixed(1));
  const needle = clamp(g.heading_deviation_deg / g.heading_alarm_deg * GAUGE_ALARM_X / 100) * 100;
  el("heading-needle").setAttribute("x1", needle.toFixed(1));
  el("heading-needle").setAttribute("x2", needle.toFixed(1));
  el("heading-needle").setAttribute("class", `needle ${Math.abs(g.heading_deviation_deg) >= g.heading_warning_deg ? "warn" : ""}`);
  showThrusters(g);
  showAlarms(g);
}

function showThrusters(g) {
  const body = el("thrusters").tBodies[0];
  g.thruster_names.forEach((name, i) => {
    let row = body.rows[i];
    if (!row || row.dataset.name !== name) {
      row = body.insertRow(i);
      row.dataset.name = name;
      row.innerHTML = '<td class="name"></td><td class="load"></td><td class="bar"><div class="fill"></div></td><td class="angle"></td>';
      row.cells[0].textContent = name;
    }
    const load = g.thruster_load[i];
    row.cells[1].textContent = `${(load * 100).toFixed(1)} %`;
    row.cells[3].textContent = `${g.thruster_angle_deg[i].toFixed(0)} deg`;
    const fill = row.cells[2].firstChild;
    fill.style.width = `${Math.min(load, 1) * 100}%`;
    fill.className = `fill ${load >= LOAD_RED ? "red" : load >= LOAD_ORANGE ? "orange" : ""}`;
  });
  while (body.rows.length > g.thruster_names.length) body.deleteRow(-1);
}

function showAlarms(g) {
  for (const a of [...g.active, ...g.changed]) alarms.set(`${a.name}@${a.raised_s}`, a);
  const body = el("alarms").tBodies[0];
  body.replaceChildren();
  const unit = (name) => (name === "position" ? "m" : name === "heading" ? "deg" : "");
  const sorted = Array.from(alarms.values()).sort((a, b) => b.raised_s - a.raised_s);
  for (const a of sorted) {
    const row = body.insertRow();
    row.className = `${LEVEL_NAMES[a.level] || ""} ${a.cleared_s < 0 ? "active" : "cleared"}`;
    const digits = a.name === "position" ? 4 : 2;
    for (const v of [a.raised_s.toFixed(1), a.name, LEVEL_NAMES[a.level] || a.level,
      `${a.value.toFixed(digits)} ${unit(a.name)}`, `${a.limit.toFixed(digits)} ${unit(a.name)}`,
      a.cleared_s < 0 ? "active" : a.cleared_s.toFixed(1)]) {
      row.insertCell().textContent = v;
    }
  }
}

// The online consequence analysis (a run with --consequence): per single failure, whether the
// thrusters left hold the load exactly (static) and what the fast-time run predicts (dynamic).
function showConsequence(c) {
  el("consequence-panel").hidden = false;
  text("consequence-t", c.t_s.toFixed(1));
  text("consequence-state", c.dynamic_state === "verdict" ? `dynamic from the cut at ${c.dynamic_cut_s.toFixed(0)} s`
    : c.dynamic_state);
  const body = el("consequence").tBodies[0];
  body.replaceChildren();
  for (const k of c.cases) {
    const row = body.insertRow();
    row.className = k.verdict === "alarm" ? "alarm active" : k.verdict === "warning" ? "warning active" : "";
    const margin = k.static_margin === null ? "no load" : k.static_margin.toFixed(2);
    const peak = k.peak_position_m === null ? "-" : `${(k.peak_position_m * 1000).toFixed(1)} mm`;
    const at = k.peak_position_after_s === null ? "-" : `${k.peak_position_after_s.toFixed(1)} s`;
    for (const v of [k.name, margin, k.static_holds ? "holds" : "fails", peak, at, k.verdict || "-"]) {
      row.insertCell().textContent = v;
    }
  }
}

// --- start -----------------------------------------------------------------
document.addEventListener("DOMContentLoaded", () => {
  for (const b of document.querySelectorAll("#modes button")) b.addEventListener("click", () => setMode(b.dataset.mode));
  el("take-command").addEventListener("click", takeCommand);
  if (!token) text("reply", "no token in the URL (#token=...): commands will be refused");
  setupStick();
  showStick();
  connect();
});
