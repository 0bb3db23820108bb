// The time plots under the world view: the tracking error and the commands, with time and value
// ticks, units and a legend. Like the trails, each frame draws only the new samples; the whole
// plot is redrawn only when a value leaves the current range (which then grows by a margin).
import { state, traceOf } from './state.js';
import { ticks, niceStep, tickLabel } from './axes.js';

/** The plotted trace columns (the CLI's trace.csv names) with their labels and colours. */
const CHARTS = {
  errors: {
    title: 'tracking error',
    series: [['xe_tracking', 'x_e (m)', '#2471a3'], ['ye_tracking', 'y_e (m)', '#c0392b'], ['thetae_tracking', 'theta_e (rad)', '#27ae60']],
  },
  signals: {
    title: 'commands',
    series: [['v_c', 'v_c (m/s)', '#8e44ad'], ['w_c', 'w_c (rad/s)', '#e67e22']],
  },
};
/** The margins at text scale 1 (canvas pixels). */
const PAD = { left: 46, right: 10, top: 22, bottom: 30 };

/** How much larger than its canvas pixels a chart's text is drawn: a canvas shown narrower than
 * its 640 pixels (a phone's column) keeps its text at 11 CSS pixels instead of shrinking to 6. */
function textScale(el) {
  const shown = el.getBoundingClientRect().width;
  return shown > 0 ? Math.max(1, el.width / shown) : 1;
}

const charts = {};

/** What each chart last drew: title, legend, ticks, series (the tests read it). */
export const chartFigures = {};

export function setupCharts(elements) {
  for (const [id, el] of Object.entries(elements)) {
    const c = { el, spec: CHARTS[id], ctx: el.getContext('2d'), layer: new OffscreenCanvas(el.width, el.height), epoch: -1, rows: 0, lo: 0, hi: 0, k: 1, scale: 1 };
    charts[id] = c;
    // The text scale follows the canvas's shown size, read when it changes (not every frame).
    new ResizeObserver(() => { c.scale = textScale(el); }).observe(el);
  }
}

/** Whether the legend goes on a second row, where it does not fit beside the title (large
 * text): measured once per text scale, not every frame. */
function legendOnTwoRows(c, W, pad) {
  const k = c.k;
  if (c.rowsFor?.k !== k) {
    const g = c.layer.getContext('2d');
    g.font = `bold ${12 * k}px sans-serif`;
    const title = g.measureText(c.spec.title).width;
    g.font = `${12 * k}px sans-serif`;
    const legend = c.spec.series.reduce((w, [, label]) => w + g.measureText(label).width + 34 * k, 0);
    c.rowsFor = { k, two: pad.left + title + 40 * k + legend > W - pad.right };
  }
  return c.rowsFor.two;
}

function frameOf(c) {
  const W = c.el.width, H = c.el.height, horizon = state.file.simulation.horizon, k = c.k;
  const pad = { left: PAD.left * k, right: PAD.right * k, top: PAD.top * k, bottom: PAD.bottom * k };
  const twoRows = legendOnTwoRows(c, W, pad);
  if (twoRows) pad.top += 16 * k;
  return {
    X: (t) => pad.left + (W - pad.left - pad.right) * t / horizon,
    Y: (v) => H - pad.bottom - (H - pad.top - pad.bottom) * (v - c.lo) / (c.hi - c.lo),
    W, H, horizon, k, pad, twoRows,
  };
}

/** The largest magnitude a chart scales to: beyond it (a run that blew up, 4e296 m) a value is
 * off the scale, drawn clipped at the edge, and the chart says so. */
const SCALE_LIMIT = 1e6;

/** The range of the rows' values within the scale limit, and whether any lay beyond it. */
function range(t, cols, from, to) {
  const N = state.width;
  let lo = Infinity, hi = -Infinity, beyond = false;
  for (let r = from; r < to; r++) {
    for (const ix of cols) {
      const v = t[r * N + ix];
      if (!Number.isFinite(v) || Math.abs(v) > SCALE_LIMIT) { beyond ||= Math.abs(v) > SCALE_LIMIT; continue; }
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  }
  return [lo, hi, beyond];
}

function drawAxes(c, spec, f) {
  const g = c.layer.getContext('2d');
  g.clearRect(0, 0, f.W, f.H);
  g.fillStyle = '#fff'; g.fillRect(0, 0, f.W, f.H);
  const { k, pad } = f;
  g.font = `${11 * k}px sans-serif`; g.lineWidth = 1;
  const ys = ticks(c.lo, c.hi, 5), ystep = niceStep(c.hi - c.lo, 5);
  const xs = ticks(0, f.horizon, 8), xstep = niceStep(f.horizon, 8);
  g.strokeStyle = '#eee'; g.fillStyle = '#555';
  for (const v of ys) { const y = f.Y(v); g.beginPath(); g.moveTo(pad.left, y); g.lineTo(f.W - pad.right, y); g.stroke(); g.fillText(tickLabel(v, ystep), 2 * k, y + 4 * k); }
  for (const t of xs) { const x = f.X(t); g.beginPath(); g.moveTo(x, pad.top); g.lineTo(x, f.H - pad.bottom); g.stroke(); g.fillText(tickLabel(t, xstep), x - 6 * k, f.H - pad.bottom + 13 * k); }
  g.strokeStyle = '#999'; g.beginPath(); g.moveTo(pad.left, pad.top); g.lineTo(pad.left, f.H - pad.bottom); g.lineTo(f.W - pad.right, f.H - pad.bottom); g.stroke();
  g.fillStyle = '#333'; g.fillText('t (s)', f.W - pad.right - 24 * k, f.H - 4 * k);
  g.font = `bold ${12 * k}px sans-serif`; g.fillText(spec.title, pad.left, 14 * k);
  g.font = `${12 * k}px sans-serif`;
  let lx = f.twoRows ? pad.left : pad.left + g.measureText(spec.title).width + 40 * k;
  const ly = f.twoRows ? 30 * k : 14 * k;
  for (const [, label, color] of spec.series) { g.fillStyle = color; g.fillRect(lx, ly - 9 * k, 12 * k, 10 * k); g.fillStyle = '#333'; g.fillText(label, lx + 16 * k, ly); lx += g.measureText(label).width + 34 * k; }
  return { xTicks: xs.map((t) => tickLabel(t, xstep)), yTicks: ys.map((v) => tickLabel(v, ystep)), textPx: 11 * k, legendEnd: lx - 34 * k };
}

// Rows [from, to) of each series; a long stretch is drawn every `stride` rows (a few per pixel).
function drawSeries(c, spec, t, from, to, f) {
  const g = c.layer.getContext('2d'), N = state.width, F = state.fields;
  const stride = Math.max(1, Math.floor((to - from) / (4 * f.W)));
  const { pad } = f;
  g.save(); g.beginPath(); g.rect(pad.left, pad.top - 2, f.W - pad.left - pad.right, f.H - pad.top - pad.bottom + 4); g.clip();
  g.lineWidth = 1.5;
  for (const [col, , color] of spec.series) {
    const ix = F[col];
    g.strokeStyle = color; g.beginPath();
    const start = Math.max(0, from - 1);
    for (let r = start; r < to; r = r + 1 >= to ? to : Math.min(r + stride, to - 1)) {
      const x = f.X(t[r * N + F.t]), y = f.Y(t[r * N + ix]);
      r === start ? g.moveTo(x, y) : g.lineTo(x, y);
    }
    g.stroke();
  }
  g.restore();
}

function drawChart(id) {
  const c = charts[id], spec = CHARTS[id];
  const t = traceOf(state.run), N = state.width, rows = t.length / N;
  const cols = spec.series.map(([col]) => state.fields[col]);
  const k = c.scale;
  const fresh = c.epoch !== state.epoch || c.k !== k;
  c.k = k;
  const [lo, hi, beyond] = range(t, cols, fresh ? 0 : Math.max(0, c.rows - 1), rows);
  if (fresh) c.beyond = false;
  if (beyond && !c.beyond) { c.beyond = true; c.epoch = -1; }
  if (c.epoch !== state.epoch || lo < c.lo || hi > c.hi) {
    const [alo, ahi] = fresh ? [lo, hi] : [Math.min(lo, c.lo), Math.max(hi, c.hi)];
    const base = Number.isFinite(alo) ? [alo, ahi] : [-1, 1];
    const span = Math.max(base[1] - base[0], 1e-6);
    c.lo = base[0] - 0.15 * span; c.hi = base[1] + 0.15 * span;
    c.epoch = state.epoch;
    const f = frameOf(c);
    const axes = drawAxes(c, spec, f);
    drawSeries(c, spec, t, 0, rows, f);
    const offScale = c.beyond ? `values beyond ±${SCALE_LIMIT.toExponential(0)} are off the scale` : '';
    if (offScale) {
      const g = c.layer.getContext('2d');
      g.fillStyle = '#7a1b00'; g.font = `${11 * f.k}px sans-serif`;
      g.fillText(offScale, f.pad.left + 6 * f.k, f.pad.top + 12 * f.k);
    }
    chartFigures[id] = { title: spec.title, legend: spec.series.map(([, label]) => label), series: spec.series.map(([col]) => col), ...axes, offScale };
  } else if (rows > c.rows) {
    drawSeries(c, spec, t, c.rows, rows, frameOf(c));
  }
  c.rows = rows;
  c.ctx.drawImage(c.layer, 0, 0);
}

/** Draws both charts, with the convergence time marked once the run is over. */
export function drawCharts() {
  for (const id of Object.keys(charts)) {
    const c = charts[id];
    if (!state.run || !state.file) { c.ctx.clearRect(0, 0, c.el.width, c.el.height); continue; }
    drawChart(id);
  }
  const conv = state.run && state.run.finished() ? state.run.convergence_time() : null;
  if (conv != null) {
    const c = charts.errors, f = frameOf(c);
    c.ctx.strokeStyle = '#27ae60'; c.ctx.setLineDash([3, 3]);
    c.ctx.beginPath(); c.ctx.moveTo(f.X(conv), f.pad.top); c.ctx.lineTo(f.X(conv), f.H - f.pad.bottom); c.ctx.stroke(); c.ctx.setLineDash([]);
    c.ctx.fillStyle = '#27ae60'; c.ctx.font = `${11 * f.k}px sans-serif`; c.ctx.fillText(`converged at ${conv.toFixed(2)} s`, f.X(conv) + 4 * f.k, f.pad.top + 12 * f.k);
    chartFigures.errors.mark = `converged at ${conv.toFixed(2)} s`;
  } else if (chartFigures.errors) {
    delete chartFigures.errors.mark;
  }
}
