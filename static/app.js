// pointbot landing page: the viser link (its real port comes from /api/info), a status box
// polled from /api/state and /api/health, and the live event log over WS /ws/events.
"use strict";

const MAX_EVENTS = 200;
const $ = (id) => document.getElementById(id);
let lastId = 0;

// With a token in force the page is opened as /?token=...: every call passes it on.
const TOKEN = new URLSearchParams(location.search).get("token");
const withToken = (url) => TOKEN ? `${url}${url.includes("?") ? "&" : "?"}token=${encodeURIComponent(TOKEN)}` : url;

async function getJSON(path) {
  const response = await fetch(path, TOKEN ? { headers: { Authorization: `Bearer ${TOKEN}` } } : {});
  if (!response.ok) throw new Error(`${path}: ${response.status}`);
  return response.json();
}

function describe(event) {
  const parts = [(event.t ?? 0).toFixed(2).padStart(7), event.type];  // the number is the id
  if (event.compass) parts.push(`${event.body_id} ${event.compass} ${Math.round(event.heading_deg)}°`);
  if (event.speed !== undefined) parts.push(`speed ${event.speed.toFixed(2)}`);
  if (event.reason) parts.push(`(${event.reason})`);
  if (event.type === "operator_changed") parts.push(`→ ${event.body_id}`);
  if (event.type === "config_changed") parts.push(`(${event.origin})`);
  return parts.join(" ");
}

function addEvent(event) {
  if (event.id <= lastId) return;
  lastId = event.id;
  const item = document.createElement("li");
  item.className = event.type;
  item.value = event.id;
  item.textContent = describe(event);
  const list = $("events");
  list.prepend(item);
  while (list.children.length > MAX_EVENTS) list.lastChild.remove();
}

function connect() {
  const scheme = location.protocol === "https:" ? "wss" : "ws";
  const socket = new WebSocket(withToken(`${scheme}://${location.host}/ws/events?since=${lastId}`));
  socket.onopen = () => { $("ws-state").textContent = "live"; $("ws-state").className = "badge live"; };
  socket.onmessage = (message) => addEvent(JSON.parse(message.data));
  socket.onclose = () => {
    $("ws-state").textContent = "reconnecting";
    $("ws-state").className = "badge";
    setTimeout(connect, 1000);
  };
}

async function refresh() {
  try {
    const [state, health] = await Promise.all([getJSON("/api/state"), getJSON("/api/health")]);
    $("source").textContent = health.source;
    $("rate").textContent = `${health.frame_rate_hz.toFixed(1)} Hz, recognizer ${health.recognizer_ms.toFixed(2)} ms`;
    $("operator").textContent = state.operator_id ?? "none";
    const g = state.gesture;
    $("gesture").textContent = g ? `${g.arm} arm, ${g.compass} ${Math.round(g.heading_deg)}°, ${g.speed.toFixed(2)} px/s` : "none";
    const r = state.robot;
    $("robot").textContent = r
      ? `(${r.robot.x.toFixed(1)}, ${r.robot.y.toFixed(1)}) px, ${r.metrics.gestures} gesture(s), ${r.metrics.wall_hits} hits${r.goal_reached ? ", goal reached" : ""}`
      : "none";
  } catch (error) {
    $("source").textContent = `unreachable (${error.message})`;
  }
}

async function main() {
  try {
    const info = await getJSON("/api/info");
    if (info.viser_url) {
      const url = new URL(info.viser_url);
      url.hostname = location.hostname;  // the same host the page came from
      $("viser-link").href = url.toString();
      $("viser-link").textContent = `Open the 3D view (port ${url.port})`;
    } else {
      $("viser-link").textContent = "3D view not running";
    }
  } catch (error) {
    $("viser-link").textContent = "3D view: unknown";
  }
  connect();
  refresh();
  setInterval(refresh, 1000);
}

main();
