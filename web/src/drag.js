// Moving the starts on the world view: drag the robot, its heading handle or the target (the
// run is rebuilt at each move, so the drop is where the pointer is, and the view stays put), or,
// with the view focused, the arrow keys (0.1 m, 1 m with Shift) and [ ] (the heading, 5 degrees).
import { set_value, translate_reference } from '../pkg/waylay_wasm.js';
import { state, announce } from './state.js';
import { edit } from './scenario.js';
import { toWorld, handleOf } from './world.js';

const cm = (v) => Number(v.toFixed(2));

function setPose(x, y, theta, light) {
  const pose = `[${cm(x).toFixed(2)}, ${cm(y).toFixed(2)}, ${Number(theta.toFixed(4))}]`;
  edit((t) => set_value(t, 'robot.initial_pose', pose), { light });
  // A light rebuild keeps the filled-in file: the start is the one value that moved.
  if (light && state.file) state.file.robot.initial_pose = [cm(x), cm(y), Number(theta.toFixed(4))];
}

function moveTarget(x, y, light) {
  const t0 = state.run.target_pose(0);
  edit((t) => translate_reference(t, x - t0[0], y - t0[1]), { light });
}

function pick(wx, wy) {
  const p0 = state.file.robot.initial_pose;
  const reach = 12 / state.view.scale + 0.15;
  const near = (a) => Math.hypot(wx - a[0], wy - a[1]) < reach;
  if (near(handleOf(p0))) return 'heading';
  if (near(p0)) return 'robot';
  if (near(state.run.target_pose(0))) return 'target';
  return null;
}

function apply(mode, wx, wy, light) {
  const p0 = state.file.robot.initial_pose;
  if (mode === 'robot') setPose(wx, wy, p0[2], light);
  if (mode === 'heading') setPose(p0[0], p0[1], Math.atan2(wy - p0[1], wx - p0[0]), light);
  if (mode === 'target') moveTarget(wx, wy, light);
}

export function wireDrag(canvas) {
  let mode = null, pending = null, scheduled = false;
  // A finger that lands on nothing draggable scrolls the page (the canvas takes every touch
  // gesture itself, touch-action: none, so that drags of the robot are not taken for scrolls).
  let swipe = null;
  const at = (e) => {
    const r = canvas.getBoundingClientRect();
    return toWorld((e.clientX - r.left) * canvas.width / r.width, (e.clientY - r.top) * canvas.height / r.height);
  };
  canvas.addEventListener('pointerdown', (e) => {
    if (!state.file || !state.run) return;
    mode = pick(...at(e));
    if (!mode) {
      if (e.pointerType === 'touch') { swipe = { id: e.pointerId, y: e.clientY }; canvas.setPointerCapture(e.pointerId); }
      return;
    }
    state.playing = false;
    canvas.setPointerCapture(e.pointerId);
    canvas.classList.add('dragging');
    e.preventDefault();
  });
  canvas.addEventListener('pointermove', (e) => {
    if (swipe && e.pointerId === swipe.id) { window.scrollBy(0, swipe.y - e.clientY); swipe.y = e.clientY; return; }
    if (!mode || !state.file) return;
    pending = at(e);
    if (scheduled) return;
    scheduled = true;
    requestAnimationFrame(() => { scheduled = false; if (mode && pending && state.file) apply(mode, ...pending, true); });
  });
  const end = (e) => {
    if (swipe && e.pointerId === swipe.id) swipe = null;
    if (!mode) return;
    const m = mode;
    mode = null;
    canvas.classList.remove('dragging');
    if (state.file) apply(m, ...at(e), false);
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', () => { mode = null; swipe = null; canvas.classList.remove('dragging'); announce('scenario'); });
  canvas.addEventListener('keydown', (e) => {
    if (!state.file) return;
    const p0 = state.file.robot.initial_pose;
    const d = e.shiftKey ? 1 : 0.1;
    const moves = { ArrowLeft: [-d, 0, 0], ArrowRight: [d, 0, 0], ArrowUp: [0, d, 0], ArrowDown: [0, -d, 0], '[': [0, 0, Math.PI / 36], ']': [0, 0, -Math.PI / 36] };
    const m = moves[e.key];
    if (!m) return;
    e.preventDefault();
    const th = p0[2] + m[2];
    setPose(p0[0] + m[0], p0[1] + m[1], Math.atan2(Math.sin(th), Math.cos(th)), false);
  });
}
