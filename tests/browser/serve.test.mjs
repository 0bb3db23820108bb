// web/serve.sh, the server the README names: the precompressed copies web/build.sh writes, sent
// with Content-Encoding to a client that accepts them and the file itself to one that does not,
// the right MIME types, revalidation by ETag, and nothing outside web/.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, stat } from 'node:fs/promises';
import { brotliDecompressSync, gunzipSync } from 'node:zlib';
import { join } from 'node:path';
import { request } from 'node:http';
import { start, stop, root } from './harness.mjs';

let base;
before(async () => { base = await start(); });
after(stop);

function get(path, headers = {}) {
  return new Promise((ok, fail) => {
    const req = request(new URL(path, base), { headers }, (res) => {
      const chunks = [];
      res.on('data', (c) => chunks.push(c));
      res.on('end', () => ok({ status: res.statusCode, headers: res.headers, body: Buffer.concat(chunks) }));
    });
    req.on('error', fail);
    req.end();
  });
}

const wasmPath = join(root, 'web', 'pkg', 'waylay_wasm_bg.wasm');

test('the wasm goes brotli to a client that accepts it, gzip to one that only takes gzip, raw otherwise', async () => {
  const raw = await readFile(wasmPath);
  const br = await get('/pkg/waylay_wasm_bg.wasm', { 'accept-encoding': 'gzip, deflate, br' });
  assert.equal(br.status, 200);
  assert.equal(br.headers['content-type'], 'application/wasm');
  assert.equal(br.headers['content-encoding'], 'br');
  assert.equal(br.headers.vary, 'Accept-Encoding');
  assert.ok(br.body.length < raw.length * 0.45, `${br.body.length} of ${raw.length}`);
  assert.ok(brotliDecompressSync(br.body).equals(raw));
  const gz = await get('/pkg/waylay_wasm_bg.wasm', { 'accept-encoding': 'gzip' });
  assert.equal(gz.headers['content-encoding'], 'gzip');
  assert.ok(gunzipSync(gz.body).equals(raw));
  const none = await get('/pkg/waylay_wasm_bg.wasm', { 'accept-encoding': 'br;q=0, gzip;q=0' });
  assert.equal(none.headers['content-encoding'], undefined);
  assert.ok(none.body.equals(raw));
});

test('an unchanged file is revalidated with its ETag; the page, scripts and specs have their types', async () => {
  const first = await get('/pkg/specs.json', { 'accept-encoding': 'gzip' });
  assert.equal(first.headers['content-type'], 'application/json');
  assert.equal(first.headers['cache-control'], 'no-cache');
  const again = await get('/pkg/specs.json', { 'accept-encoding': 'gzip', 'if-none-match': first.headers.etag });
  assert.equal(again.status, 304);
  assert.equal(again.body.length, 0);
  assert.match((await get('/')).headers['content-type'], /^text\/html/);
  assert.match((await get('/src/main.js')).headers['content-type'], /^text\/javascript/);
});

test('nothing outside web/ is served', async () => {
  for (const path of ['/../Cargo.toml', '/%2e%2e/Cargo.toml', '/pkg/../../README.md', '/nope.js']) {
    assert.equal((await get(path)).status, 404, path);
  }
});

test('each release module stays within 400 KB (raw, before compression)', async () => {
  // web/build.sh prints both: the page's module and the tuning worker's, which the page fetches
  // only when Tune is pressed.
  for (const name of ['waylay_wasm_bg.wasm', 'waylay_tuner_bg.wasm']) {
    const { size } = await stat(join(root, 'web', 'pkg', name));
    assert.ok(size <= 400_000, `${name}: ${size} bytes`);
  }
});
