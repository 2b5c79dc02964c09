// Keeping work: the session (current spec, every run's summary, the comparison) is
// autosaved to IndexedDB and restored on reload; a spec travels in the URL hash as
// deflate-raw + base64url, so a link re-opens the same experiment elsewhere.
const DB = "glider-range";
const STORE = "session";
const KEY = "current";
/** Longest share link we hand out; specs with imported grids go by bundle instead. */
export const MAX_HASH_CHARS = 60000;

function open() {
  return new Promise((resolve, reject) => {
    const req = indexedDB.open(DB, 1);
    req.onupgradeneeded = () => req.result.createObjectStore(STORE);
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error);
  });
}

async function tx(mode, fn) {
  const db = await open();
  try {
    return await new Promise((resolve, reject) => {
      const t = db.transaction(STORE, mode);
      const req = fn(t.objectStore(STORE));
      t.oncomplete = () => resolve(req && req.result);
      t.onerror = () => reject(t.error);
    });
  } finally {
    db.close();
  }
}

/** The saved session, or null. */
export async function loadSession() {
  try {
    return (await tx("readonly", (s) => s.get(KEY))) ?? null;
  } catch {
    return null;
  }
}

let timer = null;
let waiting = [];
/**
 * Saves the session soon, coalescing bursts of edits into one write; every call's promise
 * resolves when the write that includes it has finished.
 */
export function saveSession(session) {
  clearTimeout(timer);
  return new Promise((resolve) => {
    waiting.push(resolve);
    timer = setTimeout(async () => {
      const done = waiting;
      waiting = [];
      try {
        await tx("readwrite", (s) => s.put(structuredClone(session), KEY));
      } finally {
        done.forEach((r) => r());
      }
    }, 150);
  });
}

async function pipe(bytes, stream) {
  const out = new Blob([bytes]).stream().pipeThrough(stream);
  return new Uint8Array(await new Response(out).arrayBuffer());
}

function toBase64Url(bytes) {
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

function fromBase64Url(text) {
  const b = atob(text.replace(/-/g, "+").replace(/_/g, "/"));
  return Uint8Array.from(b, (c) => c.charCodeAt(0));
}

/** `#spec=…` for a spec (JSON text). */
export async function hashFor(specText) {
  const packed = await pipe(new TextEncoder().encode(specText), new CompressionStream("deflate-raw"));
  return `#spec=${toBase64Url(packed)}`;
}

/** The spec text in a `#spec=…` hash, or null when there is none; throws when it is damaged. */
export async function specFromHash(hash) {
  const m = /^#spec=([A-Za-z0-9_-]+)$/.exec(hash || "");
  if (!m) return null;
  try {
    const bytes = await pipe(fromBase64Url(m[1]), new DecompressionStream("deflate-raw"));
    return new TextDecoder().decode(bytes);
  } catch {
    throw new Error("the link's #spec is damaged (it does not decompress); the saved session was kept");
  }
}
