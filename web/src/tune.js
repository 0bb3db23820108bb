// Tuning in a Web Worker (web/worker.js steps the wasm Tuner, a module of its own, one iteration
// per message turn); the page writes the gains it reports into the scenario.
// Done: the tuned gains are applied, and Revert brings back the ones from before. Cancel: the
// gains stay as they were, and "Apply best so far" offers the swarm's best. A failure is shown.
import { state, announce, messageOf } from './state.js';
import { setScenario } from './scenario.js';
import { set_params, Playground } from '../pkg/waylay_wasm.js';

const $ = (id) => document.getElementById(id);

function status(text) {
  state.tune.status = text;
  $('tune-status').textContent = text;
}

function offer(label, text) {
  state.tune.offer = text === null ? null : { label, text };
  $('tune-offer').hidden = text === null;
  $('tune-offer').textContent = label;
}

function finish() {
  state.tune.worker?.terminate();
  state.tune.worker = null;
  $('tune').disabled = !state.file;
  $('cancel').disabled = true;
  announce('tune');
}

/** The summary of `text`'s whole run, as `waylay simulate --json` prints it. */
function wholeSummary(text) {
  const pg = new Playground(text, state.name);
  try {
    while (pg.step(20000)) { /* to the horizon */ }
    return JSON.parse(pg.summary_json());
  } finally {
    pg.free();
  }
}

const figure = (v) => (Number.isFinite(v) ? v.toPrecision(3) : 'n/a');

/**
 * What the tuned gains changed besides the cost: the cost's own metric and the torque energy
 * before and after (a cost of the tracking error alone can buy it with far larger torques).
 */
function tradeOff(beforeText, afterText) {
  const [b, a] = [wholeSummary(beforeText), wholeSummary(afterText)];
  const cost = state.file?.tune?.cost;
  const parts = [];
  if (typeof cost === 'string' && Number.isFinite(b[cost]) && Number.isFinite(a[cost])) {
    parts.push(`${cost} ${figure(b[cost])} → ${figure(a[cost])}`);
  }
  const [e0, e1] = [b.torque_energy, a.torque_energy];
  if (Number.isFinite(e0) && Number.isFinite(e1) && e0 > 0 && cost !== 'torque_energy') {
    const ratio = e1 / e0;
    parts.push(`torque energy ${figure(e0)} → ${figure(e1)} (${ratio.toPrecision(2)}×)`);
    if (ratio >= 2 && typeof cost === 'string') {
      parts.push(`the cost does not weigh it: a weighted cost, cost = { ${cost} = 1.0, torque_energy = 1e-6 } in [tune], trades the two`);
    }
  }
  return parts.length ? `With the tuned gains: ${parts.join('; ')}.` : '';
}

function gainsText(m) {
  return m.names.map((n, i) => `${n} = ${m.position[i]}`).join(', ');
}

/** The tuned text: the scenario as it was when the tuning started, with the gains in `m`. */
function tunedText(m) {
  return set_params(state.tune.toml, m.names, Float64Array.from(m.position));
}

function onMessage(m) {
  if (m.type === 'done' || m.type === 'cancelled') {
    try {
      m = { ...m, tuned: tunedText(m) };
    } catch (e) {
      m = { type: 'error', message: messageOf(e) };
    }
  }
  if (m.type === 'progress') {
    // The optimizer may stop before its last iteration (its stall test): the polish that follows
    // is its own step, not iteration 118 of 400 frozen for seconds.
    const polishing = m.phase === 'polish';
    $('progress').max = m.max; $('progress').value = polishing ? m.max : m.iteration;
    state.tune.history.push(m.best);
    const where = polishing ? `after the optimizer's ${m.iteration} iterations (of at most ${m.max}), refining its best`
      : `${m.iteration}/${m.max}`;
    status(`${m.phase} ${where}, best J = ${m.best.toPrecision(6)}: ${gainsText(m)}`);
    announce('tune');
    return;
  }
  if (m.type === 'error') {
    status(`failed: ${m.message}`);
    state.error = m.message;
    announce('scenario');
  } else if (m.type === 'done') {
    const before = state.toml;
    try {
      $('tune-note').textContent = tradeOff(before, m.tuned);
    } catch (e) {
      $('tune-note').textContent = '';
    }
    setScenario(m.tuned);
    offer('Revert to the gains before tuning', before);
    status(`done (${m.reason}): best J = ${m.best.toPrecision(6)}, gains applied: ${gainsText(m)}`);
  } else if (m.type === 'cancelled') {
    offer('Apply best so far', m.tuned);
    status(`cancelled at iteration ${m.iteration}: best J = ${m.best.toPrecision(6)} (${gainsText(m)}); the gains are unchanged`);
  }
  state.tune.result = m.type;
  finish();
}

/** Starts a tuning of the scenario as it stands. */
export function startTune() {
  if (state.tune.worker || !state.file) return;
  const worker = new Worker(new URL('../worker.js', import.meta.url), { type: 'module' });
  state.tune.worker = worker;
  state.tune.history = [];
  state.tune.result = null;
  state.tune.toml = state.toml;
  offer('', null);
  $('tune-note').textContent = '';
  $('tune').disabled = true; $('cancel').disabled = false; $('progress').value = 0;
  status('starting: the first swarm is being evaluated');
  worker.onmessage = (ev) => onMessage(ev.data);
  worker.onerror = (ev) => onMessage({ type: 'error', message: `error: the tuning worker stopped: ${messageOf(ev.message ?? ev)}` });
  worker.onmessageerror = () => onMessage({ type: 'error', message: 'error: the tuning worker sent a message that could not be read' });
  worker.postMessage({ type: 'start', toml: state.toml, name: state.name });
  announce('tune');
}

export function cancelTune() {
  state.tune.worker?.postMessage({ type: 'cancel' });
}

/** Applies what the status offers (Revert, or the best so far). */
export function takeOffer() {
  const o = state.tune.offer;
  if (!o) return;
  offer('', null);
  $('tune-note').textContent = '';
  setScenario(o.text);
  status(`${o.label}: done`);
}

/** The best cost per iteration, on a log scale, with its axis labelled. */
export function drawCost() {
  const c = $('cost'), ctx = c.getContext('2d'), h = state.tune.history;
  ctx.clearRect(0, 0, c.width, c.height);
  ctx.fillStyle = '#333'; ctx.font = '11px sans-serif';
  ctx.fillText('best cost J per iteration (log scale)', 6, 12);
  const ok = h.filter((v) => Number.isFinite(v) && v > 0 && v < 1e5);
  if (ok.length < 1) {
    // #595959 on white is 7:1, above WCAG's AA for small text.
    ctx.fillStyle = '#595959';
    ctx.fillText(state.tune.worker ? 'waiting for the first iteration' : 'press Tune to search for better gains (the ones the scenario lists to tune)', 6, c.height / 2);
    return;
  }
  const lo = Math.log10(Math.min(...ok)), hi = Math.log10(Math.max(...ok));
  const span = Math.max(hi - lo, 1e-9);
  const X = (i) => 40 + (c.width - 48) * i / Math.max(1, h.length - 1);
  const Y = (v) => c.height - 14 - (c.height - 32) * (Math.log10(Math.min(Math.max(v, 10 ** lo), 1e5)) - lo) / span;
  ctx.fillText(Math.max(...ok).toPrecision(3), 2, 26); ctx.fillText(Math.min(...ok).toPrecision(3), 2, c.height - 14);
  ctx.fillText('iteration', c.width - 52, c.height - 2);
  ctx.strokeStyle = '#2471a3'; ctx.lineWidth = 1.5; ctx.beginPath();
  h.forEach((v, i) => (i ? ctx.lineTo(X(i), Y(v)) : ctx.moveTo(X(i), Y(v))));
  ctx.stroke();
}
