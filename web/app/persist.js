// Keeping work in this browser: the session (current spec, kept routes, every run's
// summary, the comparison) is autosaved to IndexedDB (`glider-range`/`session`) and
// restored on reload, and each run's artifacts (its files and bundle) are archived in
// `glider-range`/`runs` under its fingerprint, so a reload or a click in the gallery
// brings back its track, plots and downloads. The only module that touches IndexedDB, so
// the store and the share links test under node without it.

/** @typedef {import("./types.js").Session} Session */

/**
 * A run's artifacts as archived.
 * @typedef {object} ArchivedRun
 * @property {string} fingerprint  the key
 * @property {string} label
 * @property {number} savedAt  ms since the epoch (display only: the oldest are offered for removal first)
 * @property {number} bytes  what it takes, roughly
 * @property {import("./types.js").RunValue} value  what the worker answered: metrics, files, bundle
 * @property {string} bundleSha
 */

const DB = "glider-range";
const STORE = "session";
const RUNS = "runs";
const KEY = "current";

/** @returns {Promise<IDBDatabase>} */
function open() {
  return new Promise((resolve, reject) => {
    const req = indexedDB.open(DB, 2);
    req.onupgradeneeded = () => {
      for (const name of [STORE, RUNS]) if (!req.result.objectStoreNames.contains(name)) req.result.createObjectStore(name);
    };
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error);
  });
}

/**
 * @param {IDBTransactionMode} mode
 * @param {(s: IDBObjectStore) => IDBRequest} fn
 */
async function tx(mode, fn, store = STORE) {
  const db = await open();
  try {
    return await new Promise((resolve, reject) => {
      const t = db.transaction(store, mode);
      const req = fn(t.objectStore(store));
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
    return /** @type {Session | null} */ ((await tx("readonly", (s) => s.get(KEY))) ?? null);
  } catch {
    return null;
  }
}

/** @type {ReturnType<typeof setTimeout> | undefined} */
let timer;
/** @type {(() => void)[]} */
let waiting = [];
/**
 * Saves the session soon, coalescing bursts of edits into one write; every call's promise
 * resolves when the write that includes it has finished.
 * @param {Session} session
 * @returns {Promise<void>}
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

/** Archives a run's artifacts; rejects (QuotaExceededError) when the browser's storage is full. */
export async function putRun(/** @type {ArchivedRun} */ run) {
  await tx("readwrite", (s) => s.put(run, run.fingerprint), RUNS);
}

/** A run's archived artifacts, or null. */
export async function getRun(/** @type {string} */ fingerprint) {
  try {
    return /** @type {ArchivedRun | null} */ ((await tx("readonly", (s) => s.get(fingerprint), RUNS)) ?? null);
  } catch {
    return null;
  }
}

/** Every archived run without its files (label, size, date), oldest first. */
export async function listRuns() {
  /** @type {ArchivedRun[]} */
  const all = (await tx("readonly", (s) => s.getAll(), RUNS)) ?? [];
  return all.map(({ fingerprint, label, savedAt, bytes }) => ({ fingerprint, label, savedAt, bytes })).sort((a, b) => a.savedAt - b.savedAt);
}

/** Removes a run's archived artifacts (its summary stays in the session). */
export async function deleteRun(/** @type {string} */ fingerprint) {
  await tx("readwrite", (s) => s.delete(fingerprint), RUNS);
}

/** The browser's storage estimate (bytes used and allowed), or null where it has none. */
export async function storageEstimate() {
  try {
    const e = await navigator.storage?.estimate?.();
    return e && e.quota ? { usage: e.usage ?? 0, quota: e.quota } : null;
  } catch {
    return null;
  }
}
