// The waylay playground. All the maths runs in wasm (crates/wasm over waylay-core); these
// modules draw, edit the scenario text through wasm, and talk to the tuning worker, around the
// one state object of state.js.
import init, { Playground } from '../pkg/waylay_wasm.js';
import { state, on, announce, clock } from './state.js';
import { setScenario, restart, paperDefaults, burger, toggleCompare, togglePlay, advance, finished } from './scenario.js';
import { buildControls, updateMetrics } from './controls.js';
import { setupWorld, drawWorld, toPx, figure } from './world.js';
import { setupCharts, drawCharts, chartFigures } from './charts.js';
import { wireDrag } from './drag.js';
import { startTune, cancelTune, takeOffer, drawCost } from './tune.js';
import { saveToml, saveCsv, saveJson, savePng, traceCsv, summaryJson } from './exports.js';
import { decode, keepHash } from './hash.js';
import { stepsFor, spent, played, reachedRate, resetPace } from './pace.js';

const $ = (id) => document.getElementById(id);
const MAX_FILE = 1 << 20; // the scenario reader's limit (bytes)

const api = { ready: false, errors: [], frames: [] };
window.__waylay = api;

let dirty = true;

function showError() {
  $('error').hidden = !state.error;
  $('error-text').textContent = state.error ?? '';
}

// Selects the line and column a located message names (`error: NAME:LINE:COL: ...`).
function showInEditor() {
  const prefix = `error: ${state.name}:`;
  const m = state.error?.startsWith(prefix) && state.error.slice(prefix.length).match(/^(\d+):(\d+):/);
  const area = $('toml');
  area.scrollIntoView({ block: 'center' });
  area.focus();
  if (!m) return;
  const lines = area.value.split('\n');
  const line = Math.min(Number(m[1]), lines.length) - 1;
  const start = lines.slice(0, line).reduce((n, l) => n + l.length + 1, 0);
  area.setSelectionRange(start, start + (lines[line]?.length ?? 0));
}

function syncStage() {
  showError();
  $('toml').value = state.toml;
  $('tune').disabled = !state.file || !!state.tune.worker;
  $('compare').textContent = state.comparing ? 'Stop comparing' : 'Compare the headings';
  $('compare').setAttribute('aria-pressed', String(state.comparing));
  dirty = true;
}

function syncPlay() {
  const label = finished() ? 'Replay' : state.playing ? 'Pause' : 'Play';
  if ($('play').textContent !== label) $('play').textContent = label;
  const t = clock();
  const horizon = state.file ? state.file.simulation.horizon : 0;
  $('clock').textContent = `t = ${t.toFixed(2)} s of ${horizon} s`;
}

/** The most the first simulated second plays at while "slow first second" is on (× real time). */
const SLOW_START = 0.2;

function rateText(r) {
  return `${r < 1 ? r.toPrecision(2) : Math.round(r * 10) / 10}× real time`;
}

/** The rate the run plays at now: the slider's, at most SLOW_START in the first second. */
function playRate() {
  const slowed = $('slow-start').checked && clock() < 1 && state.rate > SLOW_START;
  return slowed ? SLOW_START : state.rate;
}

// What the rate slider's output says: the rate asked, and the rate the runs reach when this
// device cannot keep up with it.
function showRate() {
  const r = playRate();
  const reached = state.playing ? reachedRate(performance.now()) : null;
  const runs = 1 + state.ghosts.length;
  const asked = r === state.rate ? rateText(r) : `${rateText(r)} for the first second, then ${rateText(state.rate)}`;
  const text = reached === null ? asked
    : `${asked} asked; ${runs === 1 ? 'the run reaches' : `the ${runs} runs reach`} ${rateText(reached)} on this device`;
  if ($('rate-out').value !== text) $('rate-out').value = text;
  // A screen reader says the rate, not the slider's exponent.
  $('rate').setAttribute('aria-valuetext', text);
}

function setRate(log10) {
  state.rate = 10 ** log10;
  showRate();
}

let last = null;
function frame(ts) {
  api.frames.push(ts);
  if (api.frames.length > 4000) api.frames.splice(0, 2000);
  const elapsed = last === null ? 0 : Math.min((ts - last) / 1000, 0.1);
  last = ts;
  if (state.playing && state.run && state.file) {
    const n = stepsFor(playRate() * elapsed / state.file.simulation.dt, ts);
    const t0 = performance.now();
    advance(n);
    spent(n, performance.now() - t0);
    played(clock(), ts);
    dirty = true;
  } else {
    resetPace();
  }
  if (dirty) {
    dirty = false;
    drawWorld();
    drawCharts();
    updateMetrics();
    syncPlay();
    showRate();
  }
  requestAnimationFrame(frame);
}

async function loadFile(file) {
  if (file.size > MAX_FILE) {
    state.error = `error: ${file.name}: longer than ${MAX_FILE} bytes: not a scenario file`;
    announce('scenario');
    return;
  }
  setScenario(await file.text(), { name: file.name, refit: true });
}

async function loadHash(hash) {
  try {
    const shared = await decode(hash);
    if (shared) { setScenario(shared.text, { name: shared.name, refit: true }); return; }
  } catch (e) {
    paperDefaults();
    state.error = `error: ${e.message}`;
    announce('scenario');
    return;
  }
  paperDefaults();
}

function wire() {
  $('play').addEventListener('click', togglePlay);
  $('step').addEventListener('click', () => {
    if (!state.file) return;
    state.playing = false;
    advance(Math.max(1, Math.round(0.1 / state.file.simulation.dt)));
    dirty = true;
  });
  $('reset').addEventListener('click', restart);
  // After drags the path may have left the view: frame it and the start again.
  $('fit').addEventListener('click', () => { state.view.fitted = false; announce('scenario'); });
  $('paper').addEventListener('click', paperDefaults);
  $('burger').addEventListener('click', () => burger().catch((e) => { state.error = `error: ${e.message}`; announce('scenario'); }));
  $('rate').addEventListener('input', (e) => setRate(Number(e.target.value)));
  $('slow-start').addEventListener('change', () => { dirty = true; });
  $('compare').addEventListener('click', toggleCompare);
  $('tune').addEventListener('click', startTune);
  $('cancel').addEventListener('click', cancelTune);
  $('tune-offer').addEventListener('click', takeOffer);
  $('error-show').addEventListener('click', showInEditor);
  $('apply').addEventListener('click', () => setScenario($('toml').value, { refit: true }));
  $('load-button').addEventListener('click', () => $('load').click());
  $('load').addEventListener('change', async (e) => {
    const f = e.target.files[0];
    e.target.value = ''; // the same file again is a new load
    if (f) await loadFile(f);
  });
  $('save').addEventListener('click', saveToml);
  $('share').addEventListener('click', async () => {
    try { await navigator.clipboard.writeText(location.href); $('share-status').textContent = 'link copied'; }
    catch { $('share-status').textContent = 'the address bar holds the link'; }
  });
  // An export that fails (a run that fails on the way, memory) is shown, not thrown.
  const guarded = (fn) => () => {
    try { fn(); } catch (e) { state.error = `error: the export failed: ${e.message ?? e}`; announce('scenario'); }
  };
  for (const id of ['world', 'errors', 'signals']) $(`png-${id}`).addEventListener('click', guarded(() => savePng(id)));
  $('png-world-2x').addEventListener('click', guarded(() => savePng('world', 2)));
  $('export-csv').addEventListener('click', guarded(saveCsv));
  $('export-json').addEventListener('click', guarded(saveJson));
  // Space plays and pauses wherever the user is not typing, a focused button included: the
  // browser would otherwise press the last button clicked again (Compare off, one more Step).
  const typing = (t) => t.closest?.('textarea, select, [contenteditable], '
    + 'input:not([type=button]):not([type=checkbox]):not([type=radio]):not([type=range])');
  const space = (e) => e.key === ' ' && !e.ctrlKey && !e.metaKey && !e.altKey && !typing(e.target);
  document.addEventListener('keydown', (e) => {
    if (!space(e)) return;
    e.preventDefault();
    if (!e.repeat) togglePlay();
  });
  // A button activates on Space's release: that is the default to cancel too.
  document.addEventListener('keyup', (e) => { if (space(e)) e.preventDefault(); });
  // The page's own updates use replaceState, which fires no hashchange: this is a pasted link.
  window.addEventListener('hashchange', (e) => loadHash(new URL(e.newURL).hash));
  on('scenario', syncStage);
  on('frame', () => { dirty = true; });
  on('tune', drawCost);
}

function hooks() {
  Object.assign(api, {
    state,
    toml: () => state.toml,
    setToml: (text, name) => setScenario(text, { name, refit: true }),
    runToEnd: () => { while (state.run && !state.run.finished()) advance(20000); dirty = true; return state.run ? state.run.summary_json() : null; },
    stepTo: (t) => {
      const dt = state.file ? state.file.simulation.dt : 1e-3;
      while (state.run && !state.run.finished() && clock() < t) state.run.step(Math.min(1000, Math.max(1, Math.ceil((t - clock()) / dt))));
      dirty = true;
    },
    ghosts: () => state.ghosts.length,
    px: (x, y) => { const c = $('world'), r = c.getBoundingClientRect(); const [px, py] = toPx(x, y); return [px * r.width / c.width, py * r.height / c.height]; },
    startPx: () => api.px(...state.file.robot.initial_pose),
    targetPx: () => api.px(...state.run.target_pose(0)),
    figures: () => ({ world: { ...figure }, ...JSON.parse(JSON.stringify(chartFigures)) }),
    playRate,
    clock,
    csv: traceCsv,
    summaryJson,
  });
}

async function main() {
  window.addEventListener('error', (e) => api.errors.push(String(e.message)));
  window.addEventListener('unhandledrejection', (e) => api.errors.push(String(e.reason)));
  const text = (name) => fetch(new URL(`../pkg/${name}`, import.meta.url)).then((r) => {
    if (!r.ok) throw new Error(`web/pkg/${name}: ${r.status} (run web/build.sh)`);
    return r.text();
  });
  [state.wasm, state.specs, state.paper] = await Promise.all([init(), text('specs.json').then(JSON.parse), text('paper-circle.toml')]);
  Playground.fields().forEach((f, i) => { state.fields[f] = i; });
  state.width = Object.keys(state.fields).length;
  setupWorld($('world'));
  setupCharts({ errors: $('errors'), signals: $('signals') });
  buildControls();
  wireDrag($('world'));
  wire();
  keepHash();
  setRate(Number($('rate').value));
  hooks();
  await loadHash(location.hash);
  drawCost(); // its axis and title before any tuning
  requestAnimationFrame(frame);
  api.ready = true;
}
main();
