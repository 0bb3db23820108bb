// Tuning in the browser: progress while the worker runs, the optimizer's then the polish's; at
// the end the gains are applied and Revert brings back the old ones; Cancel leaves the gains as
// they were and offers the best so far.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, stop, open, setToml, paperText } from './harness.mjs';

let page;
before(async () => { await start(); page = await open(); });
after(stop);

const toml = () => page.evaluate(() => window.__waylay.toml());
const g1 = (text) => Number(text.match(/^g1 = ([\d.e+-]+)/m)[1]);
const short = (extra) => paperText().replace('horizon = 10.0', 'horizon = 2.0') + `\n[tune.swarm]\nswarm_size = 6\n${extra}`;

test('a finished tune applies the polished gains, and Revert restores the ones before', async () => {
  const before = short('max_iterations = 4\n');
  await setToml(page, before + '', 'short.toml');
  // Every status the page shows, as it shows it.
  await page.evaluate(() => {
    window.__statuses = [];
    const el = document.getElementById('tune-status');
    const bar = document.getElementById('progress');
    window.__bars = [];
    new MutationObserver(() => {
      window.__statuses.push(el.textContent);
      window.__bars.push([el.textContent, bar.value, bar.max]);
    }).observe(el, { childList: true, characterData: true, subtree: true });
  });
  assert.ok(!page.fetched.some((p) => p.includes('waylay_tuner')), 'no tuner before Tune');
  await page.click('#tune');
  await page.waitForFunction(() => window.__waylay.state.tune.result, null, { timeout: 120000 });
  assert.equal(await page.evaluate(() => window.__waylay.state.tune.result), 'done');
  // The worker fetched the tuner's own module.
  assert.ok(page.fetched.includes('/pkg/waylay_tuner_bg.wasm'), `${page.fetched}`);
  const phases = new Set(await page.evaluate(() => window.__statuses.map((s) => s.split(' ')[0])));
  assert.deepEqual([...phases], ['starting:', 'particleswarm', 'polish', 'done']);
  // While it polishes the bar is full and the status says the optimizer is over.
  const polishing = (await page.evaluate(() => window.__bars)).filter(([t]) => t.startsWith('polish'));
  assert.ok(polishing.length > 0);
  for (const [t, value, max] of polishing) {
    assert.equal(value, max, t);
    assert.match(t, /^polish after the optimizer's \d+ iterations \(of at most \d+\), refining its best/);
  }
  const status = await page.textContent('#tune-status');
  assert.match(status, /^done \(.*\): best J = [\d.e-]+, gains applied: g1 = /);
  const tuned = await toml();
  assert.notEqual(g1(tuned), g1(before));
  // The status's gains are the file's, to every digit.
  assert.ok(status.includes(`g1 = ${g1(tuned)}`), status);
  // Its box shows six significant digits of them, and its tooltip every digit.
  assert.ok(String(g1(tuned)).replace(/[.e].*/, '').length + 6 < String(g1(tuned)).length, `${g1(tuned)} has digits to round`);
  assert.equal(await page.inputValue('[data-gain-num="g1"]'), String(Number(g1(tuned).toPrecision(6))));
  assert.equal(await page.getAttribute('[data-gain-num="g1"]', 'title'), `g1 = ${g1(tuned)} in the file`);
  // What the gains changed besides the cost, from the two whole runs.
  const run = () => page.evaluate(() => JSON.parse(window.__waylay.runToEnd()));
  const p3 = (v) => v.toPrecision(3);
  const after = await run();
  const note = await page.textContent('#tune-note');
  assert.equal(await page.textContent('#tune-offer'), 'Revert to the gains before tuning');
  await page.click('#tune-offer');
  assert.equal(await toml(), before);
  assert.equal(await page.textContent('#tune-note'), '', 'the note goes with the tuned gains');
  const was = await run();
  const ratio = (after.torque_energy / was.torque_energy).toPrecision(2);
  assert.ok(note.startsWith(`With the tuned gains: itse_control ${p3(was.itse_control)} → ${p3(after.itse_control)}; `
    + `torque energy ${p3(was.torque_energy)} → ${p3(after.torque_energy)} (${ratio}×)`), note);
  assert.equal(await page.isHidden('#tune-offer'), true);
  const cost = await page.evaluate(() => window.__waylay.state.tune.history.length);
  assert.ok(cost >= 4);
});

test('the polish runs after the swarm and never ends above it', async () => {
  await setToml(page, short('max_iterations = 3\n') + '\n', 'short.toml');
  const text = (await toml()).replace('[tune]\n', '[tune]\npolish = "nelder_mead"\npolish_evaluations = 30\n');
  await setToml(page, text, 'short.toml');
  assert.equal(await page.evaluate(() => window.__waylay.state.error), null);
  await page.click('#tune');
  await page.waitForFunction(() => window.__waylay.state.tune.result, null, { timeout: 120000 });
  const h = await page.evaluate(() => window.__waylay.state.tune.history);
  const swarmBest = Math.min(...h.slice(0, -1));
  assert.ok(h[h.length - 1] <= swarmBest, `${h}`);
  await page.click('#tune-offer');
});

test('Cancel keeps the gains and offers the best so far', async () => {
  const before = short('max_iterations = 200\n');
  await setToml(page, before, 'long.toml');
  await page.click('#tune');
  await page.waitForFunction(() => document.getElementById('progress').value >= 2, null, { timeout: 60000 });
  await page.click('#cancel');
  await page.waitForFunction(() => window.__waylay.state.tune.result === 'cancelled', null, { timeout: 60000 });
  assert.equal(await toml(), before);
  assert.match(await page.textContent('#tune-status'), /^cancelled at iteration \d+: best J = .*the gains are unchanged$/);
  assert.equal(await page.textContent('#tune-offer'), 'Apply best so far');
  await page.click('#tune-offer');
  assert.notEqual(g1(await toml()), g1(before));
  assert.equal(await page.isEnabled('#tune'), true);
  assert.deepEqual(page.problems, []);
});
