// What leaves the page: a link whose hash carries the scenario (round-tripped), the trace as the
// command line's trace.csv byte for byte, the summary as `waylay simulate --json`, the figures
// as PNG, each figure with its title, axes, ticks and legend.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, mkdtemp } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { start, stop, open, cli, setToml, paperText } from './harness.mjs';

let page;
before(async () => { await start(); page = await open(); });
after(stop);

const toml = () => page.evaluate(() => window.__waylay.toml());

test('the hash carries the scenario: a new page opened on the link has the same text and name', async () => {
  const edited = paperText().replace(/^g1 = .*$/m, 'g1 = 21.5 # tuned by hand').replace('horizon = 10.0', 'horizon = 6.0');
  await setToml(page, edited, 'shared.toml');
  await page.waitForFunction(() => location.hash.startsWith('#name=shared.toml&'));
  const url = page.url();
  assert.match(url, /#name=shared\.toml&toml=[A-Za-z0-9_-]+$/);
  const other = await open({ hash: new URL(url).hash });
  assert.equal(await other.evaluate(() => window.__waylay.toml()), edited);
  assert.equal(await other.evaluate(() => window.__waylay.state.name), 'shared.toml');
  assert.deepEqual(other.problems, []);
  await other.close();
  // A link pasted into the same page is loaded too.
  await page.evaluate(() => { location.hash = ''; });
  await page.evaluate((h) => { location.hash = h; }, new URL(url).hash);
  await page.waitForFunction((t) => window.__waylay.toml() === t, edited);
  await page.click('#paper');
});

test('the trace CSV is the command line\'s trace.csv, byte for byte', async () => {
  const dir = await mkdtemp(join(tmpdir(), 'waylay-sim-'));
  cli(['simulate', 'scenarios/paper-circle.toml', '--out', dir]);
  const expected = await readFile(join(dir, 'trace.csv'), 'utf8');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
  assert.equal(download.suggestedFilename(), 'paper-circle-trace.csv');
  const ours = await readFile(await download.path(), 'utf8');
  assert.equal(ours.split('\n')[0], expected.split('\n')[0]);
  assert.equal(ours.length, expected.length);
  assert.equal(ours, expected);
  // Once the page's own run is at its horizon, the export is that run's trace: the same bytes.
  await page.evaluate(() => window.__waylay.runToEnd());
  const [again] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
  assert.equal(await readFile(await again.path(), 'utf8'), expected);
  const summary = JSON.parse(await readFile(join(dir, 'summary.json'), 'utf8'));
  const [json] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  assert.deepEqual(JSON.parse(await readFile(await json.path(), 'utf8')), summary);
});

test('a long run\'s trace exports in parts: 200,001 lines for 2,000 s, no error', async () => {
  await setToml(page, paperText().replace('horizon = 10.0', 'horizon = 2000.0'), 'long.toml');
  const [d] = await Promise.all([page.waitForEvent('download'), page.click('#export-csv')]);
  const text = await readFile(await d.path(), 'utf8');
  const lines = text.split('\n');
  assert.equal(lines.length, 200_003); // the header, 200,001 samples and the final newline
  assert.match(lines[200_001], /^2000,/);
  assert.equal(await page.evaluate(() => window.__waylay.state.error), null);
  await page.click('#paper');
});

test('each figure downloads as a PNG of the canvas', async () => {
  for (const id of ['world', 'errors', 'signals']) {
    const [d] = await Promise.all([page.waitForEvent('download'), page.click(`#png-${id}`)]);
    assert.equal(d.suggestedFilename(), `paper-circle-${id}.png`);
    const bytes = await readFile(await d.path());
    assert.deepEqual([...bytes.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
    const size = await page.$eval(`#${id}`, (c) => [c.width, c.height]);
    assert.deepEqual([bytes.readUInt32BE(16), bytes.readUInt32BE(20)], size);
  }
});

test('the world downloads without the on-screen hint, at its size and at twice it', async () => {
  await page.click('#paper');
  assert.match((await page.evaluate(() => window.__waylay.figures().world)).hint, /Press Play/);
  // The hint's box on screen: dark, at the canvas's centre, 94 px above its bottom (above its text).
  const [W, H, onScreen] = await page.$eval('#world', (c) => [c.width, c.height, c.getContext('2d').getImageData(c.width / 2, c.height - 94, 1, 1).data[0]]);
  assert.ok(onScreen < 100, `the hint is on screen: ${onScreen}`);
  for (const [ratio, button, suffix] of [[1, '#png-world', ''], [2, '#png-world-2x', '-2x']]) {
    const [d] = await Promise.all([page.waitForEvent('download'), page.click(button)]);
    assert.equal(d.suggestedFilename(), `paper-circle-world${suffix}.png`);
    const bytes = await readFile(await d.path());
    assert.deepEqual([bytes.readUInt32BE(16), bytes.readUInt32BE(20)], [W * ratio, H * ratio]);
    const inFile = await page.evaluate(async ([b64, x, y]) => {
      const bmp = await createImageBitmap(await (await fetch(`data:image/png;base64,${b64}`)).blob());
      const c = new OffscreenCanvas(bmp.width, bmp.height), g = c.getContext('2d');
      g.drawImage(bmp, 0, 0);
      return g.getImageData(x, y, 1, 1).data[0];
    }, [bytes.toString('base64'), (W / 2) * ratio, (H - 94) * ratio]);
    assert.ok(inFile > 200, `no hint in the ${ratio}x file: ${inFile}`);
  }
  // The page's own canvas still shows it.
  assert.ok(await page.$eval('#world', (c) => c.getContext('2d').getImageData(c.width / 2, c.height - 94, 1, 1).data[0]) < 100);
  assert.deepEqual(page.problems, []);
});

test('the figures: world legend, ticks in metres and a scale bar; charts with titles, units, time ticks and legends', async () => {
  await page.evaluate(() => window.__waylay.runToEnd());
  await page.waitForTimeout(100);
  const f = await page.evaluate(() => window.__waylay.figures());
  assert.deepEqual(f.world.legend, ['robot (theta_TVR)', 'target: the reference robot', 'reference path', 'predicted interception point', 'line of sight']);
  assert.ok(f.world.xTicks.includes('0') && f.world.xTicks.includes('4'), f.world.xTicks.join());
  assert.ok(f.world.yTicks.includes('-4') && f.world.yTicks.includes('4'), f.world.yTicks.join());
  assert.match(f.world.scale, /^\d+(\.\d+)? m$/);
  assert.equal(f.errors.title, 'tracking error');
  assert.deepEqual(f.errors.legend, ['x_e (m)', 'y_e (m)', 'theta_e (rad)']);
  assert.deepEqual(f.errors.series, ['xe_tracking', 'ye_tracking', 'thetae_tracking']);
  assert.deepEqual(f.errors.xTicks, ['0', '1', '2', '3', '4', '5', '6', '7', '8', '9', '10']);
  assert.equal(f.signals.title, 'commands');
  assert.deepEqual(f.signals.legend, ['v_c (m/s)', 'w_c (rad/s)']);
  // The value ticks span the plotted values: v_c starts near 12 m/s on the paper's run.
  const ticks = f.signals.yTicks.map(Number);
  assert.ok(Math.min(...ticks) < 0 && Math.max(...ticks) > 12, ticks.join());
});
