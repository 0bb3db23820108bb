// What the page writes for the user: the scenario (TOML), the trace as the CLI's trace.csv
// (same columns, same numbers), the summary as `waylay simulate --json` prints it, and each
// figure as a PNG.
import { Playground } from '../pkg/waylay_wasm.js';
import { state, traceOf } from './state.js';
import { worldPng } from './world.js';

/** Hands `blob` to the browser as a download named `name`. */
function download(blob, name) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

/** A number as Rust's `Display` writes an f64 (shortest round trip, never an exponent); NaN empty. */
export function rustNumber(v) {
  if (Number.isNaN(v)) return '';
  if (!Number.isFinite(v)) return v > 0 ? 'inf' : '-inf';
  if (Object.is(v, -0)) return '-0';
  const s = String(v);
  if (!/e/.test(s)) return s;
  const [mantissa, exp] = v.toExponential().split('e');
  const negative = mantissa.startsWith('-');
  const digits = mantissa.replace(/^-/, '').replace('.', '');
  const e = Number(exp);
  const body = e < 0 ? `0.${'0'.repeat(-e - 1)}${digits}` : digits + '0'.repeat(Math.max(0, e - digits.length + 1));
  return (negative ? '-' : '') + body;
}

/** The file stem of the scenario, for the downloads' names. */
function stem() {
  return state.name.replace(/\.toml$/i, '').replace(/[^\w.-]+/g, '_') || 'scenario';
}

/**
 * Calls `use(pg)` with a run at its horizon: the page's own when it is there, else a copy run to
 * the horizon (so the view is not disturbed), freed after.
 */
function withWholeRun(use) {
  if (state.run && state.run.finished()) return use(state.run);
  const pg = new Playground(state.toml, state.name);
  try {
    while (pg.step(20000)) { /* to the horizon */ }
    return use(pg);
  } finally {
    pg.free();
  }
}

/**
 * The trace as trace.csv (a header of the field names, one line per kept sample), in parts of at
 * most 10,000 lines: a long run's file is larger than the longest string a browser makes.
 */
export function traceCsvParts() {
  return withWholeRun((pg) => {
    const names = Object.keys(state.fields);
    const t = traceOf(pg), N = state.width, rows = t.length / N;
    const parts = [names.join(',') + '\n'];
    const row = new Array(N);
    for (let start = 0; start < rows; start += 10000) {
      const lines = [];
      for (let r = start; r < Math.min(rows, start + 10000); r++) {
        for (let i = 0; i < N; i++) row[i] = rustNumber(t[r * N + i]);
        lines.push(row.join(','));
      }
      parts.push(lines.join('\n') + '\n');
    }
    return parts;
  });
}

/** The whole trace.csv as one string (the tests' hook; a long run's is in parts). */
export function traceCsv() {
  return traceCsvParts().join('');
}

/** The whole run's summary, the JSON `waylay simulate --json` prints, on one line. */
export function summaryJson() {
  return withWholeRun((pg) => pg.summary_json());
}

export function saveToml() { download(new Blob([state.toml], { type: 'application/toml' }), state.name); }
export function saveCsv() { download(new Blob(traceCsvParts(), { type: 'text/csv' }), `${stem()}-trace.csv`); }
export function saveJson() {
  const text = JSON.stringify(JSON.parse(summaryJson()), null, 2);
  download(new Blob([text + '\n'], { type: 'application/json' }), `${stem()}-summary.json`);
}

/** Saves the canvas `id` as `<scenario>-<id>.png`; the world without its on-screen hint, at
 * `ratio` times its pixels (`-2x` in the name for 2). */
export function savePng(id, ratio = 1) {
  const name = `${stem()}-${id}${ratio === 1 ? '' : `-${ratio}x`}.png`;
  if (id === 'world') {
    worldPng(ratio).then((b) => download(b, name));
    return;
  }
  document.getElementById(id).toBlob((b) => b && download(b, name), 'image/png');
}
