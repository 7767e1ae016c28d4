// The live page of one cell: polls the API and draws the Gantt chart (SVG), the actions
// the search weighed and the event log. Plain JS, no build step, nothing from outside.
"use strict";

const cellId = location.pathname.split("/")[2];
const api = (path) => fetch(`/cells/${cellId}${path}`).then((r) => {
  if (!r.ok) throw new Error(`${path}: HTTP ${r.status}`);
  return r.json();
});
const SVG = "http://www.w3.org/2000/svg";
let shown = null; // what the page last drew: "seq/decision seq"

function el(tag, attrs, text) {
  const node = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) node.setAttribute(k, v);
  if (text !== undefined) node.textContent = text;
  return node;
}

function drawGantt(schedule) {
  const svg = document.getElementById("gantt");
  svg.replaceChildren();
  const rowH = 26, left = 60, top = 20, width = Math.max(600, window.innerWidth - 80);
  const end = Math.max(schedule.makespan || 0, schedule.time, 1);
  const x = (t) => left + (t / end) * (width - left - 30);
  const agents = schedule.agents;
  const height = top + rowH * agents.length + 10;
  svg.setAttribute("width", width);
  svg.setAttribute("height", height);
  const step = Math.max(1, Math.pow(10, Math.floor(Math.log10(end / 5))));
  for (let t = 0; t <= end; t += step) {
    svg.append(el("line", { x1: x(t), x2: x(t), y1: top - 4, y2: height - 10, class: "axis" }));
    svg.append(el("text", { x: x(t) + 2, y: 12 }, String(t)));
  }
  agents.forEach((a, i) => svg.append(el("text", { x: 4, y: top + i * rowH + 17 }, a)));
  for (const r of schedule.assignments) {
    const row = agents.indexOf(r.agent);
    const classes = ["bar", r.phase];
    if (r.contingency) classes.push("contingency");
    if (r.outcome && r.outcome !== "success") classes.push("failure");
    const w = Math.max(1, x(r.end) - x(r.start));
    const g = el("g", {});
    const rect = el("rect", {
      x: x(r.start), y: top + row * rowH + 3, width: w, height: rowH - 6,
      class: classes.join(" "), "data-task": r.task, "data-phase": r.phase,
      "data-outcome": r.outcome || "",
    });
    rect.append(el("title", {}, `${r.task} (${r.agent}) ${r.start}–${r.end} ${r.phase}` +
      (r.outcome ? ` ${r.outcome}` : "")));
    g.append(rect);
    if (w > 7 * r.task.length) {
      g.append(el("text", { x: x(r.start) + 3, y: top + row * rowH + 17,
        class: "label " + classes.slice(1).join(" ") }, r.task));
    }
    svg.append(g);
  }
  svg.append(el("line", { x1: x(schedule.time), x2: x(schedule.time), y1: top - 4,
    y2: height - 10, class: "now" }));
  document.getElementById("schedule-note").textContent =
    `t = ${schedule.time}; makespan ${schedule.makespan ?? "?"} (planned part: ` +
    `${schedule.solver} ${schedule.status})`;
}

function cells(tr, values) {
  for (const v of values) {
    const td = document.createElement("td");
    td.textContent = v;
    tr.append(td);
  }
}

function drawAlternatives(decision) {
  const body = document.querySelector("#alternatives tbody");
  body.replaceChildren();
  if (!decision) return;
  const key = (as) => as.map((a) => `${a.task}→${a.agent}`).sort().join(", ");
  const chosen = key(decision.assignments);
  decision.alternatives.forEach((alt, i) => {
    const tr = document.createElement("tr");
    if (key(alt.assignments) === chosen) tr.className = "chosen";
    const m = alt.expected_makespan;
    cells(tr, [i + 1, key(alt.assignments) || "(wait)", m === null ? "–" : m.toFixed(1)]);
    body.append(tr);
  });
}

function drawEvents(events) {
  const body = document.querySelector("#events tbody");
  body.replaceChildren();
  for (const e of events.slice().reverse()) {
    const tr = document.createElement("tr");
    cells(tr, [e.seq, e.type, e.task, e.agent, e.time, e.received]);
    body.append(tr);
  }
}

async function refresh() {
  const status = document.getElementById("status");
  try {
    const state = await api("");
    const decision = state.last_decision;
    const key = `${state.seq}/${decision ? decision.seq : -1}`;
    document.getElementById("title").textContent =
      `cell ${state.id}: ${state.problem} (${state.search}, ${state.solver})`;
    if (key !== shown) {
      const [schedule, events] = await Promise.all([api("/schedule"), api("/events")]);
      drawGantt(schedule);
      drawAlternatives(decision);
      drawEvents(events);
      shown = key;
    }
    status.dataset.seq = state.seq;
    status.textContent = `t = ${state.time}, ${state.seq} events, ` +
      `${state.done.length} done, ${state.running.length} running, ` +
      `${state.pending.length} pending${state.complete ? " — complete" : ""}` +
      ` (updated ${new Date().toLocaleTimeString()})`;
  } catch (err) {
    status.textContent = `cannot reach the service: ${err.message}`;
  }
  setTimeout(refresh, 1000);
}

refresh();
