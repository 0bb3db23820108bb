// Headless Chromium tests of the playground (issue 7). Run after web/build.sh:
//   npm install --prefix tests/browser && node --test tests/browser/
// Chromium is Debian's (/usr/bin/chromium), driven by playwright-core.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { readFile, mkdtemp, mkdir } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { tmpdir } from 'node:os';
import { join, extname, resolve } from 'node:path';
import { chromium } from 'playwright-core';

const root = resolve(new URL('../..', import.meta.url).pathname);
const web = join(root, 'web');
const artifacts = join(root, 'target', 'browser');
const MIME = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.wasm': 'application/wasm', '.toml': 'text/plain' };
let server, base, context, page;
const consoleErrors = [];

before(async () => {
  server = createServer(async (req, res) => {
    try {
      const path = join(web, decodeURIComponent(new URL(req.url, 'http://x').pathname).replace(/\/$/, '/index.html'));
      if (!path.startsWith(web)) throw new Error('outside');
      const body = await readFile(path);
      res.writeHead(200, { 'content-type': MIME[extname(path)] ?? 'application/octet-stream' });
      res.end(body);
    } catch {
      res.writeHead(404); res.end();
    }
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  base = `http://127.0.0.1:${server.address().port}/`;
  const profile = await mkdtemp(join(tmpdir(), 'waylay-chromium-'));
  context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  await page.goto(base);
  await page.waitForFunction(() => window.__waylay && window.__waylay.ready, null, { timeout: 30000 });
});

after(async () => {
  await context?.close();
  server?.close();
});

const summary = () => page.evaluate(() => JSON.parse(window.__waylay.runToEnd()));

test('the page loads without console errors and draws', async () => {
  assert.deepEqual(consoleErrors, []);
  assert.equal(await page.isVisible('#world'), true);
  assert.equal(await page.isHidden('#error'), true);
});

test('the controls are built from the scenario specs that wasm exports', async () => {
  const specs = JSON.parse(execFileSync('cargo', ['run', '-q', '-p', 'waylay-wasm', '--example', 'specs'], { cwd: root }).toString());
  const options = (id) => page.$$eval(`#${id} option`, (os) => os.map((o) => o.value));
  assert.deepEqual(await options('controller'), Object.keys(specs.controllers));
  assert.deepEqual(await options('strategy'), specs.strategies.map((s) => s.name));
  assert.ok((await options('reference')).includes('lemniscate'));
  // Every numeric parameter of the sliding mode that applies (not kappa: lambda2 is fixed).
  const gains = await page.$$eval('[data-gain]', (es) => es.map((e) => [e.dataset.gain, Number(e.min), Number(e.max)]));
  const expected = specs.controllers.sliding_mode
    .filter((k) => k.kind === 'number' && k.typical && k.name !== 'kappa')
    .map((k) => [k.name, k.typical[0], k.typical[1]]);
  assert.deepEqual(gains, expected);
});

test('a run on the paper circle equals `waylay simulate --json` bit for bit', async () => {
  const cli = JSON.parse(execFileSync('cargo', ['run', '-q', '--', 'simulate', 'scenarios/paper-circle.toml', '--json'], { cwd: root }).toString());
  const ours = await summary();
  // JSON numbers are the shortest round-trip forms of the same f64s: equal objects mean equal bits.
  assert.deepEqual(ours, cli);
  await mkdir(artifacts, { recursive: true });
  await page.screenshot({ path: join(artifacts, 'playground.png'), fullPage: true });
});

test('changing the strategy and a gain changes the run', async () => {
  const before = await summary();
  await page.selectOption('#strategy', 'reference');
  const byStrategy = await summary();
  assert.notEqual(byStrategy.itse_tracking, before.itse_tracking);
  assert.equal(byStrategy.strategy, 'reference');
  await page.fill('[data-gain-num="g1"]', '40');
  await page.dispatchEvent('[data-gain-num="g1"]', 'change');
  const byGain = await summary();
  assert.equal(byGain.gains.g1, 40);
  assert.notEqual(byGain.itse_tracking, byStrategy.itse_tracking);
  await page.selectOption('#strategy', 'intercept');
});

test('dragging the robot moves its start', async () => {
  await page.click('#reset');
  const pose = await page.evaluate(() => JSON.parse(JSON.stringify(window.__waylay.toml())));
  assert.match(pose, /initial_pose = \[6\.0, 2\.0/);
  await page.evaluate(() => window.scrollTo(0, 0));
  const box = await page.locator('#world').boundingBox();
  const [px, py] = [box.x, box.y];
  // The robot starts at (6, 2); the page says where that is on the canvas.
  const start = await page.evaluate(() => window.__waylay.startPx());
  await page.mouse.move(px + start[0], py + start[1]);
  await page.mouse.down();
  await page.mouse.move(px + start[0] - 60, py + start[1] + 40, { steps: 5 });
  await page.mouse.up();
  const after = await page.evaluate(() => window.__waylay.toml());
  assert.doesNotMatch(after, /initial_pose = \[6\.0, 2\.0/);
  const moved = after.match(/initial_pose = \[([-\d.]+), ([-\d.]+)/);
  assert.ok(Number(moved[1]) < 6 && Number(moved[2]) < 2, after);
  assert.ok(box.width > 0);
});

test('a short tune shows progress and ends with gains applied', async () => {
  const text = await page.evaluate(() => window.__waylay.toml());
  const short = text.replace('horizon = 10.0', 'horizon = 2.0') + '\n[tune.swarm]\nswarm_size = 6\nmax_iterations = 4\n';
  await page.evaluate((t) => window.__waylay.setToml(t), short);
  await page.click('#tune');
  await page.waitForFunction(() => document.getElementById('progress').value > 0, null, { timeout: 60000 });
  await page.waitForFunction(() => window.__waylay.tuneFinished === 'done', null, { timeout: 120000 });
  const status = await page.textContent('#tune-status');
  assert.match(status, /done: .*gains applied/);
  const tuned = await page.evaluate(() => window.__waylay.toml());
  assert.notEqual(tuned.match(/g1 = ([\d.]+)/)[1], short.match(/g1 = ([\d.]+)/)[1]);
});

test('a bad TOML shows the error message, not a blank page', async () => {
  await page.fill('#toml', '[robot]\nmass = -4.5\n');
  await page.click('#apply');
  const msg = await page.textContent('#error');
  assert.match(msg, /error: scenario\.toml:2:8: robot\.mass: -4\.5 is not accepted/);
  assert.equal(await page.isVisible('#controls'), true);
  await page.fill('#toml', '[robot\n');
  await page.click('#apply');
  assert.match(await page.textContent('#error'), /error: scenario\.toml:1:/);
});
