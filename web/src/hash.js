// The shareable link: the URL's hash carries the scenario text, deflated and base64url-encoded
// (#name=...&toml=...), kept up to date after each change and read when the page opens or the
// hash changes. A hash that cannot be read is reported, never half-applied.
import { state, on } from './state.js';

/** Longest hash read (characters) and longest text inflated from it (bytes): the reader's limit. */
const MAX_HASH = 1 << 20;
const MAX_TEXT = 1 << 20;

async function pipe(bytes, transform, limit) {
  const stream = new Blob([bytes]).stream().pipeThrough(transform);
  const chunks = [];
  let total = 0;
  for await (const chunk of stream) {
    total += chunk.length;
    if (total > limit) throw new Error(`longer than ${limit} bytes once inflated: not a scenario`);
    chunks.push(chunk);
  }
  return new Uint8Array(await new Blob(chunks).arrayBuffer());
}

function toBase64Url(bytes) {
  let s = '';
  for (const b of bytes) s += String.fromCharCode(b);
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  if (!/^[A-Za-z0-9_-]*$/.test(text)) throw new Error('not base64url');
  const s = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
  return Uint8Array.from(s, (c) => c.charCodeAt(0));
}

/** The hash (without '#') that carries `text` under `name`. */
export async function encode(text, name) {
  const packed = await pipe(new TextEncoder().encode(text), new CompressionStream('deflate-raw'), Infinity);
  return `name=${encodeURIComponent(name)}&toml=${toBase64Url(packed)}`;
}

/** The scenario a hash carries, `{ text, name }`; null for a hash without one; throws with a reason. */
export async function decode(hash) {
  const raw = hash.replace(/^#/, '');
  if (!raw) return null;
  if (raw.length > MAX_HASH) throw new Error(`the link's scenario is longer than ${MAX_HASH} characters`);
  const params = new URLSearchParams(raw);
  const packed = params.get('toml');
  if (packed === null) return null;
  let text;
  try {
    const bytes = await pipe(fromBase64Url(packed), new DecompressionStream('deflate-raw'), MAX_TEXT);
    text = new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch (e) {
    throw new Error(`the link's scenario cannot be read (${e.message ?? e}); the paper's scenario is loaded instead`);
  }
  return { text, name: params.get('name') || 'scenario.toml' };
}

/** Keeps the hash equal to the scenario (also a bad one: the link shares what is being fixed). */
export function keepHash() {
  let pending = 0;
  on('scenario', (s) => {
    const ticket = ++pending;
    const { toml, name } = s;
    encode(toml, name).then((h) => {
      if (ticket !== pending) return; // a newer change is on its way
      state.hash = h;
      if (location.hash.slice(1) !== h) history.replaceState(null, '', `#${h}`);
    });
  });
}
