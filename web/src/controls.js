// The form controls, built from the specs wasm exports (the page holds no list of controllers,
// gains, headings, trajectories or metrics of its own), kept equal to the scenario text, and
// disabled while the text is bad. Also the metrics table and the explanations.
import { set_controller, set_reference, set_value, get_value, remove_value } from '../pkg/waylay_wasm.js';
import { state, on } from './state.js';
import { edit, editKind, setKey } from './scenario.js';

const $ = (id) => document.getElementById(id);

function el(tag, props = {}, children = []) {
  const e = Object.assign(document.createElement(tag), props);
  for (const c of children) e.append(c);
  return e;
}

function fillSelect(id, options) {
  $(id).replaceChildren(...options.map(([value, label]) => el('option', { value, textContent: label })));
}

/** A number as TOML writes it (always with a fraction or an exponent, so it stays a float). */
export function tomlNumber(v) {
  const s = String(v);
  return /[.eE]/.test(s) || !Number.isFinite(v) ? s : `${s}.0`;
}

// The controller's numeric parameters that apply to the scenario as it stands (kappa only in the
// state-dependent mode, and so on): those the filled-in file spells out.
function gainSpecs() {
  const kind = state.file.controller.kind;
  return state.specs.controllers[kind].filter((k) => k.kind === 'number' && k.typical && state.file.controller[k.name] !== undefined);
}

// A trajectory's speed: its key in m/s or rad/s.
function speedKey(kind) {
  return (state.specs.references[kind] ?? []).find((k) => k.kind === 'number' && (k.unit === 'm/s' || k.unit === 'rad/s'));
}

function gainRow(spec) {
  const label = `${spec.name}${spec.unit ? ` (${spec.unit})` : ''}`;
  const [lo, hi] = spec.typical;
  const slider = el('input', { type: 'range', min: lo, max: hi, step: 'any' });
  const box = el('input', { type: 'number', step: 'any', className: 'exact' });
  slider.dataset.gain = spec.name; box.dataset.gainNum = spec.name;
  slider.setAttribute('aria-label', `${label}, slider from ${lo} to ${hi}`);
  box.setAttribute('aria-label', label);
  const commit = (ev) => {
    const v = Number(ev.target.value);
    if (ev.target.value !== '' && Number.isFinite(v)) setKey(`controller.${spec.name}`, tomlNumber(v));
  };
  slider.addEventListener('input', () => { box.value = readable(Number(slider.value)); });
  slider.addEventListener('change', commit);
  box.addEventListener('change', commit);
  return el('div', { className: 'gain', title: `${spec.doc}; accepted: ${spec.accepted}` }, [el('span', { textContent: label }), slider, box]);
}

/** The rows of `box` for `specs` of `owner` (a controller or heading kind), rebuilt only when
 * they change. */
function rows(box, owner, specs, row) {
  const key = `${owner}:${specs.map((s) => s.name).join(',')}`;
  if (box.dataset.key !== key) {
    box.dataset.key = key;
    box.replaceChildren(...specs.map(row));
  }
}

/** Marks `input` when the scenario refused the value typed for `path`: it stays where it was
 * typed, for the student to correct. Whether it was refused. */
function markRefused(input, path) {
  const refused = state.rejected === path;
  input.classList.toggle('rejected', refused);
  input.setAttribute('aria-invalid', String(refused));
  return refused;
}

function syncGains() {
  const box = $('gains');
  const specs = gainSpecs();
  rows(box, state.file.controller.kind, specs, gainRow);
  for (const { name } of specs) {
    const v = state.file.controller[name];
    const number = box.querySelector(`[data-gain-num="${name}"]`);
    if (markRefused(number, `controller.${name}`)) continue;
    // A tuned or typed gain past the slider's typical range widens it, so that the slider shows it.
    const slider = box.querySelector(`[data-gain="${name}"]`);
    const [lo, hi] = specs.find((sp) => sp.name === name).typical;
    slider.min = Math.min(lo, v); slider.max = Math.max(hi, v);
    slider.setAttribute('aria-label', `${slider.getAttribute('aria-label').split(', slider')[0]}, slider from ${slider.min} to ${slider.max}`);
    slider.value = v;
    // What the student typed stays as typed; a value the page wrote (a tune, a slider, a file)
    // shows six significant digits, and the box's tooltip and the file keep every digit.
    if (number.value === '' || Number(number.value) !== v) number.value = readable(v);
    number.title = `${name} = ${v} in the file`;
  }
}

/** `v` to six significant digits, without trailing zeros: what a gain box shows. */
function readable(v) {
  return String(Number(v.toPrecision(6)));
}

/** `text` with the heading `strategy`, without the keys only another strategy accepts (pure
 * pursuit's lookahead after switching to another), which the file would then refuse. */
function switchStrategy(text, strategy) {
  let next = set_value(text, 'heading.strategy', JSON.stringify(strategy));
  for (const s of state.specs.strategies.filter((s) => s.name !== strategy)) {
    for (const name of s.exclusive ?? []) {
      if (get_value(next, `heading.${name}`) !== undefined) next = remove_value(next, `heading.${name}`);
    }
  }
  return next;
}

// The current heading's numeric parameters (lookahead, navigation constant, blend radius, ...),
// as the scenario crate lists them for each strategy.
function headingSpecs() {
  const names = state.specs.strategies.find((s) => s.name === state.file.heading.strategy)?.params ?? [];
  return state.specs.heading.filter((k) => k.kind === 'number' && names.includes(k.name));
}

function headingRow(spec) {
  const label = `${spec.name.replace(/_/g, ' ')}${spec.unit ? ` (${spec.unit})` : ''}`;
  const box = el('input', { type: 'number', step: 'any', min: spec.min ?? '', max: spec.max ?? '', placeholder: spec.default === null ? 'none' : '' });
  box.dataset.heading = spec.name;
  box.setAttribute('aria-label', label);
  box.addEventListener('change', (ev) => {
    const v = Number(ev.target.value), path = `heading.${spec.name}`;
    if (ev.target.value === '') edit((t) => remove_value(t, path));
    else setKey(path, Number.isFinite(v) ? tomlNumber(v) : JSON.stringify(ev.target.value));
  });
  return el('label', { className: 'param', title: `${spec.doc}; accepted: ${spec.accepted}` }, [el('span', { textContent: `${label} ` }), box]);
}

function syncHeading() {
  const box = $('heading-params');
  const specs = headingSpecs();
  rows(box, state.file.heading.strategy, specs, headingRow);
  for (const { name } of specs) {
    const input = box.querySelector(`[data-heading="${name}"]`);
    if (!markRefused(input, `heading.${name}`) && document.activeElement !== input) input.value = state.file.heading[name] ?? '';
  }
}

function syncControls() {
  const broken = !state.file;
  for (const id of ['control', 'plant-set', 'compare-set']) $(id).disabled = broken;
  for (const id of ['play', 'step', 'reset', 'export-csv', 'export-json']) $(id).disabled = broken;
  if (broken) return;
  const f = state.file;
  $('controller').value = f.controller.kind;
  $('strategy').value = f.heading.strategy;
  $('strategy-doc').textContent = state.specs.strategies.find((s) => s.name === f.heading.strategy)?.doc ?? '';
  $('reference').value = f.reference.kind;
  $('plant').value = f.plant.model;
  $('torque').value = f.robot.torque_limit ?? '';
  const key = speedKey(f.reference.kind);
  $('refspeed').disabled = !key;
  // From 0 to twice the key's default (4 m/s on the paper's circle, a curve's 0.5 rad/s), or to
  // the value the file holds if that is more: a rate and a speed share no scale.
  const top = key ? Math.max(2 * Math.abs(key.default || 1), Math.abs(f.reference[key.name])) : 8;
  $('refspeed').max = top;
  $('refspeed').step = top / 80;
  $('refspeed').value = key ? f.reference[key.name] : 0;
  $('refspeed-out').value = key ? `${f.reference[key.name]} ${key.unit}` : 'n/a';
  $('refspeed').setAttribute('aria-valuetext', $('refspeed-out').value);
  syncGains();
  syncHeading();
}

/** The metrics table: one column for the run, named by its heading's symbol, one per ghost while
 * comparing (rebuilt only when the columns change, not at each drag move). */
function buildMetrics() {
  const own = state.file?.heading.strategy;
  const symbol = (name) => state.specs.strategies.find((s) => s.name === name)?.symbol ?? name;
  const columns = [own, ...state.ghosts.map((g) => g.strategy)].join(',');
  if ($('metrics').dataset.columns === columns && $('metrics').tBodies[0]) return;
  $('metrics').dataset.columns = columns;
  const head = el('tr', {}, [el('th', { textContent: 'metric (unit)' }), el('th', { textContent: own ? `this run (${symbol(own)})` : 'this run' })]);
  for (const g of state.ghosts) head.append(el('th', { textContent: symbol(g.strategy) }));
  const rows = state.specs.measures.map((m) => {
    const tr = el('tr', { title: m.doc }, [el('td', {}, [metricLabel(m), el('span', { className: 'unit', textContent: m.unit })])]);
    for (let k = 0; k <= state.ghosts.length; k++) tr.append(el('td', { className: 'num' }));
    return tr;
  });
  const caption = el('caption', { textContent: 'The run\'s metrics (point at or tap a row for its meaning)' });
  $('metrics').replaceChildren(caption, el('thead', {}, [head]), el('tbody', {}, rows));
}

/** Shows the meaning of the row pointed at or tapped below the table: a touch screen shows no
 * tooltip. */
function explainRow(e) {
  const row = e.target.closest?.('tbody tr');
  if (row && $('metric-doc').textContent !== row.title) $('metric-doc').textContent = row.title;
}

// A metric's short name: its sentence up to the colon ("ITSE (tracking)").
function metricLabel(m) {
  const i = m.doc.indexOf(':');
  return i > 0 ? m.doc.slice(0, i) : m.name.replace(/_/g, ' ');
}

/** A metric's value as the table shows it: a number; or, where there is none, why. A time to
 * converge that a finished run never reached reads "never"; an integral that overflowed
 * (infinite, or NaN in a run whose other figures overflowed) reads "diverged"; a figure the
 * plant does not have (a servo's torque) "n/a". */
function format(v, measure, done, blown) {
  if (Number.isFinite(v)) return Math.abs(v) >= 1e4 ? v.toExponential(3) : v.toPrecision(4);
  if (measure.name.startsWith('convergence')) return done ? 'never' : 'not yet';
  if (Math.abs(v) === Infinity || blown) return 'diverged';
  return done ? 'n/a' : 'not yet';
}

/** Whether a run's figures overflowed: an integral went infinite (the command line refuses
 * such a run: "the run failed: ... turned non-finite"). */
function overflowed(values) {
  return values.some((v) => Math.abs(v) === Infinity);
}

/** Writes the metric values into the table (every frame: no JSON, no rebuilt rows). */
export function updateMetrics() {
  const body = $('metrics').tBodies[0];
  if (!body || !state.run) return;
  const runs = [state.run, ...state.ghosts.map((g) => g.pg)];
  let diverged = false;
  runs.forEach((pg, k) => {
    const values = pg.metric_values();
    const blown = overflowed(values);
    diverged ||= k === 0 && blown;
    values.forEach((v, i) => {
      const cell = body.rows[i]?.cells[k + 1];
      const text = format(v, state.specs.measures[i], pg.finished(), blown);
      if (cell && cell.textContent !== text) cell.textContent = text;
    });
  });
  const note = diverged ? 'This run diverged: its error and energy integrals overflowed, and the robot left the plane. '
    + 'The command line refuses this scenario ("the run failed"); lower the gain or the value you raised.' : saturation();
  if ($('diverged').textContent !== note) { $('diverged').textContent = note; $('diverged').hidden = !note; }
}

// The finished run whose saturation was explained, and the explanation (its summary is read once).
const explained = { run: null, text: '' };

/** Why a finished run never settled on the target when its torque limit held the wheels most of
 * the time: the robot cannot turn and speed up as the controller asks. Empty otherwise. */
function saturation() {
  const pg = state.run;
  if (!pg.finished()) return '';
  if (explained.run === pg) return explained.text;
  const s = JSON.parse(pg.summary_json());
  const share = s.limited?.torque ?? 0;
  const limit = state.file?.robot?.torque_limit;
  explained.run = pg;
  explained.text = s.convergence_tracking_s === null && share >= 0.5 && Number.isFinite(limit)
    ? `The robot never settles on the target: the torque limit (${limit} N m) held the wheel torques on `
      + `${Math.round(100 * share)} % of the steps, so the robot cannot turn and speed up as the controller asks, `
      + `and it ends ${s.final_distance_m.toPrecision(3)} m from the target. Raise the limit, or tune the gains with it.`
    : '';
  return explained.text;
}

function buildExplanations() {
  $('about-headings').replaceChildren(...state.specs.strategies.flatMap((s) => [
    el('dt', { textContent: `${s.symbol} (${s.name.replace(/_/g, ' ')})` }), el('dd', { textContent: s.doc })]));
  $('about-metrics').replaceChildren(...state.specs.measures.flatMap((m) => [
    el('dt', { textContent: `${metricLabel(m)}${m.unit ? ` (${m.unit})` : ''}` }), el('dd', { textContent: m.doc.slice(m.doc.indexOf(':') + 1).trim() })]));
}

export function buildControls() {
  const s = state.specs;
  fillSelect('controller', Object.keys(s.controllers).map((k) => [k, k.replace(/_/g, ' ')]));
  fillSelect('strategy', s.strategies.map((h) => [h.name, `${h.symbol} (${h.name.replace(/_/g, ' ')})`]));
  // Trajectories that need points of their own (knots, waypoints) are edited in the TOML box.
  const drawable = Object.entries(s.references).filter(([, keys]) => keys.every((k) => k.default !== null));
  fillSelect('reference', drawable.map(([k]) => [k, k.replace(/_/g, '-')]));
  const model = s.plant.find((k) => k.name === 'model');
  const plants = { dynamic: 'dynamic (eq. 8, torques)', kinematic: 'ideal kinematic', servo: 'velocity servos (cmd_vel)' };
  fillSelect('plant', model.choices.map((c) => [c, plants[c] ?? c]));
  buildExplanations();
  $('controller').addEventListener('change', (e) => editKind((t) => set_controller(t, e.target.value)));
  $('strategy').addEventListener('change', (e) => editKind((t) => switchStrategy(t, e.target.value)));
  $('reference').addEventListener('change', (e) => editKind((t) => set_reference(t, e.target.value), { refit: true }));
  $('refspeed').addEventListener('input', (e) => {
    const key = state.file && speedKey(state.file.reference.kind);
    if (key) $('refspeed-out').value = `${Number(e.target.value)} ${key.unit}`;
  });
  $('refspeed').addEventListener('change', (e) => {
    const key = speedKey(state.file.reference.kind);
    if (key) setKey(`reference.${key.name}`, tomlNumber(Number(Number(e.target.value).toFixed(2))));
  });
  $('plant').addEventListener('change', (e) => editKind((t) => set_value(t, 'plant.model', JSON.stringify(e.target.value))));
  $('torque').addEventListener('change', (e) => {
    const v = Number(e.target.value);
    if (e.target.value === '') edit((t) => remove_value(t, 'robot.torque_limit'));
    else setKey('robot.torque_limit', Number.isFinite(v) ? tomlNumber(v) : JSON.stringify(e.target.value));
  });
  on('scenario', () => { syncControls(); buildMetrics(); updateMetrics(); });
  for (const type of ['mouseover', 'click']) $('metrics').addEventListener(type, explainRow);
  // Say so when the table is wider than its box (a phone with Compare's five columns).
  const cue = () => {
    const box = $('metrics-set'), wide = box.scrollWidth > box.clientWidth + 1;
    if ($('metrics-cue').hidden === wide) $('metrics-cue').hidden = !wide;
  };
  new ResizeObserver(cue).observe($('metrics'));
  new ResizeObserver(cue).observe($('metrics-set'));
}
