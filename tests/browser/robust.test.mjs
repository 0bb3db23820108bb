// A page that survives any input: a bad scenario is reported where it is (file name, line,
// column, key) in a box the user sees, the controls that cannot work are disabled rather than
// throwing, and fixing the text (or Paper defaults) brings everything back.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { writeFile, mkdtemp } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { start, stop, open, setToml, paperText } from './harness.mjs';

let page;
before(async () => { await start(); page = await open({ width: 1366, height: 768 }); });
after(stop);

const fast = () => paperText().replace(/^g1 = .*$/m, 'g1 = "fast"');
const errorText = () => page.textContent('#error-text');
const inViewport = () => page.evaluate(() => { const r = document.getElementById('error').getBoundingClientRect(); return r.top >= 0 && r.bottom <= innerHeight && r.height > 0; });

test('a wrong type is located at its key, in a box visible at 1366x768', async () => {
  await page.evaluate(() => window.scrollTo(0, 0));
  await setToml(page, fast(), 'my-robot.toml');
  assert.match(await errorText(), /^error: my-robot\.toml:21:6: controller\.g1: "fast" is not accepted: expected a number in \[0, 1e6\] \(1\/s\)$/);
  assert.equal(await inViewport(), true);
  // The controls that need a valid scenario are disabled, and say so by being disabled.
  for (const id of ['control', 'plant-set', 'compare-set']) assert.equal(await page.$eval(`#${id}`, (e) => e.disabled), true, id);
  for (const id of ['play', 'step', 'reset', 'tune', 'compare']) assert.equal(await page.isDisabled(`#${id}`), true, id);
});

test('with a bad scenario, pressing the canvas, Space, the disabled controls and Compare throw nothing', async () => {
  const box = await page.locator('#world').boundingBox();
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.move(box.x + 10, box.y + 10);
  await page.focus('#world');
  await page.keyboard.press('ArrowLeft');
  await page.keyboard.press('Space');
  await page.click('#compare', { force: true });
  await page.click('#tune', { force: true });
  await page.waitForTimeout(200);
  assert.deepEqual(page.problems, []);
  assert.equal(await page.evaluate(() => window.__waylay.errors.length), 0);
  assert.match(await errorText(), /controller\.g1/);
});

test('"Show the line" selects the offending line in the editor', async () => {
  await page.click('#error-show');
  const selected = await page.evaluate(() => { const a = document.getElementById('toml'); return a.value.slice(a.selectionStart, a.selectionEnd); });
  assert.equal(selected, 'g1 = "fast"');
});

test('unclosed table: the TOML syntax error is located too; fixing it brings the page back', async () => {
  await page.fill('#toml', '[robot\nmass = 1\n');
  await page.click('#apply');
  assert.match(await errorText(), /^error: my-robot\.toml:1:7: /);
  await page.fill('#toml', paperText().replace('[robot]\n', '[robot]\nmass = -4.5\n'));
  await page.click('#apply');
  assert.match(await errorText(), /robot\.mass: -4\.5 is not accepted/);
  await page.fill('#toml', paperText());
  await page.click('#apply');
  assert.equal(await page.isHidden('#error'), true);
  assert.equal(await page.$eval('#control', (e) => e.disabled), false);
  assert.equal(await page.isEnabled('#play'), true);
  assert.deepEqual(page.problems, []);
});

test('a loaded file keeps its name in messages and Save; loading the same file twice loads it again', async () => {
  const dir = await mkdtemp(join(tmpdir(), 'waylay-load-'));
  const file = join(dir, 'field-robot.toml');
  await writeFile(file, fast());
  await page.setInputFiles('#load', file);
  await page.waitForFunction(() => window.__waylay.state.error);
  assert.match(await errorText(), /^error: field-robot\.toml:21:6: controller\.g1/);
  await page.fill('#toml', paperText());
  await page.click('#apply');
  assert.equal(await page.isHidden('#error'), true);
  await page.setInputFiles('#load', file); // the same file again
  await page.waitForFunction(() => window.__waylay.state.error);
  assert.match(await errorText(), /field-robot\.toml:21:6/);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#paper').then(() => page.click('#save'))]);
  assert.equal(download.suggestedFilename(), 'paper-circle.toml');
});

test('a file larger than the reader accepts is refused before it is read', async () => {
  const dir = await mkdtemp(join(tmpdir(), 'waylay-load-'));
  const file = join(dir, 'huge.toml');
  await writeFile(file, '#'.repeat((1 << 20) + 1));
  await page.setInputFiles('#load', file);
  await page.waitForFunction(() => window.__waylay.state.error);
  assert.match(await errorText(), /^error: huge\.toml: longer than 1048576 bytes: not a scenario file$/);
});

test('names with control characters and runs that fail are reported as text, never as markup', async () => {
  await setToml(page, paperText(), 'a\u0007<b>x</b>.toml');
  await page.fill('#toml', fast());
  await page.click('#apply');
  assert.equal(await page.$$eval('#error b', (bs) => bs.length), 0);
  assert.match(await errorText(), /<b>x<\/b>/);
  await page.click('#paper');
  assert.equal(await page.isHidden('#error'), true);
});

test('a tune whose worker cannot start reports why and frees the buttons', async () => {
  const p = await open();
  await p.route('**/worker.js', (r) => r.fulfill({ status: 500, body: 'down' }));
  await p.click('#tune');
  await p.waitForFunction(() => window.__waylay.state.tune.result === 'error', null, { timeout: 30000 });
  assert.match(await p.textContent('#tune-status'), /^failed: error: the tuning worker stopped/);
  assert.equal(await p.isEnabled('#tune'), true);
  assert.equal(await p.isDisabled('#cancel'), true);
  assert.equal(await p.evaluate(() => window.__waylay.state.tune.worker), null);
  await p.close();
});

test('a tune whose module cannot be fetched reports why and frees the buttons', async () => {
  const p = await open();
  await p.route('**/waylay_tuner_bg.wasm', (r) => r.fulfill({ status: 404, body: 'gone' }));
  await p.click('#tune');
  await p.waitForFunction(() => window.__waylay.state.tune.result === 'error', null, { timeout: 30000 });
  assert.match(await p.textContent('#tune-status'), /^failed: /);
  assert.equal(await p.isEnabled('#tune'), true);
  assert.equal(await p.isDisabled('#cancel'), true);
  await p.close();
});

test('a broken share link is reported and the paper scenario loads instead', async () => {
  const bad = await open({ hash: '#name=x.toml&toml=not*base64' });
  assert.match(await bad.textContent('#error-text'), /the link's scenario cannot be read/);
  assert.equal(await bad.evaluate(() => window.__waylay.toml()), paperText());
  assert.deepEqual(bad.problems, []);
  await bad.close();
});
