// The waylay playground. All the maths runs in wasm (crates/wasm over waylay-core); this file
// draws, edits the scenario TOML through wasm helpers, and talks to the tuning worker.
import init, { Playground, set_value, get_value, set_controller, set_reference, remove_value, scenario_json, specs_json }
  from './pkg/waylay_wasm.js';

const $ = (id) => document.getElementById(id);
// What the scenario file accepts comes from wasm (waylay-scenario's key specs): the page holds no
// list of controllers, gains, headings or trajectories of its own.
let SPECS = null;
let STRATEGIES = [];
const GHOST_COLORS = { reference: '#8e44ad', line_of_sight: '#e67e22', intercept: '#16a085' };

let wasm;            // the module's exports (memory)
let F = {};          // field name -> index in a sample
let N = 0;           // fields per sample
let toml = '';       // the scenario text: the single source of truth
let file = null;     // the scenario with defaults filled in (JSON from wasm)
let run = null;      // the main Playground
let ghosts = [];     // [{strategy, pg}] when comparing
let playing = false;
let worker = null;
let view = { cx: 0, cy: 0, scale: 35 }; // world (m) to canvas (px)

const api = { ready: false, errors: [] };
window.__waylay = api;

function showError(message) {
  const box = $('error');
  box.textContent = message;
  box.hidden = false;
}
function clearError() { $('error').hidden = true; $('error').textContent = ''; }

function rebuild() {
  try {
    file = JSON.parse(scenario_json(toml));
    run = new Playground(toml);
    ghosts = ghosts.length ? makeGhosts() : [];
    clearError();
  } catch (e) {
    run = null; ghosts = [];
    showError(e.message ?? String(e));
  }
  $('toml').value = toml;
  syncControls();
  fitView();
  draw();
}

function makeGhosts() {
  return STRATEGIES.map((s) => ({ strategy: s, pg: new Playground(set_value(toml, 'heading.strategy', JSON.stringify(s))) }));
}

function edit(path, value) { toml = set_value(toml, path, value); rebuild(); }

// --- reading wasm memory -------------------------------------------------------------------
function stateOf(pg) { return new Float64Array(wasm.memory.buffer, pg.state_ptr(), N); }
function traceOf(pg) { return new Float64Array(wasm.memory.buffer, pg.trace_ptr(), pg.trace_len()); }

// --- controls ------------------------------------------------------------------------------
function syncControls() {
  if (!file) return;
  const kind = file.controller.kind;
  $('controller').value = kind;
  $('strategy').value = file.heading.strategy;
  $('reference').value = file.reference.kind;
  $('plant').value = file.plant.model;
  $('torque').value = file.robot.torque_limit ?? '';
  const speedKey = refSpeedKey(file.reference.kind);
  const sp = speedKey ? file.reference[speedKey] : 0;
  $('refspeed').value = sp; $('refspeed').disabled = !speedKey;
  $('refspeed-out').textContent = speedKey ? `${sp} ${speedKey === 'rate' ? 'rad/s' : 'm/s'}` : '';
  const box = $('gains');
  if (box.dataset.kind !== kind) {
    box.dataset.kind = kind;
    box.innerHTML = '';
    for (const spec of gainSpecs(kind)) {
      const [lo, hi] = spec.typical;
      const row = document.createElement('div');
      row.className = 'gain';
      row.title = spec.doc;
      row.innerHTML = `<span>${spec.name}${spec.unit ? ` (${spec.unit})` : ''}</span>` +
        `<input type="range" min="${lo}" max="${hi}" step="any" data-gain="${spec.name}" aria-label="${spec.name}">` +
        `<input type="number" step="any" data-gain-num="${spec.name}" aria-label="${spec.name}">`;
      box.appendChild(row);
    }
    box.querySelectorAll('input').forEach((el) => el.addEventListener('change', (ev) => {
      const name = ev.target.dataset.gain ?? ev.target.dataset.gainNum;
      const v = Number(ev.target.value);
      if (Number.isFinite(v)) edit(`controller.${name}`, v.toString().includes('.') ? v.toString() : v.toFixed(1));
    }));
  }
  for (const { name } of gainSpecs(kind)) {
    const v = file.controller[name];
    box.querySelector(`[data-gain="${name}"]`).value = v;
    box.querySelector(`[data-gain-num="${name}"]`).value = v;
  }
}

// The controller's numeric parameters that apply to the scenario as it stands (kappa only in
// the state-dependent mode, and so on): those the filled-in file spells out.
function gainSpecs(kind) {
  return SPECS.controllers[kind].filter((k) => k.kind === 'number' && k.typical && file && file.controller[k.name] !== undefined);
}

// A trajectory's speed: its key in m/s or rad/s.
function refSpeedKey(kind) {
  const key = (SPECS.references[kind] ?? []).find((k) => k.kind === 'number' && (k.unit === 'm/s' || k.unit === 'rad/s'));
  return key?.name;
}

function fillSelect(id, options) {
  const sel = $(id);
  sel.innerHTML = '';
  for (const [value, label] of options) {
    const o = document.createElement('option');
    o.value = value; o.textContent = label;
    sel.appendChild(o);
  }
}

function buildControls() {
  SPECS = JSON.parse(specs_json());
  STRATEGIES = SPECS.strategies.map((s) => s.name);
  fillSelect('controller', Object.keys(SPECS.controllers).map((k) => [k, k.replace('_', ' ')]));
  fillSelect('strategy', SPECS.strategies.map((s) => [s.name, `${s.symbol} (${s.name.replace(/_/g, ' ')})`]));
  // Trajectories that need points of their own (knots, waypoints) are edited in the TOML box.
  const self = Object.entries(SPECS.references).filter(([, keys]) => keys.every((k) => k.default !== null));
  fillSelect('reference', self.map(([k]) => [k, k.replace('_', '-')]));
  const model = SPECS.plant.find((k) => k.name === 'model');
  fillSelect('plant', model.choices.map((c) => [c, c === 'dynamic' ? 'dynamic (eq. 8)' : 'ideal kinematic']));
}

function wire() {
  $('controller').addEventListener('change', (e) => { toml = set_controller(toml, e.target.value); rebuild(); });
  $('strategy').addEventListener('change', (e) => edit('heading.strategy', JSON.stringify(e.target.value)));
  $('reference').addEventListener('change', (e) => { toml = set_reference(toml, e.target.value); rebuild(); });
  $('refspeed').addEventListener('change', (e) => {
    const key = refSpeedKey(file.reference.kind);
    if (key) edit(`reference.${key}`, Number(e.target.value).toFixed(2));
  });
  $('plant').addEventListener('change', (e) => edit('plant.model', JSON.stringify(e.target.value)));
  $('torque').addEventListener('change', (e) => {
    const v = Number(e.target.value);
    if (e.target.value === '' ) { toml = remove_value(toml, 'robot.torque_limit'); rebuild(); }
    else edit('robot.torque_limit', Number.isFinite(v) ? v.toFixed(3) : e.target.value);
  });
  $('play').addEventListener('click', () => { playing = true; });
  $('pause').addEventListener('click', () => { playing = false; });
  $('step').addEventListener('click', () => { playing = false; advance(10); draw(); });
  $('reset').addEventListener('click', () => { playing = false; rebuild(); });
  $('compare').addEventListener('click', () => {
    ghosts = ghosts.length ? [] : makeGhosts();
    $('compare').textContent = ghosts.length ? 'Stop comparing' : 'Compare the three headings';
    draw();
  });
  $('apply').addEventListener('click', () => { toml = $('toml').value; rebuild(); });
  $('load').addEventListener('change', async (e) => {
    const f = e.target.files[0];
    if (f) { toml = await f.text(); rebuild(); }
  });
  $('save').addEventListener('click', () => {
    const a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([toml], { type: 'application/toml' }));
    a.download = 'scenario.toml';
    a.click();
  });
  $('tune').addEventListener('click', startTune);
  $('cancel').addEventListener('click', () => worker && worker.postMessage({ type: 'cancel' }));
  wireDrag();
}

// --- stepping ------------------------------------------------------------------------------
function advance(n) {
  try {
    if (run && !run.finished()) run.step(n);
    for (const g of ghosts) if (!g.pg.finished()) g.pg.step(n);
  } catch (e) {
    showError(e.message ?? String(e));
    playing = false;
  }
}

function frame() {
  if (playing && run) {
    advance(Number($('speed').value));
    if (run.finished()) playing = false;
    draw();
  }
  requestAnimationFrame(frame);
}

// --- drawing -------------------------------------------------------------------------------
function toPx(x, y) { const c = $('world'); return [c.width / 2 + (x - view.cx) * view.scale, c.height / 2 - (y - view.cy) * view.scale]; }
function toWorld(px, py) { const c = $('world'); return [view.cx + (px - c.width / 2) / view.scale, view.cy - (py - c.height / 2) / view.scale]; }

function fitView() {
  if (!run) return;
  const pg = new Playground(toml); // a throwaway run to see the whole path once
  while (pg.step(2000)) { /* to the horizon */ }
  const t = traceOf(pg);
  let [x0, x1, y0, y1] = [Infinity, -Infinity, Infinity, -Infinity];
  for (let i = 0; i < t.length; i += N) {
    for (const [x, y] of [[t[i + F.x], t[i + F.y]], [t[i + F.x_d], t[i + F.y_d]]]) {
      x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
    }
  }
  pg.free();
  const c = $('world');
  view.cx = (x0 + x1) / 2; view.cy = (y0 + y1) / 2;
  view.scale = Math.min(c.width / (x1 - x0 + 2), c.height / (y1 - y0 + 2), 80);
}

function path(ctx, t, ix, iy, color, width, dash = []) {
  ctx.strokeStyle = color; ctx.lineWidth = width; ctx.setLineDash(dash);
  ctx.beginPath();
  for (let i = 0; i < t.length; i += N) {
    const [px, py] = toPx(t[i + ix], t[i + iy]);
    if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
  }
  ctx.stroke(); ctx.setLineDash([]);
}

function robot(ctx, x, y, th, color, alpha = 1) {
  const [px, py] = toPx(x, y);
  const s = view.scale;
  const L = Math.max(file.robot.half_track * s, 6), R = Math.max(file.robot.wheel_radius * s * 2, 4);
  ctx.save(); ctx.globalAlpha = alpha; ctx.translate(px, py); ctx.rotate(-th);
  ctx.fillStyle = color; ctx.fillRect(-L, -L * 0.8, 2 * L, 1.6 * L);
  ctx.fillStyle = '#222'; ctx.fillRect(-R, -L * 0.8 - 3, 2 * R, 3); ctx.fillRect(-R, L * 0.8, 2 * R, 3);
  ctx.strokeStyle = '#000'; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(0, 0); ctx.lineTo(L * 1.9, 0); ctx.stroke();
  ctx.restore();
}

function draw() {
  const c = $('world'), ctx = c.getContext('2d');
  ctx.clearRect(0, 0, c.width, c.height);
  grid(ctx, c);
  if (!run || !file) return;
  const t = traceOf(run), s = stateOf(run);
  path(ctx, t, F.x_d, F.y_d, '#c0392b88', 2);
  path(ctx, t, F.x, F.y, '#2471a3', 2);
  for (const g of ghosts) {
    const gt = traceOf(g.pg), gs = stateOf(g.pg);
    path(ctx, gt, F.x, F.y, GHOST_COLORS[g.strategy] + '99', 1.5, [4, 3]);
    if (Number.isFinite(gs[F.x])) robot(ctx, gs[F.x], gs[F.y], gs[F.theta], GHOST_COLORS[g.strategy], 0.45);
  }
  const p0 = file.robot.initial_pose;
  const started = Number.isFinite(s[F.x]);
  const [x, y, th] = started ? [s[F.x], s[F.y], s[F.theta]] : p0;
  const target = started ? [s[F.x_d], s[F.y_d], s[F.theta_r]] : targetStart();
  // Line of sight and the virtual reference (predicted interception point).
  ctx.strokeStyle = '#999'; ctx.setLineDash([5, 4]); ctx.lineWidth = 1;
  ctx.beginPath(); ctx.moveTo(...toPx(x, y)); ctx.lineTo(...toPx(target[0], target[1])); ctx.stroke(); ctx.setLineDash([]);
  if (started && Number.isFinite(s[F.intercept_x])) {
    const [ix, iy] = toPx(s[F.intercept_x], s[F.intercept_y]);
    ctx.strokeStyle = '#27ae60'; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(ix, iy, 7, 0, 2 * Math.PI); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(...toPx(x, y)); ctx.lineTo(ix, iy); ctx.stroke();
  }
  robot(ctx, target[0], target[1], target[2], '#c0392b');
  robot(ctx, x, y, th, '#2471a3');
  if (!started) { // the heading handle of the start pose
    const [hx, hy] = toPx(p0[0] + 0.8 * Math.cos(p0[2]), p0[1] + 0.8 * Math.sin(p0[2]));
    ctx.fillStyle = '#2471a3'; ctx.beginPath(); ctx.arc(hx, hy, 5, 0, 2 * Math.PI); ctx.fill();
  }
  $('clock').textContent = `t = ${(started ? s[F.t] : 0).toFixed(2)} s`;
  plots(t);
  metrics();
}

function grid(ctx, c) {
  ctx.strokeStyle = '#eee'; ctx.lineWidth = 1;
  const [wx0, wy1] = toWorld(0, 0), [wx1, wy0] = toWorld(c.width, c.height);
  for (let gx = Math.ceil(wx0); gx <= wx1; gx++) { const [px] = toPx(gx, 0); ctx.beginPath(); ctx.moveTo(px, 0); ctx.lineTo(px, c.height); ctx.stroke(); }
  for (let gy = Math.ceil(wy0); gy <= wy1; gy++) { const [, py] = toPx(0, gy); ctx.beginPath(); ctx.moveTo(0, py); ctx.lineTo(c.width, py); ctx.stroke(); }
}

function targetStart() {
  const pg = new Playground(toml); pg.step(1); const s = Array.from(stateOf(pg)); pg.free();
  return [s[F.x_d], s[F.y_d], s[F.theta_r]];
}

function linePlot(canvas, t, series, label, mark) {
  const ctx = canvas.getContext('2d'), W = canvas.width, H = canvas.height;
  ctx.clearRect(0, 0, W, H);
  const horizon = run.horizon();
  let lo = Infinity, hi = -Infinity;
  for (const [ix] of series) for (let i = ix; i < t.length; i += N) if (Number.isFinite(t[i])) { lo = Math.min(lo, t[i]); hi = Math.max(hi, t[i]); }
  if (!Number.isFinite(lo)) { lo = -1; hi = 1; }
  if (hi - lo < 1e-9) { hi += 1; lo -= 1; }
  const X = (v) => 40 + (W - 50) * v / horizon, Y = (v) => H - 20 - (H - 40) * (v - lo) / (hi - lo);
  ctx.strokeStyle = '#ccc'; ctx.beginPath(); ctx.moveTo(X(0), Y(0)); ctx.lineTo(X(horizon), Y(0)); ctx.stroke();
  ctx.fillStyle = '#333'; ctx.font = '11px sans-serif';
  ctx.fillText(label, 44, 12); ctx.fillText(hi.toPrecision(3), 2, 24); ctx.fillText(lo.toPrecision(3), 2, H - 22);
  ctx.fillText(`${horizon} s`, W - 34, H - 6);
  series.forEach(([ix, color, name], k) => {
    ctx.strokeStyle = color; ctx.lineWidth = 1.5; ctx.beginPath();
    for (let i = 0; i < t.length; i += N) { const x = X(t[i + F.t]), y = Y(t[i + ix]); if (i === 0) ctx.moveTo(x, y); else ctx.lineTo(x, y); }
    ctx.stroke(); ctx.fillStyle = color; ctx.fillText(name, 200 + 70 * k, 12);
  });
  if (mark != null) { ctx.strokeStyle = '#27ae60'; ctx.setLineDash([3, 3]); ctx.beginPath(); ctx.moveTo(X(mark), 16); ctx.lineTo(X(mark), H - 20); ctx.stroke(); ctx.setLineDash([]); ctx.fillStyle = '#27ae60'; ctx.fillText(`converged ${mark.toFixed(2)} s`, X(mark) + 4, 24); }
}

function plots(t) {
  const conv = run.convergence_time();
  linePlot($('errors'), t, [[F.xe_tracking, '#2471a3', 'x_e (m)'], [F.ye_tracking, '#c0392b', 'y_e (m)'], [F.thetae_tracking, '#27ae60', 'theta_e (rad)']],
    'tracking error', run.finished() ? conv : null);
  linePlot($('signals'), t, [[F.v_c, '#8e44ad', 'v_c (m/s)'], [F.w_c, '#e67e22', 'w_c (rad/s)']], 'control signals', null);
}

let lastSummary = null;
function metrics() {
  const s = JSON.parse(run.summary_json());
  lastSummary = s;
  const rows = [['ITSE (tracking)', s.itse_tracking.toFixed(4)], ['ITSE (control, paper J)', s.itse_control.toFixed(4)],
    ['convergence (s)', s.convergence_tracking_s == null ? '-' : s.convergence_tracking_s.toFixed(3)],
    ['energy (J)', s.mechanical_energy_j.toFixed(1)], ['int T^2 dt', s.torque_energy.toFixed(1)], ['peak torque (N m)', s.peak_torque_nm.toFixed(1)]];
  for (const g of ghosts) {
    const gsum = JSON.parse(g.pg.summary_json());
    rows.push([`${g.strategy}: ITSE / conv.`, `${gsum.itse_tracking.toFixed(4)} / ${gsum.convergence_tracking_s == null ? '-' : gsum.convergence_tracking_s.toFixed(2)}`]);
  }
  $('metrics').tBodies[0].innerHTML = rows.map(([k, v]) => `<tr><td>${k}</td><td>${v}</td></tr>`).join('');
}

// --- dragging the starts -------------------------------------------------------------------
function wireDrag() {
  const c = $('world');
  let mode = null;
  const pos = (e) => { const r = c.getBoundingClientRect(); return toWorld((e.clientX - r.left) * c.width / r.width, (e.clientY - r.top) * c.height / r.height); };
  c.addEventListener('pointerdown', (e) => {
    if (!file) return;
    const [wx, wy] = pos(e);
    const p0 = file.robot.initial_pose;
    const handle = [p0[0] + 0.8 * Math.cos(p0[2]), p0[1] + 0.8 * Math.sin(p0[2])];
    const tgt = targetStart();
    const near = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1]) < 12 / view.scale + 0.15;
    mode = near([wx, wy], handle) ? 'heading' : near([wx, wy], p0) ? 'robot' : near([wx, wy], tgt) ? 'target' : null;
    if (mode) { playing = false; c.setPointerCapture(e.pointerId); }
  });
  c.addEventListener('pointerup', (e) => {
    if (!mode) return;
    const [wx, wy] = pos(e);
    const p0 = file.robot.initial_pose;
    const r2 = (v) => Number(v.toFixed(2));
    if (mode === 'robot') toml = set_value(toml, 'robot.initial_pose', `[${r2(wx)}, ${r2(wy)}, ${p0[2]}]`);
    if (mode === 'heading') toml = set_value(toml, 'robot.initial_pose', `[${p0[0]}, ${p0[1]}, ${Math.atan2(wy - p0[1], wx - p0[0]).toFixed(4)}]`);
    if (mode === 'target') moveTarget(wx, wy);
    mode = null;
    rebuild();
  });
}

function moveTarget(wx, wy) {
  const r = file.reference;
  const r2 = (v) => v.toFixed(2);
  if (r.kind === 'circle') {
    const [cx, cy] = r.center;
    toml = set_value(toml, 'reference.start_angle', Math.atan2(wy - cy, wx - cx).toFixed(4));
    toml = set_value(toml, 'reference.radius', Math.max(0.5, Math.hypot(wx - cx, wy - cy)).toFixed(2));
  } else if (r.kind === 'line' || r.kind === 'sinusoid') {
    toml = set_value(toml, 'reference.start', `[${r2(wx)}, ${r2(wy)}]`);
  } else if (r.kind === 'stationary') {
    toml = set_value(toml, 'reference.pose', `[${r2(wx)}, ${r2(wy)}, ${r.pose[2]}]`);
  } else {
    toml = set_value(toml, 'reference.center', `[${r2(wx - 0)}, ${r2(wy)}]`);
  }
}

// --- tuning in a worker --------------------------------------------------------------------
function startTune() {
  if (worker) return;
  worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
  const history = [];
  $('tune').disabled = true; $('cancel').disabled = false; $('tune-status').textContent = 'starting';
  worker.onmessage = (ev) => {
    const m = ev.data;
    if (m.type === 'progress') {
      $('progress').max = m.max; $('progress').value = m.iteration;
      history.push(m.best);
      $('tune-status').textContent = `iteration ${m.iteration}/${m.max}, best ${m.best.toPrecision(5)}: ` +
        m.names.map((n, i) => `${n} = ${m.position[i].toFixed(3)}`).join(', ');
      costPlot(history);
    } else if (m.type === 'done' || m.type === 'cancelled' || m.type === 'error') {
      if (m.type === 'error') showError(m.message);
      if (m.type !== 'error') {
        toml = m.tuned;
        $('tune-status').textContent = `${m.type === 'done' ? 'done' : 'cancelled'}: ${m.reason}; best ${m.best.toPrecision(5)}, gains applied`;
        rebuild();
      }
      worker.terminate(); worker = null;
      $('tune').disabled = false; $('cancel').disabled = true;
      api.tuneFinished = m.type;
    }
  };
  worker.postMessage({ type: 'start', toml });
}

function costPlot(h) {
  const c = $('cost'), ctx = c.getContext('2d');
  ctx.clearRect(0, 0, c.width, c.height);
  const ok = h.filter((v) => v < 1e5);
  if (!ok.length) return;
  const lo = Math.log10(Math.min(...ok)), hi = Math.log10(Math.max(...ok)) + 1e-9;
  ctx.strokeStyle = '#2471a3'; ctx.beginPath();
  h.forEach((v, i) => { const x = 5 + (c.width - 10) * i / Math.max(1, h.length - 1); const y = c.height - 5 - (c.height - 10) * (Math.log10(Math.min(v, 1e5)) - lo) / (hi - lo + 1e-9); if (i) ctx.lineTo(x, y); else ctx.moveTo(x, y); });
  ctx.stroke();
  ctx.fillStyle = '#333'; ctx.font = '11px sans-serif'; ctx.fillText('best cost (log)', 8, 12);
}

// --- start ---------------------------------------------------------------------------------
async function main() {
  window.addEventListener('error', (e) => api.errors.push(String(e.message)));
  wasm = await init();
  buildControls();
  Playground.fields().forEach((f, i) => { F[f] = i; });
  N = Object.keys(F).length;
  toml = await (await fetch('./pkg/paper-circle.toml')).text();
  wire();
  rebuild();
  requestAnimationFrame(frame);
  api.ready = true;
  // Hooks for tests and the console.
  api.toml = () => toml;
  api.setToml = (text) => { toml = text; rebuild(); };
  api.runToEnd = () => { while (run && run.step(5000)) { /* */ } draw(); return run ? run.summary_json() : null; };
  api.summary = () => lastSummary;
  api.ghosts = () => ghosts.length;
  api.startPx = () => { // the robot's start on the canvas, in CSS pixels from its corner
    const c = $('world'), r = c.getBoundingClientRect();
    const [x, y] = toPx(file.robot.initial_pose[0], file.robot.initial_pose[1]);
    return [x * r.width / c.width, y * r.height / c.height];
  };
}
main();
