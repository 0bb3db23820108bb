// The playground's one state object, and who is told when it changes. Every module reads it;
// only scenario.js replaces the scenario and its runs, only the frame loop advances them.

export const state = {
  wasm: null, // the module's exports (its memory, for the trace views)
  specs: null, // what the scenario file accepts (waylay-scenario's specs, from wasm)
  fields: {}, // trace field -> index in a sample (the CLI's trace.csv columns)
  width: 0, // fields per sample
  paper: '', // the paper's scenario text ("Paper defaults")
  toml: '', // the scenario text: the single source of truth
  name: 'paper-circle.toml', // the file name its messages and Save use
  file: null, // the scenario with its defaults filled in (JSON), null while the text is bad
  error: null, // the located message of the last failure, or null
  rejected: null, // the key a form edit tried and the scenario refused (`controller.g1`), or null
  run: null, // the Playground of the scenario as written
  ghosts: [], // [{ strategy, pg }] while comparing: the same scenario with the other headings
  comparing: false,
  playing: false,
  rate: 1, // simulated seconds per real second
  epoch: 0, // counts rebuilt runs: the drawings start their incremental layers again
  view: { cx: 0, cy: 0, scale: 35, fitted: false }, // world (m) to canvas (px)
  tune: { worker: null, history: [], toml: null, status: '', offer: null },
};

const listeners = new Map();

/** Calls `fn(state)` whenever `topic` ('scenario', 'frame', 'tune') is announced. */
export function on(topic, fn) {
  if (!listeners.has(topic)) listeners.set(topic, []);
  listeners.get(topic).push(fn);
}

/** Tells every listener of `topic` that the state changed. */
export function announce(topic) {
  for (const fn of listeners.get(topic) ?? []) fn(state);
}

/** The message of a wasm exception or any other error. */
export function messageOf(e) {
  return e?.message ?? String(e);
}

/** The latest sample of a run, as a view into wasm memory (no copy). */
export function sampleOf(pg) {
  return new Float64Array(state.wasm.memory.buffer, pg.state_ptr(), state.width);
}

/** The trace of a run so far, rows of `state.width` values, as a view into wasm memory. */
export function traceOf(pg) {
  return new Float64Array(state.wasm.memory.buffer, pg.trace_ptr(), pg.trace_len());
}

/** Seconds simulated so far (0 before the first step). */
export function clock() {
  if (!state.run) return 0;
  const t = sampleOf(state.run)[state.fields.t];
  return Number.isFinite(t) ? t : 0;
}
