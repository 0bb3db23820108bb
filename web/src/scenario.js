// The scenario and its runs: every change of the text goes through setScenario(), which builds
// the runs through wasm (the same reader and messages as the command line) or records the error.
// Nothing here throws: a bad scenario leaves state.file and state.run null and state.error set.
import { Playground, scenario_json, set_value } from '../pkg/waylay_wasm.js';
import { state, announce, messageOf } from './state.js';

function freeRuns() {
  state.run?.free();
  for (const g of state.ghosts) g.pg.free();
  state.run = null;
  state.ghosts = [];
}

// The same scenario with each of the other headings, for Compare.
function makeGhosts() {
  return state.specs.strategies
    .map((s) => s.name)
    .filter((name) => name !== state.file.heading.strategy)
    .map((strategy) => ({
      strategy,
      pg: new Playground(set_value(state.toml, 'heading.strategy', JSON.stringify(strategy)), state.name),
    }));
}

/**
 * Makes `text` the scenario. `refit` re-frames the world view (a new file, a new trajectory);
 * `light` builds the runs without filling in the defaults again (a drag in progress: the file's
 * other values have not changed).
 */
export function setScenario(text, { name = state.name, refit = false, light = false } = {}) {
  freeRuns();
  state.toml = text;
  state.name = name;
  state.playing = false;
  try {
    if (!light || !state.file) state.file = JSON.parse(scenario_json(text, name));
    state.run = new Playground(text, name);
    if (state.comparing) state.ghosts = makeGhosts();
    state.error = null;
    state.rejected = null;
  } catch (e) {
    freeRuns();
    state.file = null;
    state.playing = false;
    state.error = messageOf(e);
  }
  if (refit) state.view.fitted = false;
  state.epoch += 1;
  announce('scenario');
}

/** Applies `change(text)` (a wasm edit) to the scenario; an edit that fails is shown as the error. */
export function edit(change, options = {}) {
  let next;
  try {
    next = change(state.toml);
  } catch (e) {
    state.error = messageOf(e);
    announce('scenario');
    return;
  }
  setScenario(next, options);
}

// The first line of a scenario the form made into another: what it is now, and where it came from.
const EDITED = '# Edited in the playground from ';

/** `text`, which the form made into another scenario (its controller, heading, trajectory or
 * plant changed), named after what it is now, with a first comment that says so: the name and
 * the header comment it came with describe the one it came from. */
function retitled(text) {
  const f = JSON.parse(scenario_json(text, state.name));
  const name = `${f.reference.kind}-${f.controller.kind}-${f.heading.strategy}`.replace(/_/g, '-');
  const first = text.slice(0, text.indexOf('\n') + 1);
  const origin = first.startsWith(EDITED) ? first.slice(EDITED.length).split(':')[0] : state.name.replace(/\.toml$/i, '');
  const line = `${EDITED}${origin}: ${f.controller.kind} with ${f.heading.strategy} on a ${f.reference.kind}, `
    + `${f.plant.model} plant; the comments below are ${origin}'s.\n`;
  const named = set_value(text, 'name', JSON.stringify(name));
  return { text: line + (first.startsWith(EDITED) ? named.slice(named.indexOf('\n') + 1) : named), name: `${name}.toml` };
}

/** Applies `change(text)`, a wasm edit that makes the scenario another (the form's controller,
 * heading, trajectory or plant), and names it after what it is now ([`retitled`]). */
export function editKind(change, options = {}) {
  let next;
  try {
    next = retitled(change(state.toml));
  } catch (e) {
    state.error = messageOf(e);
    announce('scenario');
    return;
  }
  setScenario(next.text, { ...options, name: next.name });
}

/** Sets one key (`controller.g1`) to a TOML value (`13.2`, `"intercept"`). A value the scenario
 * refuses leaves the scenario and its run as they were: only that key is marked, with the
 * message, so that the student corrects it where it was typed. */
export function setKey(path, value, options) {
  let next;
  try {
    next = set_value(state.toml, path, value);
    scenario_json(next, state.name);
  } catch (e) {
    state.rejected = path;
    state.error = messageOf(e);
    announce('scenario');
    return;
  }
  state.rejected = null;
  setScenario(next, options);
}

/** Back to t = 0 with the same scenario (the runs are rebuilt, the view kept). */
export function restart() {
  setScenario(state.toml);
}

/** The paper's scenario, as the page first opens. */
export function paperDefaults() {
  state.comparing = false;
  setScenario(state.paper, { name: 'paper-circle.toml', refit: true });
}

/** A TurtleBot3 Burger on velocity servos with its committed gains (fetched when first asked). */
export async function burger() {
  state.burger ??= await fetch(new URL('../pkg/turtlebot3-burger.toml', import.meta.url)).then((r) => {
    if (!r.ok) throw new Error(`web/pkg/turtlebot3-burger.toml: ${r.status} (run web/build.sh)`);
    return r.text();
  });
  state.comparing = false;
  setScenario(state.burger, { name: 'turtlebot3-burger.toml', refit: true });
}

/** Turns Compare on (all runs from t = 0, playing) or off. */
export function toggleCompare() {
  if (!state.file) return;
  state.comparing = !state.comparing;
  setScenario(state.toml);
  state.playing = state.comparing;
  announce('frame'); // setScenario announced the new runs; only the play state is left
}

/** Whether the main run reached its horizon. */
export function finished() {
  return state.run ? state.run.finished() : false;
}

/** Plays, pauses, or after the horizon replays from t = 0. */
export function togglePlay() {
  if (!state.run) return;
  if (finished()) {
    setScenario(state.toml);
    state.playing = true;
  } else {
    state.playing = !state.playing;
  }
  announce('frame');
}

/** Advances the runs by `n` integration steps; a failing run stops the play and shows why. */
export function advance(n) {
  if (!state.run || n <= 0) return;
  try {
    state.run.step(n);
    for (const g of state.ghosts) g.pg.step(n);
  } catch (e) {
    state.error = messageOf(e);
    state.playing = false;
    announce('scenario');
  }
  if (finished() && state.ghosts.every((g) => g.pg.finished())) state.playing = false;
}
