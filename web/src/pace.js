// How many integration steps a frame takes: what the play rate asks, but no more than fit in
// the frame's budget at the runs' measured cost per step. When the runs cannot keep up (Compare's
// five runs at 100× real time), the page keeps drawing smoothly and says the rate they reach,
// instead of taking ever longer frames that each owe more steps.

/** Milliseconds of a frame the runs may take (of 16.7 at 60 fps; the rest draws). */
export const FRAME_BUDGET_MS = 10;

// Steps a frame takes before the cost per step is known.
const FIRST_STEPS = 200;
// The shortest measured call that says something about the cost per step (the clock's grain
// is 0.1 ms in a page that is not cross-origin isolated).
const MEASURABLE_MS = 1;
// The span (ms) over which the reached rate is averaged, and how long a limited frame keeps it shown.
const SPAN_MS = 1000;

const pace = { msPerStep: 0, carry: 0, limitedAt: -Infinity, history: [], probe: FIRST_STEPS, pending: [0, 0] };

/** Forgets the carry and the rate history (a new scenario, a replay); the cost per step stays. */
export function resetPace() {
  pace.carry = 0;
  pace.history = [];
}

/** The steps to take now, for `wanted` more steps of the play rate (fractional; the fraction is
 * carried to the next frame unless the budget cut the frame short). */
export function stepsFor(wanted, now) {
  // Until the cost is known, each frame may take twice the steps of the last: a fast device
  // reaches the play rate within a few frames.
  const affordable = pace.msPerStep > 0 ? FRAME_BUDGET_MS / pace.msPerStep : pace.probe;
  const steps = pace.carry + wanted;
  if (steps <= affordable) {
    const n = Math.floor(steps);
    pace.carry = steps - n;
    return n;
  }
  pace.carry = 0;
  pace.limitedAt = now;
  return Math.max(1, Math.floor(affordable));
}

/** Records that `n` steps took `ms`, for the cost per step (a moving average over spans of at
 * least MEASURABLE_MS: calls too short to time are added up until they are not). */
export function spent(n, ms) {
  if (n <= 0) return;
  pace.probe = Math.max(pace.probe, 2 * n);
  const [steps, total] = [pace.pending[0] + n, pace.pending[1] + ms];
  if (total < MEASURABLE_MS) {
    pace.pending = [steps, total];
    return;
  }
  pace.pending = [0, 0];
  const perStep = total / steps;
  pace.msPerStep = pace.msPerStep > 0 ? 0.7 * pace.msPerStep + 0.3 * perStep : perStep;
}

/** Notes the simulated time `t` (s) at wall time `now` (ms), for the rate reached. */
export function played(t, now) {
  pace.history.push([now, t]);
  while (pace.history.length > 2 && now - pace.history[1][0] >= SPAN_MS) pace.history.shift();
}

/** The rate the runs reached over about the last second (× real time) if a frame in it was cut
 * short by the budget, otherwise null. */
export function reachedRate(now) {
  if (now - pace.limitedAt > SPAN_MS || pace.history.length < 2) return null;
  const [w0, t0] = pace.history[0];
  const [w1, t1] = pace.history[pace.history.length - 1];
  return w1 - w0 >= SPAN_MS / 2 ? (t1 - t0) / ((w1 - w0) / 1000) : null;
}
