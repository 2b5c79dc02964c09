// Keeping work in this browser: the session (current spec, kept routes, every run's
// summary, the comparison) is autosaved to IndexedDB (`glider-range`/`session`) and
// restored on reload. The only module that touches IndexedDB, so the store and the share
// links test under node without it.

/** @typedef {import("./types.js").Session} Session */

const DB = "glider-range";
const STORE = "session";
const KEY = "current";

/** @returns {Promise<IDBDatabase>} */
function open() {
  return new Promise((resolve, reject) => {
    const req = indexedDB.open(DB, 1);
    req.onupgradeneeded = () => req.result.createObjectStore(STORE);
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error);
  });
}

/**
 * @param {IDBTransactionMode} mode
 * @param {(s: IDBObjectStore) => IDBRequest} fn
 */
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
