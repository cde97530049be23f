// walkspec explorer: sliders for the walk, the plan and the inverse-dynamics estimate live, the
// simulation when the sliders rest. Talks to the JSON API of `walkspec serve` only.
"use strict";

const UNITS = {
  D_s: "m", T_c: "s", T_d: "s", T_o: "s", L_ao: "m", H_ao: "m", q_b: "rad", q_f: "rad",
  H_hmin: "m", H_hmax: "m", steps: "", sample_rate: "Hz", stand: "s", T_f: "s",
  trunk_pitch: "rad", trunk_sway: "rad",
};
const JOINTS = ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"];
const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#7fb2e5", "#f08a8b", "#98d594"];
const REST_MS = 700;
const DEBOUNCE_MS = 120;

const state = {
  defaults: null, walk: null, plan: null, specs: null, simulation: null,
  seq: 0, simSeq: 0, restTimer: null, debounceTimer: null, charts: {}, t0: performance.now(),
};

const $ = (id) => document.getElementById(id);

function sig(x, digits = 4) {
  if (x === null || x === undefined || !Number.isFinite(x)) return "-";
  if (x === 0) return "0";
  const a = Math.abs(x);
  if (a >= 1e-3 && a < 1e6) return Number(x.toPrecision(digits)).toString();
  return x.toExponential(digits - 1);
}

function setStatus(text, busy) {
  const s = $("status");
  s.textContent = text;
  s.dataset.state = busy ? "busy" : "idle";
}

function showError(message) {
  $("error").textContent = message || "";
}

async function post(path, body, signal) {
  const r = await fetch(path, {
    method: "POST", headers: { "content-type": "application/json" },
    body: JSON.stringify(body), signal,
  });
  const json = await r.json();
  if (!r.ok) {
    const field = json.field ? ` (field ${json.field})` : "";
    throw new Error(`${json.error}${field}`);
  }
  return json;
}

function buildSliders() {
  const box = $("sliders");
  box.textContent = "";
  for (const [name, range] of Object.entries(state.defaults.ranges)) {
    const value = state.walk[name];
    if (typeof value !== "number") continue;
    const div = document.createElement("div");
    div.className = "slider";
    const label = document.createElement("label");
    label.htmlFor = `p-${name}`;
    const unit = UNITS[name] ? ` [${UNITS[name]}]` : "";
    label.innerHTML = `<span>${name}${unit}</span><span class="value" id="v-${name}"></span>`;
    const input = document.createElement("input");
    input.type = "range";
    input.id = `p-${name}`;
    input.name = name;
    input.min = range.min;
    input.max = range.max;
    input.step = range.step;
    input.value = value;
    input.addEventListener("input", () => {
      state.walk[name] = name === "steps" ? Math.round(Number(input.value)) : Number(input.value);
      $(`v-${name}`).textContent = sig(state.walk[name]);
      schedule();
    });
    div.append(label, input);
    box.append(div);
    $(`v-${name}`).textContent = sig(value);
  }
}

function schedule() {
  clearTimeout(state.debounceTimer);
  clearTimeout(state.restTimer);
  state.debounceTimer = setTimeout(update, DEBOUNCE_MS);
}

async function update() {
  const seq = ++state.seq;
  const walk = { ...state.walk };
  setStatus("planning...", true);
  const t = performance.now();
  try {
    const [plan, specs] = await Promise.all([
      post("/api/plan", { walk }),
      post("/api/specs", { walk, simulate: false }),
    ]);
    if (seq !== state.seq) return; // a newer request is under way
    state.plan = plan;
    state.specs = specs;
    state.simulation = null;
    showError("");
    render();
    const s = $("status");
    s.dataset.updates = String(Number(s.dataset.updates) + 1);
    s.dataset.walk = JSON.stringify(walk);
    setStatus(`plan and estimate in ${Math.round(performance.now() - t)} ms`, false);
    if ($("auto-simulate").checked) {
      state.restTimer = setTimeout(() => simulate(seq), REST_MS);
    }
  } catch (e) {
    if (seq !== state.seq) return;
    showError(e.message);
    setStatus("the walk is not valid", false);
  }
}

async function simulate(seq = state.seq) {
  const walk = { ...state.walk };
  const simSeq = ++state.simSeq;
  setStatus("simulating...", true);
  const t = performance.now();
  try {
    const sim = await post("/api/specs", { walk, simulate: true });
    if (seq !== state.seq || simSeq !== state.simSeq) return;
    state.simulation = sim;
    renderSpecs();
    renderWalked();
    renderFit();
    const s = $("status");
    s.dataset.simulations = String(Number(s.dataset.simulations) + 1);
    setStatus(`simulated in ${Math.round(performance.now() - t)} ms`, false);
  } catch (e) {
    if (seq !== state.seq) return;
    showError(e.message);
    setStatus("the simulation failed", false);
  }
}

function render() {
  $("margin").textContent = `(margin ${sig(state.plan.margin * 1000, 3)} mm, x_sd ${sig(state.plan.x_sd)} m, x_ed ${sig(state.plan.x_ed)} m)`;
  renderCharts();
  renderSpecs();
  renderWalked();
  renderFit();
}

function chart(id, title, labels, data, opts = {}) {
  const el = $(id);
  const width = Math.max(320, el.clientWidth || 400);
  if (!state.charts[id]) {
    const series = [{ label: "t [s]" }].concat(labels.map((l, i) => ({
      label: l, stroke: (opts.colors || COLORS)[i % COLORS.length], width: 1.5,
      points: { show: false },
    })));
    state.charts[id] = new uPlot({
      width, height: 220, series, bands: opts.bands || [],
      scales: { x: { time: false } },
      axes: [{ label: "t [s]" }, { label: title }],
    }, data, el);
  } else {
    state.charts[id].setData(data);
  }
}

function renderCharts() {
  const z = state.plan.zmp;
  chart("chart-zmp", "x [m]", ["ZMP", "support: rear end", "support: front end"],
    [z.t, z.x, z.support.map((s) => s[0]), z.support.map((s) => s[1])],
    { colors: ["#d62728", "#2ca02c", "#2ca02c"], bands: [{ series: [3, 2], fill: "rgba(44,160,44,0.15)" }] });
  const s = state.specs.series;
  const cols = (rows) => JOINTS.map((_, j) => rows.map((r) => r[j]));
  chart("chart-torque", "N m", JOINTS, [s.t].concat(cols(s.torque)));
  chart("chart-speed", "rad/s", JOINTS, [s.t].concat(cols(s.speed)));
  chart("chart-power", "W", JOINTS, [s.t].concat(cols(s.power)));
}

function cell(tr, value, id) {
  const td = document.createElement("td");
  td.textContent = sig(value);
  if (id) {
    td.id = id;
    td.dataset.value = String(value);
  }
  tr.append(td);
}

function renderSpecs() {
  const main = state.simulation || state.specs;
  const est = state.specs.estimate;
  $("spec-source").textContent = state.simulation
    ? "(simulated; estimate beside)" : "(estimate; the simulation follows)";
  $("spec-source").dataset.simulated = String(Boolean(state.simulation));
  const body = document.querySelector("#specs tbody");
  body.textContent = "";
  main.specs.forEach((row, j) => {
    const tr = document.createElement("tr");
    const name = document.createElement("td");
    name.textContent = row.joint;
    tr.append(name);
    cell(tr, row.peak_torque, `spec-${row.joint}-peak_torque`);
    cell(tr, est[j].peak_torque, `est-${row.joint}-peak_torque`);
    cell(tr, row.peak_speed, `spec-${row.joint}-peak_speed`);
    cell(tr, row.peak_power, `spec-${row.joint}-peak_power`);
    cell(tr, est[j].peak_power);
    cell(tr, row.rms_torque, `spec-${row.joint}-rms_torque`);
    cell(tr, est[j].rms_torque);
    body.append(tr);
  });
}

function renderWalked() {
  const body = document.querySelector("#walked tbody");
  body.textContent = "";
  const rows = state.simulation && state.simulation.walked;
  if (!rows) {
    const tr = document.createElement("tr");
    tr.innerHTML = '<td colspan="4" class="left">after the simulation</td>';
    body.append(tr);
    return;
  }
  for (const w of rows) {
    const tr = document.createElement("tr");
    const bound = `${w.at_least ? ">=" : "<="} ${w.bound_shown}`;
    tr.innerHTML = `<td>${w.name}</td><td>${w.shown}</td><td>${bound}</td>`;
    const holds = document.createElement("td");
    holds.textContent = w.holds ? "yes" : "no";
    if (!w.holds) holds.className = "no";
    tr.append(holds);
    body.append(tr);
  }
}

function renderFit() {
  const source = state.simulation || state.specs;
  const body = document.querySelector("#fit tbody");
  body.textContent = "";
  for (const f of source.fit || []) {
    const tr = document.createElement("tr");
    const ok = f.motors.filter((m) => m.feasible)
      .map((m) => `${m.name} (${sig(m.min_ratio, 3)}-${sig(m.max_ratio, 3)})`);
    const out = f.motors.filter((m) => !m.feasible).map((m) => m.name);
    tr.innerHTML = `<td>${f.joint}</td><td class="left"></td><td class="left"></td>`;
    tr.children[1].textContent = ok.length ? ok.join(", ") : "none";
    tr.children[2].textContent = out.join(", ");
    body.append(tr);
  }
}

function nearest(ts, t) {
  let lo = 0;
  let hi = ts.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (ts[mid] <= t) lo = mid; else hi = mid;
  }
  return Math.abs(ts[hi] - t) < Math.abs(ts[lo] - t) ? hi : lo;
}

function drawStick() {
  const canvas = $("stick");
  const ctx = canvas.getContext("2d");
  const w = canvas.width;
  const h = canvas.height;
  ctx.clearRect(0, 0, w, h);
  if (state.plan) {
    const plan = state.plan;
    const fr = plan.frames;
    const t = ((performance.now() - state.t0) / 1000) % plan.duration;
    const k = nearest(fr.t, t);
    const pts = fr.points[k];
    const names = plan.point_names || [];
    const at = (name) => pts[Math.max(0, names.indexOf(name))];
    const hip = at("hip");
    const scale = h / 1.3; // pixels per metre
    const X = (x) => w / 2 + (x - hip[0]) * scale;
    const Z = (z) => h - 20 - z * scale;
    // Ground.
    ctx.strokeStyle = "#888";
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(0, Z(0));
    ctx.lineTo(w, Z(0));
    ctx.stroke();
    // Support band and ZMP.
    const zk = nearest(plan.zmp.t, t);
    const [lo, hi] = plan.zmp.support[zk];
    ctx.fillStyle = "rgba(44,160,44,0.35)";
    ctx.fillRect(X(lo), Z(0), X(hi) - X(lo), 6);
    ctx.fillStyle = "#d62728";
    ctx.beginPath();
    ctx.arc(X(plan.zmp.x[zk]), Z(0) + 3, 4, 0, 2 * Math.PI);
    ctx.fill();
    // Links.
    const line = (a, b, color, width) => {
      ctx.strokeStyle = color;
      ctx.lineWidth = width;
      ctx.beginPath();
      ctx.moveTo(X(a[0]), Z(a[1]));
      ctx.lineTo(X(b[0]), Z(b[1]));
      ctx.stroke();
    };
    line(at("hip"), at("trunk_top"), "#24364a", 6);
    for (const [side, color] of [["l", "#7fb2e5"], ["r", "#1f77b4"]]) {
      line(at("hip"), at(`knee_${side}`), color, 5);
      line(at(`knee_${side}`), at(`ankle_${side}`), color, 4);
      line(at(`ankle_${side}`), at(`heel_${side}`), color, 3);
      line(at(`heel_${side}`), at(`toe_${side}`), color, 3);
      line(at(`toe_${side}`), at(`ankle_${side}`), color, 3);
    }
    // Ground forces at the contact points (100 px per body weight).
    if (state.specs && state.specs.forces && state.specs.forces.t.length) {
      const fs = state.specs.forces;
      const fk = nearest(fs.t, t);
      const points = ["heel_r", "toe_r", "heel_l", "toe_l"];
      const weight = 600;
      ctx.strokeStyle = "#e67e22";
      ctx.lineWidth = 2;
      fs.f[fk].forEach((f, i) => {
        if (Math.abs(f[0]) + Math.abs(f[1]) < 1) return;
        const p = at(points[i]);
        const s = 100 / weight;
        ctx.beginPath();
        ctx.moveTo(X(p[0]), Z(p[1]));
        ctx.lineTo(X(p[0]) + f[0] * s, Z(p[1]) - f[1] * s);
        ctx.stroke();
      });
    }
    ctx.fillStyle = "#333";
    ctx.font = "12px system-ui";
    ctx.fillText(`t = ${t.toFixed(2)} s`, 8, 16);
  }
  requestAnimationFrame(drawStick);
}

async function start() {
  try {
    const r = await fetch("/api/defaults");
    state.defaults = await r.json();
    state.walk = { ...state.defaults.walk };
    buildSliders();
    $("simulate").addEventListener("click", () => simulate());
    $("reset").addEventListener("click", () => {
      state.walk = { ...state.defaults.walk };
      buildSliders();
      schedule();
    });
    requestAnimationFrame(drawStick);
    await update();
  } catch (e) {
    showError(`could not load the defaults: ${e.message}`);
  }
}

start();
