// Runs a PSO tuning (wasm Tuner) off the main thread, one iteration per message turn, so that a
// cancel message is seen between iterations.
import init, { Tuner } from './pkg/waylay_wasm.js';

let cancelled = false;
self.onmessage = async (ev) => {
  const m = ev.data;
  if (m.type === 'cancel') { cancelled = true; return; }
  if (m.type !== 'start') return;
  await init();
  let t;
  try {
    t = new Tuner(m.toml);
  } catch (e) {
    self.postMessage({ type: 'error', message: e.message ?? String(e) });
    return;
  }
  const names = t.param_names();
  const report = () => self.postMessage({ type: 'progress', iteration: t.iteration(), max: t.max_iterations(), best: t.best_cost(), position: Array.from(t.best_position()), names });
  report();
  let going = true;
  while (going && !cancelled) {
    going = t.step(1);
    report();
    await new Promise((r) => setTimeout(r, 0));
  }
  if (cancelled) t.cancel();
  self.postMessage({ type: cancelled ? 'cancelled' : 'done', tuned: t.tuned_toml(m.toml), best: t.best_cost(), reason: t.stop_reason() ?? 'stopped', names, position: Array.from(t.best_position()) });
};
