// Runs a tuning (the wasm Tuner: the scenario's optimizer, then its polish) off the main thread,
// one iteration per message turn, so that a cancel message is seen between iterations.
// The tuner's own module (web/build.sh): the page's module does not carry the optimizer.
import init, { Tuner } from './pkg/waylay_tuner.js';

let cancelled = false;
const turn = () => new Promise((r) => setTimeout(r, 0));

self.onmessage = async (ev) => {
  const m = ev.data;
  if (m.type === 'cancel') { cancelled = true; return; }
  if (m.type !== 'start') return;
  let t;
  try {
    await init();
    t = new Tuner(m.toml, m.name);
  } catch (e) {
    self.postMessage({ type: 'error', message: e.message ?? String(e) });
    return;
  }
  const names = t.param_names();
  const state = () => ({ iteration: t.iteration(), max: t.max_iterations(), best: t.best_cost(), position: Array.from(t.best_position()), names, phase: t.phase() });
  const report = () => self.postMessage({ type: 'progress', ...state() });
  try {
    report();
    while (!cancelled && t.step(1)) {
      report();
      await turn();
    }
    if (cancelled) t.cancel();
    report();
    self.postMessage({ type: cancelled ? 'cancelled' : 'done', reason: t.stop_reason() ?? 'stopped', ...state() });
  } catch (e) {
    self.postMessage({ type: 'error', message: e.message ?? String(e) });
  }
};
