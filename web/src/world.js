// The world view: the plane in metres with ticks and a scale bar, the reference path drawn
// before the run, the trails drawn incrementally (each frame adds only the new samples, so a
// 1,000 s run costs the same per frame as a 10 s one), the robots, the line of sight, the
// predicted interception point and a legend.
import { state, sampleOf, traceOf, clock } from './state.js';
import { ticks, niceStep, tickLabel, PALETTE } from './axes.js';

const ROBOT = '#2471a3';
const TARGET = '#c0392b';
const INTERCEPT = '#27ae60';
const HANDLE = 0.8; // length of the heading handle (m)

let canvas, ctx, back, trail;
const drawn = { epoch: -1, view: '', main: 0, ghosts: [] };
// While an export draws: the on-screen hint is left out of the file.
let exporting = false;
// How much larger than its canvas pixels the text is drawn: a canvas shown narrower than its
// 640 pixels (a phone's column) keeps its text at the size it has on a laptop.
let k = 1;

/** What the last frame drew, for the tests and for anyone reading the page's figures. */
export const figure = { legend: [], xTicks: [], yTicks: [], scale: '', hint: '', intercept: false, labels: [] };

export function setupWorld(el) {
  canvas = el;
  ctx = canvas.getContext('2d');
  back = new OffscreenCanvas(canvas.width, canvas.height);
  trail = new OffscreenCanvas(canvas.width, canvas.height);
  new ResizeObserver(() => {
    const shown = el.getBoundingClientRect().width;
    k = shown > 0 ? Math.max(1, el.width / shown) : 1;
  }).observe(el);
}

/** World (m) to canvas pixels. */
export function toPx(x, y) {
  const v = state.view;
  return [canvas.width / 2 + (x - v.cx) * v.scale, canvas.height / 2 - (y - v.cy) * v.scale];
}

/** Canvas pixels to world (m). */
export function toWorld(px, py) {
  const v = state.view;
  return [v.cx + (px - canvas.width / 2) / v.scale, v.cy - (py - canvas.height / 2) / v.scale];
}

// The reference's path over the horizon, sampled once per set of runs (fit and backdrop share it).
let sampled = { epoch: -1, xy: null };
function referencePath() {
  if (sampled.epoch !== state.epoch) sampled = { epoch: state.epoch, xy: state.run.reference_path(2000) };
  return sampled.xy;
}

/** Frames the reference's whole path and the robot's start, with a metre of margin. */
function fit() {
  const path = referencePath();
  const p0 = state.file.robot.initial_pose;
  let [x0, x1, y0, y1] = [p0[0], p0[0], p0[1], p0[1]];
  for (let i = 0; i + 1 < path.length; i += 2) {
    x0 = Math.min(x0, path[i]); x1 = Math.max(x1, path[i]);
    y0 = Math.min(y0, path[i + 1]); y1 = Math.max(y1, path[i + 1]);
  }
  const v = state.view;
  v.cx = (x0 + x1) / 2; v.cy = (y0 + y1) / 2;
  v.scale = Math.min(canvas.width / (x1 - x0 + 2), canvas.height / (y1 - y0 + 2), 80);
  v.fitted = true;
}

function drawBack() {
  const g = back.getContext('2d');
  const W = canvas.width, H = canvas.height;
  g.fillStyle = '#fbfbfb'; g.fillRect(0, 0, W, H);
  const [wx0, wy1] = toWorld(0, 0), [wx1, wy0] = toWorld(W, H);
  const step = niceStep(wx1 - wx0, 8);
  const xs = ticks(wx0, wx1, 8), ys = ticks(wy0, wy1, 8);
  g.strokeStyle = '#e6e6e6'; g.lineWidth = 1;
  for (const x of xs) { const [px] = toPx(x, 0); g.beginPath(); g.moveTo(px, 0); g.lineTo(px, H); g.stroke(); }
  for (const y of ys) { const [, py] = toPx(0, y); g.beginPath(); g.moveTo(0, py); g.lineTo(W, py); g.stroke(); }
  g.fillStyle = '#666'; g.font = `${11 * k}px sans-serif`;
  // Each label's box (left, baseline, width), for the tests: none may cover another.
  figure.labels = [];
  const label = (text, x, y) => { g.fillText(text, x, y); figure.labels.push({ text, x, y, w: g.measureText(text).width, h: 11 * k }); };
  const yLabel = [3 * k + Math.max(0, ...ys.map((y) => g.measureText(tickLabel(y, step)).width)) + 6 * k, 12 * k];
  for (const x of xs) { const [px] = toPx(x, 0); label(tickLabel(x, step), px + 2 * k, H - 4 * k); }
  for (const y of ys) { const [, py] = toPx(0, y); label(tickLabel(y, step), 3 * k, py - 2 * k); }
  // The axes' names beside the tick labels' columns, not over a label.
  label('x (m)', W - 36 * k, H - 16 * k); label('y (m)', ...yLabel);
  figure.xTicks = xs.map((x) => tickLabel(x, step));
  figure.yTicks = ys.map((y) => tickLabel(y, step));
  // A scale bar of one round length.
  const len = niceStep(wx1 - wx0, 5);
  const [bx, by] = [W - 20 - len * state.view.scale, H - 30 * k];
  g.strokeStyle = '#333'; g.lineWidth = 2;
  g.beginPath(); g.moveTo(bx, by); g.lineTo(W - 20, by); g.stroke();
  figure.scale = `${tickLabel(len, len)} m`;
  g.fillStyle = '#333'; g.fillText(figure.scale, bx, by - 4 * k);
  // The reference's path over the whole horizon, before any step.
  const path = referencePath();
  g.strokeStyle = TARGET + '55'; g.lineWidth = 1.5; g.setLineDash([6, 4]);
  g.beginPath();
  for (let i = 0; i + 1 < path.length; i += 2) { const [px, py] = toPx(path[i], path[i + 1]); i ? g.lineTo(px, py) : g.moveTo(px, py); }
  g.stroke(); g.setLineDash([]);
}

// Draws rows [from, to) of a trace's (ix, iy) columns as one polyline onto the trail layer.
function extend(g, t, from, to, ix, iy, color, width, dash) {
  const N = state.width;
  if (to - from < 2 && from === 0) return;
  g.strokeStyle = color; g.lineWidth = width; g.setLineDash(dash);
  g.beginPath();
  const start = Math.max(0, from - 1);
  for (let r = start; r < to; r++) {
    const [px, py] = toPx(t[r * N + ix], t[r * N + iy]);
    r === start ? g.moveTo(px, py) : g.lineTo(px, py);
  }
  g.stroke(); g.setLineDash([]);
}

function drawTrails() {
  const g = trail.getContext('2d');
  const F = state.fields, N = state.width;
  const key = `${state.view.cx},${state.view.cy},${state.view.scale},${k}`;
  if (drawn.epoch !== state.epoch || drawn.view !== key) {
    g.clearRect(0, 0, trail.width, trail.height);
    drawn.epoch = state.epoch; drawn.view = key; drawn.main = 0; drawn.ghosts = state.ghosts.map(() => 0);
    drawBack();
  }
  const t = traceOf(state.run), rows = t.length / N;
  if (rows > drawn.main) {
    extend(g, t, drawn.main, rows, F.x_d, F.y_d, TARGET + 'aa', 2, []);
    extend(g, t, drawn.main, rows, F.x, F.y, ROBOT, 2, []);
    drawn.main = rows;
  }
  state.ghosts.forEach((gh, k) => {
    const gt = traceOf(gh.pg), grows = gt.length / N;
    if (grows > drawn.ghosts[k]) {
      extend(g, gt, drawn.ghosts[k], grows, F.x, F.y, PALETTE[k % PALETTE.length] + 'aa', 1.5, [4, 3]);
      drawn.ghosts[k] = grows;
    }
  });
}

function robot(x, y, th, color, alpha = 1) {
  const [px, py] = toPx(x, y);
  const s = state.view.scale, r = state.file.robot;
  const L = Math.max(r.half_track * s, 6), R = Math.max(r.wheel_radius * s * 2, 4);
  ctx.save(); ctx.globalAlpha = alpha; ctx.translate(px, py); ctx.rotate(-th);
  ctx.fillStyle = color; ctx.fillRect(-L, -L * 0.8, 2 * L, 1.6 * L);
  ctx.fillStyle = '#222'; ctx.fillRect(-R, -L * 0.8 - 3, 2 * R, 3); ctx.fillRect(-R, L * 0.8, 2 * R, 3);
  ctx.strokeStyle = '#000'; ctx.lineWidth = 2; ctx.beginPath(); ctx.moveTo(0, 0); ctx.lineTo(L * 1.9, 0); ctx.stroke();
  ctx.restore();
}

/** Where the heading handle of the start pose is (m). */
export function handleOf(p0) {
  return [p0[0] + HANDLE * Math.cos(p0[2]), p0[1] + HANDLE * Math.sin(p0[2])];
}

/** Where a legend of `w` x `h` pixels covers the least of the reference's path: the top-left
 * corner, beside the y axis's labels, unless another corner holds fewer of the path's points. */
// The corner chosen for the view, the path and the legend's size it was chosen for: it changes
// only with them, not every frame.
let corner = { key: '', at: [0, 0] };

function legendCorner(w, h) {
  const key = `${drawn.view}|${state.epoch}|${canvas.width}|${w}|${h}`;
  if (corner.key !== key) corner = { key, at: leastCovered(w, h) };
  return corner.at;
}

function leastCovered(w, h) {
  const path = referencePath();
  const m = 36 * k, W = canvas.width, H = canvas.height;
  const corners = [[m, 18 * k], [W - w - 10 * k, 18 * k], [m, H - h - 40 * k], [W - w - 10 * k, H - h - 40 * k]];
  const covered = ([x0, y0]) => {
    let n = 0;
    for (let i = 0; i + 1 < path.length; i += 2) {
      const [px, py] = toPx(path[i], path[i + 1]);
      if (px >= x0 && px <= x0 + w && py >= y0 && py <= y0 + h) n++;
    }
    return n;
  };
  let best = corners[0], least = covered(best);
  for (const c of corners.slice(1)) {
    const n = covered(c);
    if (n < least) { best = c; least = n; }
  }
  return best;
}

function legend(entries) {
  ctx.font = `${12 * k}px sans-serif`;
  const w = Math.max(...entries.map(([label]) => ctx.measureText(label).width)) + 34 * k;
  const h = (entries.length * 16 + 6) * k;
  const [left, top] = legendCorner(w, h);
  figure.legendBox = [left, top, left + w, top + h];
  ctx.fillStyle = '#ffffffdd'; ctx.fillRect(left, top, w, h);
  entries.forEach(([label, color, kind], i) => {
    const y = top + (12 + i * 16) * k;
    ctx.strokeStyle = color; ctx.fillStyle = color; ctx.lineWidth = 2;
    const x = left;
    if (kind === 'ring') { ctx.beginPath(); ctx.arc(x + 14 * k, y - 4 * k, 5 * k, 0, 2 * Math.PI); ctx.stroke(); }
    else if (kind === 'dash') { ctx.setLineDash([4, 3]); ctx.beginPath(); ctx.moveTo(x + 6 * k, y - 4 * k); ctx.lineTo(x + 22 * k, y - 4 * k); ctx.stroke(); ctx.setLineDash([]); }
    else ctx.fillRect(x + 7 * k, y - 9 * k, 14 * k, 10 * k);
    ctx.fillStyle = '#222'; ctx.fillText(label, x + 26 * k, y);
  });
  figure.textPx = 12 * k;
  figure.legend = entries.map(([label]) => label);
}

function hint(text) {
  figure.hint = text;
  if (!text || exporting) return;
  ctx.font = `${13 * k}px sans-serif`;
  const w = ctx.measureText(text).width + 16 * k;
  const x = (canvas.width - w) / 2, y = canvas.height - 96 * k;
  ctx.fillStyle = '#222c'; ctx.fillRect(x, y, w, 24 * k);
  ctx.fillStyle = '#fff'; ctx.fillText(text, x + 8 * k, y + 16 * k);
}

function symbolOf(name) {
  return state.specs.strategies.find((s) => s.name === name)?.symbol ?? name;
}

/** Draws the world as it stands. */
export function drawWorld() {
  if (!state.run || !state.file) {
    ctx.fillStyle = '#f4f4f4'; ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.fillStyle = '#a00'; ctx.font = '14px sans-serif';
    ctx.fillText('The scenario has an error: see the message above the view.', 20, canvas.height / 2);
    figure.legend = []; figure.hint = 'error';
    return;
  }
  if (!state.view.fitted) fit();
  drawTrails();
  ctx.drawImage(back, 0, 0, canvas.width, canvas.height);
  ctx.drawImage(trail, 0, 0, canvas.width, canvas.height);
  const F = state.fields, s = sampleOf(state.run);
  const started = Number.isFinite(s[F.x]);
  const p0 = state.file.robot.initial_pose;
  const [x, y, th] = started ? [s[F.x], s[F.y], s[F.theta]] : p0;
  const target = started ? [s[F.x_d], s[F.y_d], s[F.theta_r]] : state.run.target_pose(0);
  ctx.strokeStyle = '#999'; ctx.setLineDash([5, 4]); ctx.lineWidth = 1;
  ctx.beginPath(); ctx.moveTo(...toPx(x, y)); ctx.lineTo(...toPx(target[0], target[1])); ctx.stroke(); ctx.setLineDash([]);
  // Within the blend radius the heading is the target's own (theta_r): the prediction, ill-posed
  // with the robot on the target, no longer steers and is not drawn.
  const steering = Math.hypot(x - target[0], y - target[1]) > (state.file.heading.blend_radius ?? 0);
  figure.intercept = started && Number.isFinite(s[F.intercept_x]) && steering;
  if (figure.intercept) {
    const [ix, iy] = toPx(s[F.intercept_x], s[F.intercept_y]);
    ctx.strokeStyle = INTERCEPT; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(ix, iy, 7, 0, 2 * Math.PI); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(...toPx(x, y)); ctx.lineTo(ix, iy); ctx.stroke();
  }
  state.ghosts.forEach((g, k) => {
    const gs = sampleOf(g.pg);
    if (Number.isFinite(gs[F.x])) robot(gs[F.x], gs[F.y], gs[F.theta], PALETTE[k % PALETTE.length], 0.45);
  });
  robot(target[0], target[1], target[2], TARGET);
  robot(x, y, th, ROBOT);
  if (!started) {
    const [hx, hy] = toPx(...handleOf(p0));
    ctx.fillStyle = ROBOT; ctx.beginPath(); ctx.arc(hx, hy, 6, 0, 2 * Math.PI); ctx.fill();
  }
  legend([
    [`robot (${symbolOf(state.file.heading.strategy)})`, ROBOT, 'box'],
    ['target: the reference robot', TARGET, 'box'],
    ['reference path', TARGET + '88', 'dash'],
    ['predicted interception point', INTERCEPT, 'ring'],
    ['line of sight', '#999', 'dash'],
    ...state.ghosts.map((g, k) => [`ghost: ${symbolOf(g.strategy)}`, PALETTE[k % PALETTE.length], 'dash']),
  ]);
  const t = clock();
  if (state.run.finished()) hint(`Finished at t = ${t.toFixed(2)} s: Play replays from the start`);
  else if (!started && !state.playing) hint('Press Play (or Space) to start; drag the robot, its heading handle or the target');
  else hint('');
}

/**
 * The world as it stands, `ratio` times the canvas's pixels in each direction, without the
 * on-screen hint, as a PNG: drawn anew onto layers of that size under a scaling transform, so
 * that lines and text keep their proportions.
 */
export function worldPng(ratio) {
  const real = { canvas, ctx, back, trail, k }, was = { ...drawn };
  const [W, H] = [canvas.width, canvas.height];
  const layer = () => {
    const c = new OffscreenCanvas(W * ratio, H * ratio);
    c.getContext('2d').setTransform(ratio, 0, 0, ratio, 0, 0);
    return c;
  };
  const out = layer();
  try {
    ({ canvas, back, trail } = { canvas: { width: W, height: H }, back: layer(), trail: layer() });
    ctx = out.getContext('2d');
    drawn.epoch = -1;
    exporting = true;
    k = 1; // the file's text in proportion to its pixels, whatever the screen
    drawWorld();
  } finally {
    ({ canvas, ctx, back, trail, k } = real);
    Object.assign(drawn, was);
    exporting = false;
    drawWorld();
  }
  return out.convertToBlob({ type: 'image/png' });
}
