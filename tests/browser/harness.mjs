// What every browser test shares: the playground served by web/serve.sh (the script the README
// names, so its compression and headers are what the tests see), Debian's Chromium driven by
// playwright-core, and a page per viewport that records every console error and page error.
// Run after web/build.sh:  npm install --prefix tests/browser && node --test tests/browser/
import { spawn, execFileSync } from 'node:child_process';
import { mkdtemp, mkdir } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { chromium } from 'playwright-core';

export const root = resolve(new URL('../..', import.meta.url).pathname);
export const artifacts = join(root, 'target', 'browser');

let server, base, context;

/** Starts web/serve.sh on a free port; resolves to its address. */
async function serve() {
  server = spawn(join(root, 'web', 'serve.sh'), ['0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((ok, fail) => {
    let out = '';
    server.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/on (http:\/\/127\.0\.0\.1:\d+\/)/);
      if (m) ok(m[1]);
    });
    server.on('exit', (code) => fail(new Error(`web/serve.sh exited with ${code}`)));
  });
}

/** The served address and a browser, started once per test file. */
export async function start() {
  base = await serve();
  const profile = await mkdtemp(join(tmpdir(), 'waylay-chromium-'));
  context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    acceptDownloads: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  await mkdir(artifacts, { recursive: true });
  return base;
}

export async function stop() {
  await context?.close();
  server?.kill();
}

/**
 * A new page at `width`x`height` on the playground (with `hash`), ready; `page.problems` collects
 * every console error and uncaught exception, `page.fetched` the path of every request the page
 * and its workers made.
 */
export async function open({ width = 1280, height = 900, hash = '', touch = false } = {}) {
  const page = await context.newPage();
  await page.setViewportSize({ width, height });
  // A touch screen as Chromium emulates one: `pointer: coarse` matches, as on a phone.
  if (touch) await (await context.newCDPSession(page)).send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 1 });
  page.problems = [];
  page.fetched = [];
  page.on('request', (r) => page.fetched.push(new URL(r.url()).pathname));
  page.on('console', (m) => { if (m.type() === 'error') page.problems.push(m.text()); });
  page.on('pageerror', (e) => page.problems.push(String(e)));
  await page.goto(base + hash);
  await page.waitForFunction(() => window.__waylay && window.__waylay.ready, null, { timeout: 30000 });
  return page;
}

/** The paper's scenario text. */
export const paperText = () => execFileSync('cat', [join(root, 'scenarios', 'paper-circle.toml')]).toString();

/** The command line's output for `args` (the release binary is not assumed built). */
export function cli(args) {
  return execFileSync('cargo', ['run', '-q', '--', ...args], { cwd: root, maxBuffer: 1 << 28 }).toString();
}

/** Sets the scenario text of `page` through its hook (as Apply does), with a file name. */
export function setToml(page, text, name = 'scenario.toml') {
  return page.evaluate(([t, n]) => window.__waylay.setToml(t, n), [text, name]);
}

/** Runs the page's main run to its horizon and returns its summary (the CLI's JSON). */
export async function summary(page) {
  return JSON.parse(await page.evaluate(() => window.__waylay.runToEnd()));
}
