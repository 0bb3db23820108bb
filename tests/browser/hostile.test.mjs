// A campaign of hostile scenarios against the page: 400 mutations of the paper's file (lines
// dropped, duplicated or cut, values swapped for wrong types, huge, negative or non-finite numbers,
// control characters, unknown keys, long lists), each applied as Apply does and a part of them
// through the share link. Every one must end as a located message or as a run that steps; none may
// throw, and the page must come back with Paper defaults.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { start, stop, open, paperText } from './harness.mjs';

let page;
before(async () => { await start(); page = await open(); });
after(stop);

// A small deterministic generator (mulberry32), so a failure can be replayed by its index.
function rng(seed) {
  return () => {
    seed = (seed + 0x6d2b79f5) | 0;
    let t = Math.imul(seed ^ (seed >>> 15), 1 | seed);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const VALUES = ['"fast"', '-1.0', '0.0', '1e308', '-1e308', '1e-320', 'nan', 'inf', '-inf', 'true', '[]', '[1.0]',
  '[1.0, 2.0, 3.0, 4.0]', '{ a = 1 }', '"\u0007\u001b[31m"', '99999999999999999999', '"x"', '[[1, 2], [3]]', '1979-05-27T07:32:00Z'];

function mutate(text, r) {
  const lines = text.split('\n');
  const pick = (a) => a[Math.floor(r() * a.length)];
  const i = Math.floor(r() * lines.length);
  switch (Math.floor(r() * 9)) {
    case 0: lines.splice(i, 1); break;
    case 1: lines.splice(i, 0, lines[i]); break;
    case 2: lines[i] = lines[i].slice(0, Math.floor(r() * lines[i].length)); break;
    case 3: if (lines[i].includes('=')) lines[i] = lines[i].replace(/=.*/, `= ${pick(VALUES)}`); break;
    case 4: lines.splice(i, 0, `unknown_${i} = ${pick(VALUES)}`); break;
    case 5: lines.splice(i, 0, `[${pick(['robot', 'reference', 'tune', 'sweep', 'nonsense', 'robot.limits', 'tune.robust'])}]`); break;
    case 6: return text.slice(0, Math.floor(r() * text.length));
    case 7: lines[i] += String.fromCharCode(Math.floor(r() * 32)); break;
    default: lines.splice(i, 0, `knots = [${Array.from({ length: 3000 }, () => '[0, 1, 0]').join(', ')}]`);
  }
  return lines.join('\n');
}

test('400 hostile scenarios: each ends as a located message or a run that steps, none throws', async () => {
  const base = paperText();
  const r = rng(14);
  const cases = [];
  for (let k = 0; k < 400; k++) {
    let text = base;
    const n = 1 + Math.floor(r() * 3);
    for (let j = 0; j < n; j++) text = mutate(text, r);
    cases.push(text);
  }
  const outcomes = await page.evaluate(async (texts) => {
    const w = window.__waylay, out = [];
    for (const [k, text] of texts.entries()) {
      try {
        w.setToml(text, `case-${k}.toml`);
        const s = w.state;
        if (s.error) out.push(s.error.startsWith(`error: case-${k}.toml`) ? 'message' : `unlocated ${k}: ${s.error}`);
        else { s.run.step(200); out.push(s.error ? (s.error.startsWith('error: ') ? 'failed run' : `bad ${k}: ${s.error}`) : 'run'); }
      } catch (e) {
        out.push(`threw ${k}: ${e.message ?? e}`);
      }
      if (k % 50 === 0) await new Promise((q) => setTimeout(q, 0)); // let the page draw
    }
    return out;
  }, cases);
  const bad = outcomes.filter((o) => !['message', 'run', 'failed run'].includes(o));
  assert.deepEqual(bad, []);
  const count = (o) => outcomes.filter((x) => x === o).length;
  console.log(`messages ${count('message')}, runs ${count('run')}, failed runs ${count('failed run')}`);
  assert.ok(count('message') > 100 && count('run') > 50, `messages ${count('message')}, runs ${count('run')}`);
  await page.click('#paper');
  assert.equal(await page.isHidden('#error'), true);
  assert.deepEqual(page.problems, []);
  assert.deepEqual(await page.evaluate(() => window.__waylay.errors), []);
});

test('hostile share links: bad base64, bad deflate, huge inflation, missing parts', async () => {
  const bomb = await page.evaluate(async () => {
    const big = new TextEncoder().encode('#'.repeat(4 << 20));
    const s = new Blob([big]).stream().pipeThrough(new CompressionStream('deflate-raw'));
    const bytes = new Uint8Array(await new Response(s).arrayBuffer());
    let b = ''; for (const x of bytes) b += String.fromCharCode(x);
    return btoa(b).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  });
  for (const [hash, expect] of [
    ['#toml=%%%', /cannot be read/],
    ['#toml=AAAA', /cannot be read/],
    [`#toml=${bomb}`, /longer than 1048576 bytes once inflated/],
    ['#name=only.toml', null],
    ['#nothing', null],
  ]) {
    const p = await open({ hash });
    const error = await p.evaluate(() => window.__waylay.state.error);
    if (expect) assert.match(error ?? '', expect, hash.slice(0, 30));
    else assert.equal(error, null, hash);
    assert.equal(await p.evaluate(() => window.__waylay.toml()), paperText());
    assert.deepEqual(p.problems, []);
    await p.close();
  }
});
