// The page at the sizes people use: two columns on a desktop, one column below 1000 px, nothing
// wider than a 390 px phone, every control named for assistive technology.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { start, stop, open, artifacts } from './harness.mjs';

before(start);
after(stop);

const boxes = (page) => page.evaluate(() => Object.fromEntries(['stage', 'controls', 'plots', 'scenario', 'world'].map((id) => {
  const r = document.getElementById(id).getBoundingClientRect();
  return [id, { left: r.left, right: r.right, top: r.top, bottom: r.bottom, width: r.width }];
})));

for (const [width, height] of [[1280, 900], [1366, 768], [1920, 1080]]) {
  test(`${width}x${height}: two columns, the view beside the controls, no horizontal overflow`, async () => {
    const page = await open({ width, height });
    const b = await boxes(page);
    assert.ok(b.controls.left >= b.stage.right, JSON.stringify(b));
    assert.ok(Math.abs(b.controls.top - b.stage.top) < 2);
    assert.equal(await page.evaluate(() => document.documentElement.scrollWidth), width);
    assert.deepEqual(page.problems, []);
    await page.close();
  });
}


/** Runs `check(page, width)` on a 390 px touch phone and on a 1366 px laptop, the run at `t` s. */
async function onPhoneAndLaptop(t, check) {
  for (const [width, height] of [[390, 844], [1366, 768]]) {
    const page = await open({ width, height, touch: width < 500 });
    await page.evaluate((t) => window.__waylay.stepTo(t), t);
    await page.waitForTimeout(200);
    await check(page, width);
    await page.close();
  }
}

test('390x844 on a touch screen: every button, box and slider is at least 44 px tall', async () => {
  const page = await open({ width: 390, height: 844, touch: true });
  const small = await page.evaluate(() => [...document.querySelectorAll('button, select, input[type=number], input[type=range]')]
    .filter((e) => e.offsetParent !== null && e.getBoundingClientRect().height < 44)
    .map((e) => `${e.id || e.dataset.gain || e.dataset.gainNum || e.tagName}: ${e.getBoundingClientRect().height} px`));
  assert.deepEqual(small, []);
  await page.close();
});

test('1366x768: Play and the whole plane are in view when the page opens, and pressing Play keeps the plane where it was', async () => {
  const page = await open({ width: 1366, height: 768 });
  const play = await page.evaluate(() => document.getElementById('play').getBoundingClientRect().bottom);
  assert.ok(play <= 768, `Play's bottom at ${play} px`);
  // The plane whole, its x axis's labels along its bottom edge included.
  const plane = await page.evaluate(() => document.getElementById('world').getBoundingClientRect().bottom);
  assert.ok(plane <= 768, `the plane's bottom at ${plane} px`);
  const before = await page.evaluate(() => [window.scrollY, document.getElementById('world').getBoundingClientRect().top]);
  await page.click('#play');
  const after = await page.evaluate(() => [window.scrollY, document.getElementById('world').getBoundingClientRect().top]);
  assert.deepEqual(after, before);
  assert.deepEqual(page.problems, []);
  await page.close();
});

for (const [width, height] of [[390, 844], [768, 1024], [999, 800]]) {
  test(`${width}x${height}: one column, the canvas shrunk to fit, no horizontal overflow`, async () => {
    const page = await open({ width, height });
    const b = await boxes(page);
    assert.ok(b.controls.top >= b.stage.bottom && b.plots.top >= b.controls.bottom, JSON.stringify(b));
    assert.ok(b.world.right <= width && b.world.left >= 0 && b.world.width > width * 0.8, JSON.stringify(b.world));
    assert.equal(await page.evaluate(() => document.documentElement.scrollWidth), width);
    // Dragging still lands where the pointer is on the shrunk canvas.
    const start = await page.evaluate(() => window.__waylay.startPx());
    const w = await page.locator('#world').boundingBox();
    await page.mouse.move(w.x + start[0], w.y + start[1]);
    await page.mouse.down();
    await page.mouse.move(w.x + start[0] - 30, w.y + start[1] + 20, { steps: 3 });
    await page.mouse.up();
    const end = await page.evaluate(() => window.__waylay.startPx());
    assert.ok(Math.hypot(end[0] - start[0] + 30, end[1] - start[1] - 20) < 2, `${end} vs ${start}`);
    if (width === 390) await page.screenshot({ path: join(artifacts, 'playground-390.png'), fullPage: true });
    assert.deepEqual(page.problems, []);
    await page.close();
  });
}

test('every input, select, button and the canvas has an accessible name', async () => {
  const page = await open();
  await page.click('#compare'); // the metrics table grows columns; the gains are built
  const unnamed = await page.evaluate(() => [...document.querySelectorAll('input, select, textarea, button, canvas')]
    .filter((el) => !el.hidden && el.type !== 'file')
    .filter((el) => !((el.labels && el.labels.length && [...el.labels].some((l) => l.textContent.trim()))
      || el.getAttribute('aria-label') || (el.tagName === 'BUTTON' && el.textContent.trim())))
    .map((el) => el.id || el.outerHTML.slice(0, 80)));
  assert.deepEqual(unnamed, []);
  // Sliders say their value in words, with the unit (the first second plays slowed).
  const rate = '0.20× real time for the first second, then 1× real time';
  assert.equal(await page.textContent('#rate-out'), rate);
  // The rate slider's value in words, and the metrics table's caption, for assistive technology.
  assert.equal(await page.getAttribute('#rate', 'aria-valuetext'), rate);
  assert.match(await page.textContent('#metrics caption'), /metrics/);
  assert.match(await page.textContent('#refspeed-out'), /^4 m\/s$/);
  assert.equal(await page.getAttribute('#world', 'tabindex'), '0');
  await page.close();
});

test('390x844 on a touch screen: tapping a metric row shows its meaning below the table', async () => {
  const page = await open({ width: 390, height: 844, touch: true });
  assert.equal(await page.textContent('#metric-doc'), '');
  const row = page.locator('#metrics tbody tr').first();
  await row.scrollIntoViewIfNeeded();
  // A finger's tap, as Chromium's touch emulation turns it into a click.
  const box = await row.boundingBox();
  const cdp = await page.context().newCDPSession(page);
  const at = [{ x: box.x + box.width / 2, y: box.y + box.height / 2 }];
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await page.waitForFunction(() => document.getElementById('metric-doc').textContent !== '');
  const doc = await page.textContent('#metric-doc');
  assert.equal(doc, await row.getAttribute('title'));
  assert.match(doc, /ITSE/);
  assert.match(await page.textContent('#metrics-set legend'), /tap a row/);
  await page.close();
});

test('no label of the plane covers another, whatever the view: the axes\' names beside the ticks', async () => {
  const page = await open();
  const overlaps = async () => page.evaluate(() => {
    const boxes = window.__waylay.figures().world.labels.map((l) => [l.x, l.y - l.h, l.x + l.w, l.y]);
    const hit = [];
    boxes.forEach((a, i) => boxes.slice(i + 1).forEach((b, j) => {
      if (a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]) hit.push([i, i + 1 + j]);
    }));
    return hit.map(([i, j]) => [window.__waylay.figures().world.labels[i].text, window.__waylay.figures().world.labels[j].text]);
  });
  assert.ok((await page.evaluate(() => window.__waylay.figures().world.labels.map((l) => l.text))).includes('y (m)'));
  assert.deepEqual(await overlaps(), []);
  // Views whose top tick lands at the top edge, where "y (m)" was drawn over it.
  for (const cy of [0.3, 0.9, 1.7, 2.4, 3.1]) {
    await page.evaluate((cy) => { window.__waylay.state.view.cy = cy; window.__waylay.state.epoch += 1; }, cy);
    await page.evaluate(() => window.__waylay.stepTo(0));
    await page.waitForTimeout(60);
    assert.deepEqual(await overlaps(), [], `view centred at y = ${cy}`);
  }
  await page.close();
});

test('390x844 with Compare on: the metrics table scrolls sideways and says so; at 1366 px it fits and says nothing', async () => {
  const phone = await open({ width: 390, height: 844, touch: true });
  assert.equal(await phone.isHidden('#metrics-cue'), true, 'one column fits');
  await phone.click('#compare');
  await phone.waitForFunction(() => !document.getElementById('metrics-cue').hidden);
  const [scroll, client] = await phone.$eval('#metrics-set', (b) => [b.scrollWidth, b.clientWidth]);
  assert.ok(scroll > client, `${scroll} > ${client}`);
  assert.match(await phone.textContent('#metrics-cue'), /swipe it sideways/);
  await phone.close();
  const laptop = await open({ width: 1366, height: 768 });
  await laptop.click('#compare');
  await laptop.waitForTimeout(200);
  const [s2, c2] = await laptop.$eval('#metrics-set', (b) => [b.scrollWidth, b.clientWidth]);
  assert.ok(s2 <= c2 + 1, `${s2} <= ${c2}`);
  assert.equal(await laptop.isHidden('#metrics-cue'), true);
  await laptop.close();
});

test('the plane\'s legend is 12 CSS pixels on a 390 px phone as on a laptop, off the path, its labels apart', () =>
  onPhoneAndLaptop(1, async (page, width) => {
    const shown = await page.evaluate(() => {
      const c = document.getElementById('world');
      return window.__waylay.figures().world.textPx * c.getBoundingClientRect().width / c.width;
    });
    assert.ok(Math.abs(shown - 12) < 0.5, `at ${width} px: ${shown} CSS px`);
    // The legend sits in a corner the reference's path leaves free.
    const [covered, topLeft] = await page.evaluate(() => {
      const [x0, y0, x1, y1] = window.__waylay.figures().world.legendBox;
      const path = window.__waylay.state.run.reference_path(2000);
      const c = document.getElementById('world'), r = c.getBoundingClientRect(), k = c.width / r.width;
      const inside = (bx0, by0, bx1, by1) => {
        let n = 0;
        for (let i = 0; i + 1 < path.length; i += 2) {
          const [px, py] = window.__waylay.px(path[i], path[i + 1]).map((v) => v * k);
          if (px >= bx0 && px <= bx1 && py >= by0 && py <= by1) n++;
        }
        return n;
      };
      // The same box where the legend used to be, in the top-left corner.
      const s = Math.max(1, k), [l, t] = [36 * s, 18 * s];
      return [inside(x0, y0, x1, y1), inside(l, t, l + x1 - x0, t + y1 - y0)];
    });
    // On a laptop it leaves the path free; on a phone, where every corner meets the circle, it
    // covers no more of it than the top-left corner would.
    if (width > 1000) assert.equal(covered, 0, `at ${width} px the legend covers ${covered} points of the path`);
    assert.ok(covered <= topLeft, `at ${width} px: ${covered} points under the legend, ${topLeft} in the top-left corner`);
    const labels = await page.evaluate(() => window.__waylay.figures().world.labels);
    const boxes = labels.map((l) => [l.x, l.y - l.h, l.x + l.w, l.y]);
    boxes.forEach((a, i) => boxes.slice(i + 1).forEach((b, j) => {
      assert.ok(!(a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]), `at ${width} px: ${labels[i].text} over ${labels[i + 1 + j].text}`);
  }));
  }));

test('the charts\' text is 11 CSS pixels on a 390 px phone as on a laptop, their legends inside', () =>
  onPhoneAndLaptop(2, async (page, width) => {
    for (const id of ['errors', 'signals']) {
      const [shown, end, W] = await page.evaluate((id) => {
        const c = document.getElementById(id), f = window.__waylay.figures()[id];
        return [f.textPx * c.getBoundingClientRect().width / c.width, f.legendEnd, c.width];
      }, id);
      assert.ok(Math.abs(shown - 11) < 0.5, `${id} at ${width} px: ${shown} CSS px`);
      // Its legend stays inside the chart (on a second row where the title leaves no room).
      assert.ok(end <= W, `${id} at ${width} px: legend ends at ${end} of ${W}`);
    }
  }));

test('390x844 on a touch screen: a swipe on the plane away from the robot scrolls the page; one on the robot drags it', async () => {
  const page = await open({ width: 390, height: 844, touch: true });
  const cdp = await page.context().newCDPSession(page);
  const swipe = async (from, dy) => {
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [from] });
    for (let k = 1; k <= 10; k++) {
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: from.x, y: from.y + dy * k / 10 }] });
    }
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  };
  const box = await page.locator('#world').boundingBox();
  const before = await page.evaluate(() => window.scrollY);
  // The plane's centre, inside the circle: nothing to drag there.
  await swipe({ x: box.x + box.width / 2, y: box.y + box.height / 2 }, -200);
  await page.waitForFunction((y) => window.scrollY > y + 100, before);
  const pose = (await page.evaluate(() => window.__waylay.toml())).match(/initial_pose = \[.*\]/)[0];
  assert.equal(pose, 'initial_pose = [6.0, 2.0, 3.141592653589793]', 'the start did not move');
  // A finger on the robot's start drags it, and the page stays.
  const scrolled = await page.evaluate(() => window.scrollY);
  const [sx, sy] = await page.evaluate(() => window.__waylay.startPx());
  const now = await page.locator('#world').boundingBox();
  await swipe({ x: now.x + sx, y: now.y + sy }, 40);
  await page.waitForFunction(() => !/initial_pose = \[6\.0, 2\.0,/.test(window.__waylay.toml()));
  assert.equal(await page.evaluate(() => window.scrollY), scrolled);
  assert.deepEqual(page.problems, []);
  await page.close();
});

test('the gains\' sliders and boxes line up, row under row, whatever their labels', async () => {
  for (const width of [1366, 390]) {
    const page = await open({ width, height: 900 });
    for (const kind of ['sliding_mode', 'backstepping', 'kanayama']) {
      await page.selectOption('#controller', kind);
      const lefts = await page.$$eval('#gains .gain', (rows) => rows.map((r) => [r.children[1].getBoundingClientRect().left, r.children[2].getBoundingClientRect().left]));
      assert.ok(lefts.length >= 2, kind);
      for (const [slider, box] of lefts) {
        assert.ok(Math.abs(slider - lefts[0][0]) < 1 && Math.abs(box - lefts[0][1]) < 1, `${kind} at ${width} px: ${JSON.stringify(lefts)}`);
      }
    }
    await page.close();
  }
});
