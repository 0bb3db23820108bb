// The playground's main behaviours in headless Chromium: controls from the specs, a run equal to
// the command line's, edits, dragging (live, where it is dropped, the view kept), the keyboard,
// Play and Compare after the end, Restart and Paper defaults.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { start, stop, open, root, artifacts, cli, summary, setToml, paperText } from './harness.mjs';
import { execFileSync } from 'node:child_process';

let page;
before(async () => { await start(); page = await open(); });
after(stop);

const toml = () => page.evaluate(() => window.__waylay.toml());
const pose = async () => (await toml()).match(/initial_pose = \[([-\d.e]+), ([-\d.e]+), ([-\d.e]+)\]/).slice(1).map(Number);

test('the page loads without console errors, with the paper scenario and the reference path drawn', async () => {
  assert.deepEqual(page.problems, []);
  assert.equal(await page.isHidden('#error'), true);
  assert.equal(await toml(), paperText());
  const fig = await page.evaluate(() => window.__waylay.figures().world);
  assert.match(fig.hint, /Press Play/);
  // Before any step, the reference path is on the canvas: a pixel of its colour on the circle.
  const onCircle = await page.evaluate(() => {
    const [x, y] = window.__waylay.px(0, 4); const c = document.getElementById('world');
    const r = c.getBoundingClientRect(); const k = c.width / r.width;
    const d = c.getContext('2d').getImageData(Math.round(x * k) - 3, Math.round(y * k) - 3, 7, 7).data;
    let reddish = 0; for (let i = 0; i < d.length; i += 4) if (d[i] > d[i + 2] + 20) reddish++;
    return reddish;
  });
  assert.ok(onCircle > 0, 'the reference circle is drawn before Play');
  // The browser got the module compressed (web/serve.sh's precompressed copy).
  const wasm = await page.evaluate(() => performance.getEntriesByType('resource').filter((e) => e.name.endsWith('.wasm')).map((e) => [e.encodedBodySize, e.decodedBodySize])[0]);
  assert.ok(wasm[0] < wasm[1] * 0.5, `${wasm}`);
  // The tuner's module waits for Tune.
  assert.ok(page.fetched.includes('/pkg/waylay_wasm_bg.wasm'), `${page.fetched}`);
  assert.ok(!page.fetched.some((p) => p.includes('waylay_tuner')), `${page.fetched}`);
});

test('the controls are built from the specs the scenario crate exports for the browser', async () => {
  const specs = JSON.parse(execFileSync('cargo', ['run', '-q', '-p', 'waylay-wasm', '--example', 'specs'], { cwd: root }).toString());
  const options = (id) => page.$$eval(`#${id} option`, (os) => os.map((o) => o.value));
  assert.deepEqual(await options('controller'), Object.keys(specs.controllers));
  assert.ok(!(await options('controller')).includes('mpc'), 'the browser build has no QP solver');
  assert.deepEqual(await options('strategy'), specs.strategies.map((s) => s.name));
  assert.ok((await options('reference')).includes('lemniscate'));
  const gains = await page.$$eval('[data-gain]', (es) => es.map((e) => [e.dataset.gain, Number(e.min), Number(e.max)]));
  const expected = specs.controllers.sliding_mode
    .filter((k) => k.kind === 'number' && k.typical && k.name !== 'kappa')
    .map((k) => [k.name, k.typical[0], k.typical[1]]);
  assert.deepEqual(gains, expected);
  // The explanations are the specs' own sentences.
  const about = await page.textContent('#about-headings');
  for (const s of specs.strategies) assert.ok(about.includes(s.doc), s.name);
  const metrics = await page.$$eval('#metrics tbody tr', (rs) => rs.map((r) => r.title));
  assert.deepEqual(metrics, specs.measures.map((m) => m.doc));
});

test('a run on the paper circle equals `waylay simulate --json` bit for bit, and the table shows it', async () => {
  const ours = await summary(page);
  assert.deepEqual(ours, JSON.parse(cli(['simulate', 'scenarios/paper-circle.toml', '--json'])));
  await page.waitForTimeout(100);
  const row = await page.$$eval('#metrics tbody tr', (rs) => rs[0].cells[1].textContent);
  assert.equal(row, ours.itse_tracking.toPrecision(4));
  const fig = await page.evaluate(() => window.__waylay.figures());
  assert.match(fig.errors.mark, /^converged at \d+\.\d\d s$/);
  assert.match(fig.world.hint, /Finished at t = 10\.00 s: Play replays/);
  assert.equal(await page.textContent('#play'), 'Replay');
  await page.screenshot({ path: join(artifacts, 'playground.png'), fullPage: true });
});

test('Play after the end replays from t = 0', async () => {
  await page.click('#play');
  await page.waitForFunction(() => { const s = window.__waylay.state; return s.playing && s.run && !s.run.finished(); });
  await page.waitForFunction(() => /^t = 0\.(0[1-9]|[1-9])/.test(document.getElementById('clock').textContent));
  assert.equal(await page.textContent('#play'), 'Pause');
  await page.click('#play');
  await page.waitForFunction(() => document.getElementById('play').textContent === 'Play');
  assert.equal(await page.evaluate(() => window.__waylay.state.playing), false);
});

test('Compare after a finished run restarts every run from t = 0 and plays them', async () => {
  await summary(page);
  await page.click('#compare');
  const state = await page.evaluate(() => ({ ghosts: window.__waylay.ghosts(), playing: window.__waylay.state.playing, t: document.getElementById('clock').textContent }));
  assert.equal(state.ghosts, 4);
  assert.equal(state.playing, true);
  await page.waitForFunction(() => window.__waylay.state.ghosts.every((g) => g.pg.trace_len() > 0));
  const legend = await page.evaluate(() => window.__waylay.figures().world.legend);
  assert.deepEqual(legend.filter((l) => l.startsWith('ghost')), ['ghost: theta_r', 'ghost: theta_TR', 'ghost: theta_PP', 'ghost: theta_PN']);
  const head = await page.$$eval('#metrics thead th', (ts) => ts.map((t) => t.textContent));
  // The run's own column names its heading, as the ghosts' do.
  assert.deepEqual(head, ['metric (unit)', 'this run (theta_TVR)', 'theta_r', 'theta_TR', 'theta_PP', 'theta_PN']);
  await page.click('#compare');
  assert.equal(await page.evaluate(() => window.__waylay.ghosts()), 0);
});

test('changing the strategy and a gain changes the run; gain boxes keep every digit', async () => {
  const before = await summary(page);
  await page.selectOption('#strategy', 'reference');
  const byStrategy = await summary(page);
  assert.notEqual(byStrategy.itse_tracking, before.itse_tracking);
  assert.equal(byStrategy.strategy, 'reference');
  assert.match(await page.textContent('#strategy-doc'), /theta_r \(eq\. 9\)/);
  await page.fill('[data-gain-num="g1"]', '40.123456789012');
  await page.dispatchEvent('[data-gain-num="g1"]', 'change');
  const byGain = await summary(page);
  assert.equal(byGain.gains.g1, 40.123456789012);
  assert.equal(await page.inputValue('[data-gain-num="g1"]'), '40.123456789012');
  assert.notEqual(byGain.itse_tracking, byStrategy.itse_tracking);
  await page.click('#paper');
  assert.equal(await toml(), paperText());
});

test('a gain box shows the file\'s gain rounded to six digits, and a gain of 0 as 0', async () => {
  await setToml(page, paperText().replace('g2 = 32.7398', 'g2 = 0.0').replace(/^g1 = .*$/m, 'g1 = 13.174123456789'), 'gains.toml');
  assert.equal(await page.inputValue('[data-gain-num="g2"]'), '0');
  assert.equal(await page.inputValue('[data-gain-num="g1"]'), '13.1741');
  assert.equal(await page.getAttribute('[data-gain-num="g1"]', 'title'), 'g1 = 13.174123456789 in the file');
  await page.click('#paper');
});

test('dragging the robot shows it under the pointer while dragging, drops it there, and keeps the view', async () => {
  await page.click('#paper');
  await page.evaluate(() => window.scrollTo(0, 0));
  const box = await page.locator('#world').boundingBox();
  const view = await page.evaluate(() => ({ ...window.__waylay.state.view }));
  const start = await page.evaluate(() => window.__waylay.startPx());
  await page.mouse.move(box.x + start[0], box.y + start[1]);
  await page.mouse.down();
  await page.mouse.move(box.x + start[0] - 40, box.y + start[1] + 30, { steps: 4 });
  await page.waitForTimeout(100);
  // Mid-drag, the start has already moved with the pointer.
  const mid = await page.evaluate(() => window.__waylay.startPx());
  assert.ok(Math.hypot(mid[0] - (start[0] - 40), mid[1] - (start[1] + 30)) < 3, `mid-drag ${mid} vs ${start}`);
  await page.mouse.move(box.x + start[0] - 80, box.y + start[1] + 60, { steps: 4 });
  await page.mouse.up();
  const end = await page.evaluate(() => window.__waylay.startPx());
  assert.ok(Math.hypot(end[0] - (start[0] - 80), end[1] - (start[1] + 60)) < 2, `dropped at ${end}, pointer at ${[start[0] - 80, start[1] + 60]}`);
  assert.deepEqual(await page.evaluate(() => ({ ...window.__waylay.state.view })), view);
  const [x, y] = await pose();
  assert.ok(x < 6 && y < 2);
  assert.deepEqual(page.problems, []);
});

test('dragging the target moves its whole path by the drag', async () => {
  await page.click('#paper');
  const box = await page.locator('#world').boundingBox();
  const at = await page.evaluate(() => window.__waylay.targetPx());
  const scale = await page.evaluate(() => { const c = document.getElementById('world'); return window.__waylay.state.view.scale * c.getBoundingClientRect().width / c.width; });
  await page.mouse.move(box.x + at[0], box.y + at[1]);
  await page.mouse.down();
  await page.mouse.move(box.x + at[0] + 2 * scale, box.y + at[1] - scale, { steps: 5 });
  await page.mouse.up();
  const center = (await toml()).match(/center = \[([-\d.]+), ([-\d.]+)\]/).slice(1).map(Number);
  assert.ok(Math.abs(center[0] - 2) < 0.05 && Math.abs(center[1] - 1) < 0.05, `center ${center}`);
});

test('the keyboard: the view takes focus, arrows move the start, [ ] turn it, Space plays and pauses', async () => {
  await page.click('#paper');
  await page.focus('#world');
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('Shift+ArrowUp');
  await page.keyboard.press('[');
  const [x, y, th] = await pose();
  assert.equal(x, 5.9); assert.equal(y, 3);
  assert.ok(Math.abs(th - (-Math.PI + Math.PI / 36)) < 1e-4, `theta ${th}`);
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.__waylay.state.playing), true);
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.__waylay.state.playing), false);
  // Load is reachable from the keyboard: Tab reaches it.
  await page.focus('#apply');
  await page.keyboard.press('Tab');
  assert.equal(await page.evaluate(() => document.activeElement.id), 'load-button');
});

test('Space plays and pauses after a button was clicked, and never presses that button again', async () => {
  await page.click('#paper');
  await page.click('#compare');
  await page.click('#play'); // pause: the focus stays on Play's button
  await page.click('#compare'); // compare off, then on again: the focus is on Compare
  await page.click('#compare');
  const ghosts = await page.evaluate(() => window.__waylay.ghosts());
  assert.equal(ghosts, 4);
  const playing = await page.evaluate(() => window.__waylay.state.playing);
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.__waylay.state.playing), !playing);
  assert.equal(await page.evaluate(() => window.__waylay.ghosts()), 4, 'Space switched comparing off');
  // After Step, Space plays (a second Step would leave it paused).
  await page.click('#step');
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.__waylay.state.playing), true);
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.__waylay.state.playing), false);
  // Typing a space in a text field types it.
  await page.focus('#toml');
  await page.keyboard.press('End');
  await page.keyboard.press('Space');
  assert.equal(await page.evaluate(() => window.__waylay.state.playing), false);
  await page.click('#compare');
  await page.click('#paper');
});

test('a refused gain is marked where it was typed; the form and the run stay, and a good value clears it', async () => {
  await page.click('#paper');
  const box = '[data-gain-num="g1"]';
  await page.fill(box, '-5');
  await page.press(box, 'Enter');
  const seen = await page.evaluate((sel) => ({
    invalid: document.querySelector(sel).getAttribute('aria-invalid'),
    value: document.querySelector(sel).value,
    disabled: [...document.querySelectorAll('#control input, #control select, #play, #step')].filter((e) => e.disabled).length,
    file: window.__waylay.state.file !== null,
    error: document.getElementById('error-text').textContent,
  }), box);
  assert.equal(seen.invalid, 'true');
  assert.equal(seen.value, '-5');
  assert.equal(seen.disabled, 0, 'a control was greyed out');
  assert.ok(seen.file, 'the scenario was dropped');
  assert.match(seen.error, /g1/);
  await page.fill(box, '12.5');
  await page.press(box, 'Enter');
  const after = await page.evaluate((sel) => ({
    invalid: document.querySelector(sel).getAttribute('aria-invalid'),
    g1: window.__waylay.state.file.controller.g1,
    error: window.__waylay.state.error,
  }), box);
  assert.deepEqual(after, { invalid: 'false', g1: 12.5, error: null });
  await page.click('#paper');
});

test('Fit view frames the path again after the target was dragged out of the view', async () => {
  await page.click('#paper');
  const fitted = await page.evaluate(() => ({ ...window.__waylay.state.view }));
  // The target's path moved 30 m away, as a drag that the view did not follow.
  await page.evaluate(() => window.__waylay.setToml(window.__waylay.state.toml.replace('[reference]', '[reference]\ncenter = [30.0, 0.0]'), 'moved.toml'));
  await page.evaluate(() => { Object.assign(window.__waylay.state.view, { cx: 0, cy: 0, scale: 80 }); });
  await page.click('#fit');
  await page.waitForFunction(() => window.__waylay.state.view.fitted);
  const view = await page.evaluate(() => ({ ...window.__waylay.state.view }));
  // The circle of radius 4 at x = 30 (26 to 34) and the start at x = 6: centred at x = 20.
  assert.ok(Math.abs(view.cx - 20) < 0.05, JSON.stringify(view));
  assert.ok(view.scale < fitted.scale, `${view.scale} >= ${fitted.scale}`);
  await page.click('#paper');
});

test('a blown-up run says it diverged, and a finished run that never converged says never', async () => {
  await page.click('#paper');
  // A plant 42 times lighter than the model its torques are computed for: its velocity loop,
  // K dt / 0.024 > 2, swings wider at every step until its energy, then its speed, overflow.
  const paper = await page.evaluate(() => window.__waylay.state.toml);
  const blown = paper.includes('[plant]\n')
    ? paper.replace('[plant]\n', '[plant]\nmass_scale = 0.024\n')
    : `${paper}\n[plant]\nmass_scale = 0.024\n`;
  await page.evaluate((t) => window.__waylay.setToml(t, 'blown.toml'), blown);
  await page.evaluate(() => window.__waylay.runToEnd());
  await page.waitForFunction(() => !document.getElementById('diverged').hidden);
  const cells = await page.$$eval('#metrics tbody tr', (rows) => rows.map((r) => r.cells[1].textContent));
  assert.ok(cells.includes('diverged'), cells.join(' | '));
  assert.ok(!cells.includes('not yet'), cells.join(' | '));
  assert.match(await page.textContent('#diverged'), /diverged/);
  // The charts keep a readable scale and say what lies beyond it.
  const charts = await page.evaluate(() => window.__waylay.figures());
  for (const id of ['errors', 'signals']) {
    assert.ok(charts[id].yTicks.every((v) => Math.abs(Number(v)) <= 2e6), `${id}: ${charts[id].yTicks}`);
  }
  // The robot swings metres, then kilometres, then beyond: the errors' chart says so; the
  // commands, saturated, stay on theirs.
  assert.equal(charts.errors.offScale, 'values beyond ±1e+6 are off the scale');
  assert.equal(charts.signals.offScale, '');
  // At its end the run is refused as the command line refuses the same file, in its words.
  await page.waitForFunction(() => !document.getElementById('error').hidden);
  assert.equal(await page.textContent('#error-text'),
    'error: the run failed: the velocity turned non-finite at t = 8.7230 s');
  // A line-of-sight run on the paper's circle ends without converging its tracking error.
  await page.click('#paper');
  await page.waitForFunction(() => document.getElementById('diverged').hidden);
  await page.selectOption('#strategy', 'line_of_sight');
  const summary = JSON.parse(await page.evaluate(() => window.__waylay.runToEnd()));
  await page.waitForTimeout(100);
  const after = await page.$$eval('#metrics tbody tr', (rows) => rows.map((r) => [r.cells[0].textContent, r.cells[1].textContent]));
  assert.equal(summary.convergence_tracking_s, null, 'the premise: theta_TR never converges here');
  assert.equal((await page.evaluate(() => window.__waylay.figures())).errors.offScale, '', 'a run within bounds says nothing');
  assert.ok(after.some(([, v]) => v === 'never'), JSON.stringify(after));
  assert.ok(!after.some(([, v]) => v === 'not yet'), JSON.stringify(after));
  await page.click('#paper');
});

test('a run held by its torque limit that never settles says why, with the share of the steps', async () => {
  await page.click('#paper');
  const held = (await page.evaluate(() => window.__waylay.state.toml)).replace('[robot]\n', '[robot]\ntorque_limit = 50.0\n');
  await page.evaluate((t) => window.__waylay.setToml(t, 'held.toml'), held);
  const summary = JSON.parse(await page.evaluate(() => window.__waylay.runToEnd()));
  assert.equal(summary.convergence_tracking_s, null, 'the premise: the robot never settles');
  assert.ok(summary.limited.torque >= 0.5, `${summary.limited.torque}`);
  await page.waitForFunction(() => !document.getElementById('diverged').hidden);
  assert.equal(await page.textContent('#diverged'),
    `The robot never settles on the target: the torque limit (50 N m) held the wheel torques on ${Math.round(100 * summary.limited.torque)} % `
    + `of the steps, so the robot cannot turn and speed up as the controller asks, and it ends ${summary.final_distance_m.toPrecision(3)} m `
    + 'from the target. Raise the limit, or tune the gains with it.');
  // Before its end, and on the paper's robot, nothing is said.
  await page.click('#reset');
  await page.waitForFunction(() => document.getElementById('diverged').hidden);
  await page.click('#paper');
  await page.evaluate(() => window.__waylay.runToEnd());
  await page.waitForTimeout(100);
  assert.equal(await page.isHidden('#diverged'), true);
});

test('a gain past its slider\'s range widens the slider, which then shows it', async () => {
  await page.click('#paper');
  const typical = await page.evaluate(() => Number(document.querySelector('[data-gain="g1"]').max));
  await page.fill('[data-gain-num="g1"]', String(typical * 3));
  await page.press('[data-gain-num="g1"]', 'Enter');
  const slider = await page.evaluate(() => { const s = document.querySelector('[data-gain="g1"]'); return [Number(s.max), Number(s.value), s.getAttribute('aria-label')]; });
  assert.deepEqual(slider.slice(0, 2), [typical * 3, typical * 3]);
  assert.match(slider[2], new RegExp(`slider from [\\d.]+ to ${typical * 3}$`));
  await page.click('#paper');
  assert.equal(await page.evaluate(() => Number(document.querySelector('[data-gain="g1"]').max)), typical);
});

test('Restart goes back to t = 0 and keeps the edits; Paper defaults restores the paper', async () => {
  await page.click('#paper');
  await page.fill('[data-gain-num="g2"]', '50');
  await page.dispatchEvent('[data-gain-num="g2"]', 'change');
  await page.click('#step');
  assert.match(await page.textContent('#clock'), /^t = 0\.10 s/);
  await page.click('#reset');
  assert.match(await page.textContent('#clock'), /^t = 0\.00 s/);
  assert.match(await toml(), /g2 = 50\.0/);
  await page.click('#paper');
  assert.equal(await toml(), paperText());
});

test("the target-speed slider spans its key's scale: to 8 m/s on the circle, to 1 rad/s on a lemniscate", async () => {
  await page.click('#paper');
  assert.equal(await page.getAttribute('#refspeed', 'max'), '8');
  assert.equal(await page.textContent('#refspeed-out'), '4 m/s');
  await page.selectOption('#reference', 'lemniscate');
  await page.waitForFunction(() => window.__waylay.state.file.reference.kind === 'lemniscate');
  // The lemniscate's speed is the rate of its parameter, 0.5 rad/s by default.
  assert.equal(await page.getAttribute('#refspeed', 'max'), '1');
  assert.equal(await page.textContent('#refspeed-out'), '0.5 rad/s');
  await page.click('#paper');
});

test('the torque-limit box steps down to 0.5 N m, not to the 0 that the scenario refuses', async () => {
  await page.click('#paper');
  await page.fill('#torque', '0.5');
  await page.press('#torque', 'ArrowDown');
  assert.equal(await page.inputValue('#torque'), '0.5');
  await page.click('#paper');
});

test('the first simulated second plays at most at 0.2x, and the rate says so, unless unticked', async () => {
  const p = await open();
  const rate = () => p.evaluate(() => window.__waylay.playRate());
  const setRate = (v) => p.$eval('#rate', (r, v) => { r.value = v; r.dispatchEvent(new Event('input')); }, v);
  assert.equal(await p.isChecked('#slow-start'), true);
  assert.equal(await rate(), 0.2);
  assert.equal(await p.textContent('#rate-out'), '0.20× real time for the first second, then 1× real time');
  assert.equal(await p.getAttribute('#rate', 'aria-valuetext'), await p.textContent('#rate-out'));
  // A slower rate than 0.2x is kept as it is.
  await setRate(-1);
  assert.equal(await rate(), 0.1);
  await setRate(0);
  // From the first second on, the slider's rate.
  await p.evaluate(() => window.__waylay.stepTo(1.0));
  assert.equal(await rate(), 1);
  await p.waitForFunction(() => document.getElementById('rate-out').value === '1× real time');
  await p.click('#reset');
  assert.equal(await rate(), 0.2);
  await p.uncheck('#slow-start');
  assert.equal(await rate(), 1);
  await p.waitForFunction(() => document.getElementById('rate-out').value === '1× real time');
  assert.deepEqual(p.problems, []);
  await p.close();
});

test('a scenario the form made into another is named after what it is, and says where it came from', async () => {
  await page.click('#paper');
  await page.selectOption('#controller', 'backstepping');
  await page.selectOption('#reference', 'lemniscate');
  let text = await toml();
  const first = "# Edited in the playground from paper-circle: backstepping with intercept on a lemniscate, dynamic plant; the comments below are paper-circle's.";
  assert.equal(text.split('\n')[0], first);
  assert.match(text, /^name = "lemniscate-backstepping-intercept"$/m);
  assert.match(text, /^# The paper's scenario/m, "the file's own comments are kept, under the line that says whose they are");
  assert.equal(await page.evaluate(() => window.__waylay.state.name), 'lemniscate-backstepping-intercept.toml');
  const [d] = await Promise.all([page.waitForEvent('download'), page.click('#save')]);
  assert.equal(d.suggestedFilename(), 'lemniscate-backstepping-intercept.toml');
  // Another change replaces that line; the origin stays the file the page started from.
  await page.selectOption('#strategy', 'reference');
  text = await toml();
  assert.equal(text.split('\n').filter((l) => l.startsWith('# Edited in the playground')).length, 1);
  assert.equal(text.split('\n')[0], first.replace('with intercept', 'with reference'));
  assert.match(text, /^name = "lemniscate-backstepping-reference"$/m);
  // The command line reads it as the page does.
  const dir = join(artifacts, 'retitled');
  execFileSync('mkdir', ['-p', dir]);
  const file = join(dir, 'lemniscate-backstepping-reference.toml');
  await (await import('node:fs/promises')).writeFile(file, text);
  assert.match(cli(['validate', file]), /^name = "lemniscate-backstepping-reference"$/m);
  await page.click('#paper');
  assert.equal(await page.evaluate(() => window.__waylay.state.name), 'paper-circle.toml');
});

test('the predicted interception point is drawn while it steers, not once the robot is on the target', async () => {
  await page.click('#paper');
  await page.selectOption('#controller', 'backstepping');
  const drawn = async (t) => {
    await page.evaluate((t) => window.__waylay.stepTo(t), t);
    await page.waitForTimeout(50);
    return page.evaluate(() => window.__waylay.figures().world.intercept);
  };
  assert.equal(await drawn(0.2), true, 'on the way to the target');
  // After the catch the prediction wanders up to 2.5 m off the path; the robot is within the
  // blend radius, where the heading is theta_r.
  assert.equal(await drawn(5), false);
  assert.equal(await drawn(9.9), false);
  await page.click('#paper');
});

test('the TurtleBot3 Burger opens with its tuned gains on velocity servos and runs as the command line runs it', async () => {
  await page.click('#burger');
  await page.waitForFunction(() => window.__waylay.state.name === 'turtlebot3-burger.toml');
  const { readFile } = await import('node:fs/promises');
  assert.equal(await toml(), await readFile(join(root, 'docs/turtlebot3-burger/tuned-30hz.toml'), 'utf8'));
  assert.equal(await page.$eval('#plant', (s) => s.value), 'servo');
  assert.equal(await page.$eval('#plant', (s) => s.selectedOptions[0].textContent), 'velocity servos (cmd_vel)');
  const ours = await summary(page);
  assert.deepEqual(ours, JSON.parse(cli(['simulate', 'docs/turtlebot3-burger/tuned-30hz.toml', '--json'])));
  await page.waitForTimeout(100);
  // A servo has no torques: the torque rows say so.
  const rows = await page.$$eval('#metrics tbody tr', (rs) => rs.map((r) => [r.dataset.metric ?? r.cells[0].textContent, r.cells[1].textContent]));
  const torque = rows.find(([name]) => /torque energy/.test(name));
  assert.equal(torque[1], 'n/a', JSON.stringify(rows));
  assert.deepEqual(page.problems, []);
  await page.click('#paper');
});

test('the heading\'s own parameters have boxes: pure pursuit\'s lookahead, navigation\'s constant, the blend radius', async () => {
  await page.click('#paper');
  const boxes = () => page.$$eval('#heading-params input', (es) => es.map((e) => [e.dataset.heading, e.value]));
  assert.deepEqual((await boxes()).map(([n]) => n).sort(), ['blend_radius', 'min_speed', 'nominal_speed']);
  assert.deepEqual(Object.fromEntries(await boxes()), { min_speed: '0.1', nominal_speed: '', blend_radius: '0.05' });
  await page.selectOption('#strategy', 'pure_pursuit');
  const pp = Object.fromEntries(await boxes());
  assert.equal(pp.lookahead, '0.6');
  assert.equal(pp.horizon, '1.5');
  const before = await summary(page);
  await page.fill('[data-heading="lookahead"]', '1.2');
  await page.press('[data-heading="lookahead"]', 'Enter');
  await page.waitForFunction(() => /^lookahead = 1\.2$/m.test(window.__waylay.toml()));
  const after = await summary(page);
  assert.notEqual(after.itse_tracking, before.itse_tracking, 'a longer lookahead changes the run');
  await page.selectOption('#strategy', 'proportional_navigation');
  assert.equal(Object.fromEntries(await boxes()).navigation_constant, '3');
  // A value outside the accepted range is refused in place, the scenario unchanged.
  const text = await toml();
  await page.fill('[data-heading="navigation_constant"]', '-1');
  await page.press('[data-heading="navigation_constant"]', 'Enter');
  await page.waitForFunction(() => document.querySelector('[data-heading="navigation_constant"]').getAttribute('aria-invalid') === 'true');
  assert.equal(await toml(), text);
  assert.match(await page.textContent('#error-text'), /heading\.navigation_constant: -1 is not accepted: expected a number in \[0, 20\]/);
  // Switching away drops the keys only the old strategy accepts: the file stays valid.
  await page.fill('[data-heading="navigation_constant"]', '5');
  await page.press('[data-heading="navigation_constant"]', 'Enter');
  await page.waitForFunction(() => /^navigation_constant = 5\.0$/m.test(window.__waylay.toml()));
  await page.selectOption('#strategy', 'intercept');
  assert.doesNotMatch(await toml(), /navigation_constant|lookahead/);
  assert.equal(await page.evaluate(() => window.__waylay.state.error), null);
  await page.click('#paper');
});
