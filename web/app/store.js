// The session store: the page's state (the session that is autosaved, the worker's build
// and plan of the current spec, the last run's artifacts, the selected tab, the last slice
// shown, the current request's progress), `commit` for every edit of the spec, and
// `subscribe` for the modules that render it. It never touches the DOM and starts no
// worker: the science client and the save function are handed in (`createStore`), so it
// runs under node's test runner with fakes.
//
// The commit rule: an edit is applied to a copy of the spec, the science worker builds the
// copy *and* plans its route, and only then does the copy become the spec; otherwise the
// previous valid experiment stays and the outcome says why. Commits run one after another,
// each on the spec the previous one left, so two quick edits cannot both start from the
// same old spec.

import { inFormWords, routeHint } from "./fieldwords.js";

/** @typedef {import("./types.js").Spec} Spec */
/** @typedef {import("./types.js").Session} Session */
/** @typedef {import("./types.js").Change} Change */
/** @typedef {import("./types.js").Client} Client */
/** @typedef {import("./types.js").Progress} Progress */

/**
 * @typedef {object} State
 * @property {Session | null} session  what is autosaved; null until the page has started
 * @property {import("./types.js").Built | null} built  the worker's description of the spec's episode
 * @property {import("./types.js").PlanReply | null} plan  the current route's plan
 * @property {import("./types.js").Hello | null} hello  planners, dive presets, the Slocum vehicle
 * @property {import("./types.js").RunValue | null} result  the last run's artifacts (not saved: rerun to get them back)
 * @property {string | null} bundleSha  sha256 (hex) of the last run's bundle
 * @property {import("./types.js").TrackRow[] | null} track  track.csv of the last run
 * @property {import("./types.js").TrackRow[] | null} observations  observations.csv of the last run
 * @property {string} tab  the selected tab's name (`bathymetry` … `validate`, `files`)
 * @property {import("./types.js").Slice | null} slice  the last slice a tab showed
 * @property {Progress | null} progress  the request in flight, if it reports progress
 */

/** @typedef {{ok: true} | {ok: false, message: string, reason: string}} Outcome  `reason`: the refusal as the worker gave it */
/** @typedef {(change: Change, state: State) => void} Listener */

/**
 * @typedef {object} Store
 * @property {State} state  read it freely; change it only through the methods below
 * @property {Client} client  the science worker's client
 * @property {Client} files  the files worker's client (dropped files are read there)
 * @property {(edit: (copy: Spec) => Spec | void, what?: string) => Promise<Outcome>} commit
 *   applies `edit` to a copy of the spec (it may change the copy or return a new spec)
 * @property {(listener: Listener) => () => void} subscribe  returns the unsubscribe function
 * @property {(patch: Partial<State>, change?: Change) => void} set  replaces parts of the state, then
 *   notifies `change` (no notification without one: for the start, before anything renders)
 * @property {(change: Change) => void} changed  notifies after an edit of `state.session` in place (runs, kept routes)
 * @property {(p: Progress | null) => void} progress  reports a request's progress (null: it is over)
 * @property {() => Promise<void>} save  saves the session now (coalesced by the save function)
 * @property {() => string} specText  the current spec as JSON, as the worker takes it
 */

/**
 * @param {{client: Client, files?: Client, save?: (session: Session) => Promise<void>}} deps
 * @returns {Store}
 */
export function createStore({ client, files = client, save = async () => {} }) {
  /** @type {State} */
  const state = {
    session: null, built: null, plan: null, hello: null, result: null, bundleSha: null, track: null, observations: null,
    tab: "bathymetry", slice: null, progress: null,
  };
  /** @type {Listener[]} */
  let listeners = [];
  /** @type {Promise<unknown>} */
  let queue = Promise.resolve();

  /** Listeners run in the order they subscribed; one that unsubscribes mid-way is skipped after. */
  function changed(/** @type {Change} */ change) {
    for (const listener of listeners.slice()) {
      if (listeners.includes(listener)) listener(change, state);
    }
  }

  function session() {
    if (!state.session) throw new Error("the session has not started");
    return state.session;
  }

  /**
   * @param {(copy: Spec) => Spec | void} edit
   * @param {string} what
   * @returns {Promise<Outcome>}
   */
  async function apply(edit, what) {
    const s = session();
    /** @type {Spec} */
    let next;
    /** @type {[import("./types.js").Built, import("./types.js").PlanReply]} */
    let answers;
    let tried = s.spec;
    try {
      const copy = structuredClone(s.spec);
      next = edit(copy) ?? copy;
      tried = next;
      const text = JSON.stringify(next);
      const built = await client.request("build", { spec: text }, progress);
      // A spec whose route cannot be planned or flown (waypoint on land, infeasible
      // horizon) is refused as a whole, so the page always holds a runnable experiment.
      answers = [built, await client.request("plan", { spec: text }, progress)];
    } catch (e) {
      // The forms go back to the kept spec, so no refused value stays on screen.
      changed("refused");
      const text = e instanceof Error ? e.message : String(e), code = /** @type {{code?: string}} */ (e)?.code; // protocol.js Refused
      return { ok: false, message: `Not applied: ${inFormWords(text)}${routeHint(code, tried.route)}. The previous ${what} is kept.`, reason: text };
    } finally {
      progress(null);
    }
    s.spec = next;
    [state.built, state.plan] = answers;
    changed("spec");
    save(s);
    return { ok: true };
  }

  function progress(/** @type {Progress | null} */ p) {
    state.progress = p;
    changed("progress");
  }

  return {
    state,
    client,
    files,
    commit(edit, what = "setting") {
      const turn = queue.then(() => apply(edit, what));
      queue = turn.catch(() => {});
      return turn;
    },
    subscribe(listener) {
      listeners.push(listener);
      return () => { listeners = listeners.filter((l) => l !== listener); };
    },
    set(patch, change) {
      Object.assign(state, patch);
      if (change) changed(change);
    },
    changed,
    progress,
    save: () => save(session()),
    specText: () => JSON.stringify(session().spec),
  };
}
