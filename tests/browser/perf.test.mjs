// A long run plays smoothly to its end: 1,000 s at 100x real time, at least 50 frames in every
// second of it (each frame draws only the samples that are new, and reads the metrics without JSON).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, stop, open, setToml, paperText } from './harness.mjs';

let page;
before(async () => { await start(); page = await open(); });
after(stop);

test('a 1,000 s run plays at 50 fps or more from start to end', async () => {
  await setToml(page, paperText().replace('horizon = 10.0', 'horizon = 1000.0'), 'long.toml');
  await page.$eval('#rate', (r) => { r.value = r.max; r.dispatchEvent(new Event('input')); });
  await page.uncheck('#slow-start');
  await page.waitForFunction(() => document.getElementById('rate-out').value === '100× real time');
  const t0 = await page.evaluate(() => { window.__waylay.frames.length = 0; document.getElementById('play').click(); return performance.now(); });
  await page.waitForFunction(() => window.__waylay.state.run.finished(), null, { timeout: 60000, polling: 500 });
  const frames = await page.evaluate((since) => window.__waylay.frames.filter((t) => t >= since), t0);
  const end = frames[frames.length - 1];
  assert.ok(end - t0 > 9000, `the run took ${end - t0} ms at 100x`);
  const perSecond = [];
  for (let s = t0; s + 1000 <= end; s += 1000) perSecond.push(frames.filter((t) => t >= s && t < s + 1000).length);
  assert.ok(perSecond.length >= 9, perSecond.join());
  console.log('frames per second:', perSecond.join(' '));
  assert.ok(Math.min(...perSecond) >= 50, `frames per second over the run: ${perSecond.join(', ')}`);
  assert.match(await page.textContent('#clock'), /^t = 1000\.00 s of 1000 s$/);
  assert.deepEqual(page.problems, []);
});

// Five runs at 100x are more than this machine computes in real time (Compare: the run and four
// ghosts). The page keeps drawing, each frame spending a bounded time on the runs, and says the
// rate they reach, which the clock bears out.
test('Compare on a 1,000 s run at 100x keeps drawing and says the rate it reaches', async () => {
  await setToml(page, paperText().replace('horizon = 10.0', 'horizon = 1000.0'), 'long.toml');
  await page.$eval('#rate', (r) => { r.value = r.max; r.dispatchEvent(new Event('input')); });
  await page.uncheck('#slow-start');
  await page.click('#compare');
  assert.equal(await page.evaluate(() => window.__waylay.state.playing), true);
  await page.waitForTimeout(2000);
  const seen = [];
  for (let s = 0; s < 4; s++) {
    const t0 = await page.evaluate(() => { window.__waylay.frames.length = 0; return window.__waylay.clock(); });
    await page.waitForTimeout(1000);
    const [frames, t1, said] = await page.evaluate(() => [window.__waylay.frames.length, window.__waylay.clock(), document.getElementById('rate-out').value]);
    seen.push({ frames, advanced: t1 - t0, said });
  }
  console.log(JSON.stringify(seen));
  for (const { frames, advanced, said } of seen) {
    assert.ok(frames >= 30, `${frames} frames in a second`);
    const m = said.match(/^100× real time asked; the 5 runs reach ([\d.]+)× real time on this device$/);
    assert.ok(m, said);
    const reached = Number(m[1]);
    assert.ok(reached < 100 && advanced > 0.5 * reached && advanced < 2 * reached, `said ${said}, the clock advanced ${advanced} s in a second`);
  }
  await page.click('#compare');
  assert.deepEqual(page.problems, []);
});
