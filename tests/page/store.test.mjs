// The session store (web/app/store.js) under node's test runner, with a fake science
// client: a commit is adopted only when the worker builds *and* plans the edited copy, a
// refusal keeps the previous spec and says why, commits run in turn on the spec the last
// one left, and listeners are called in subscription order until they unsubscribe.
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";
import { createStore } from "../../web/app/store.js";

/** @typedef {import("../../web/app/types.js").Spec} Spec */

/** `glider-range spec --dive fixed`: the default CSF experiment. */
const CSF = /** @type {Spec} */ (JSON.parse(readFileSync(new URL("./csf-spec.json", import.meta.url), "utf8")));

/**
 * A science client that answers `build` and `plan` like the worker, refusing a spec whose
 * horizon is under 24 h (as preflight would) and planning nothing for a route with a plan of
 * no waypoints; it records every request.
 */
function fakeClient() {
  /** @type {{op: string, spec: Spec}[]} */
  const seen = [];
  return {
    seen,
    /**
     * @param {string} op
     * @param {any} args
     * @param {(p: any) => void} [onProgress]
     */
    async request(op, args, onProgress) {
      const spec = /** @type {Spec} */ (JSON.parse(args.spec));
      seen.push({ op, spec });
      onProgress?.({ v: 1, id: seen.length, kind: "progress", stage: op, done: 0, total: 1 });
      await new Promise((r) => setTimeout(r, 1));
      if (op === "build") {
        if (spec.mission.clock.horizon_s < 24 * 3600) throw new Error("horizon 12.0 h is shorter than the no-current lower bound 49.0 h");
        return { summary: { digest: `digest of ${spec.mission.clock.horizon_s}` } };
      }
      if (op === "plan") {
        if (spec.route.source === "plan" && spec.route.plan.plans[0].waypoints.length === 0) throw new Error("a plan needs a waypoint");
        return { sha256: "sha256:plan", budget: [], plan: { plans: [] }, planner: { id: "direct", version: "1", seed: 1 } };
      }
      throw new Error(`no op ${op}`);
    },
    cancel() {},
  };
}

/** A store holding a fresh copy of the CSF spec, with a save that counts. */
function startedStore() {
  const client = fakeClient();
  /** @type {import("../../web/app/types.js").Session[]} */
  const saves = [];
  const store = createStore({ client: /** @type {any} */ (client), save: async (s) => { saves.push(structuredClone(s)); } });
  store.set({ session: { version: 1, spec: structuredClone(CSF), kept: [], runs: [], compare: null } });
  return { store, client, saves };
}

const horizon = (/** @type {number} */ h) => (/** @type {Spec} */ s) => { s.mission.clock.horizon_s = h * 3600; };

test("an accepted edit becomes the spec, with the worker's build and plan, and is saved", async () => {
  const { store, client, saves } = startedStore();
  const outcome = await store.commit(horizon(48), "mission");
  assert.deepEqual(outcome, { ok: true });
  assert.equal(store.state.session?.spec.mission.clock.horizon_s, 48 * 3600);
  assert.equal(store.state.built?.summary.digest, `digest of ${48 * 3600}`);
  assert.equal(store.state.plan?.sha256, "sha256:plan");
  assert.deepEqual(client.seen.map((r) => r.op), ["build", "plan"]);
  assert.equal(saves.length, 1);
  assert.equal(saves[0].spec.mission.clock.horizon_s, 48 * 3600);
});

test("a refused build keeps the previous spec and says why, naming what is kept", async () => {
  const { store, saves } = startedStore();
  await store.commit(horizon(48));
  const before = structuredClone(store.state.session?.spec);
  const built = store.state.built;
  /** @type {string[]} */
  const heard = [];
  store.subscribe((change) => { if (change !== "progress") heard.push(change); });
  const outcome = await store.commit(horizon(12), "mission");
  assert.deepEqual(heard, ["refused"], "the forms are told to show the kept spec again, and only that");
  assert.deepEqual(outcome, {
    ok: false,
    message: "Not applied: horizon 12.0 h is shorter than the no-current lower bound 49.0 h. The previous mission is kept.",
    reason: "horizon 12.0 h is shorter than the no-current lower bound 49.0 h",
  });
  assert.deepEqual(store.state.session?.spec, before);
  assert.equal(store.state.built, built);
  assert.equal(saves.length, 1, "a refused edit is not saved");
});

test("a spec that builds but cannot be planned is refused as a whole", async () => {
  const { store, client } = startedStore();
  const outcome = await store.commit((s) => {
    s.route = { source: "plan", plan: { plans: [{ glider_id: "g1", waypoints: [], provenance: { planner: "manual", version: "page", seed: 0, params: null } }] } };
  }, "route");
  assert.equal(outcome.ok, false);
  assert.match(outcome.ok ? "" : outcome.message, /^Not applied: a plan needs a waypoint\. The previous route is kept\.$/);
  assert.deepEqual(store.state.session?.spec, CSF);
  assert.equal(store.state.plan, null);
  assert.deepEqual(client.seen.map((r) => r.op), ["build", "plan"]);
});

test("an edit works on a copy: a refused edit leaves no trace even though it mutated its argument", async () => {
  const { store } = startedStore();
  const spec = store.state.session?.spec;
  await store.commit((s) => { s.mission.fleet[0].id = "changed"; s.mission.clock.horizon_s = 3600; });
  assert.equal(store.state.session?.spec, spec);
  assert.equal(spec?.mission.fleet[0].id, "g1");
});

test("an edit that throws is refused with its message", async () => {
  const { store, client } = startedStore();
  const outcome = await store.commit(() => { throw new Error("give at least three vertices"); }, "set of no-go zones");
  assert.deepEqual(outcome, {
    ok: false, message: "Not applied: give at least three vertices. The previous set of no-go zones is kept.", reason: "give at least three vertices",
  });
  assert.equal(client.seen.length, 0);
});

test("an edit may return a new spec instead of changing its copy", async () => {
  const { store } = startedStore();
  const outcome = await store.commit((s) => ({ ...s, base: "dse" }));
  assert.equal(outcome.ok, true);
  assert.equal(store.state.session?.spec.base, "dse");
});

test("commits run in turn: the second starts from the spec the first left", async () => {
  const { store, client } = startedStore();
  const first = store.commit(horizon(48));
  const second = store.commit((s) => { s.mission.clock.output_dt_s = 600; });
  assert.deepEqual(await Promise.all([first, second]), [{ ok: true }, { ok: true }]);
  assert.deepEqual(client.seen.map((r) => r.op), ["build", "plan", "build", "plan"]);
  assert.equal(client.seen[2].spec.mission.clock.horizon_s, 48 * 3600);
  const spec = store.state.session?.spec;
  assert.equal(spec?.mission.clock.horizon_s, 48 * 3600);
  assert.equal(spec?.mission.clock.output_dt_s, 600);
});

test("a refused commit does not stop the next one", async () => {
  const { store } = startedStore();
  const refused = store.commit(horizon(12));
  const accepted = store.commit(horizon(50));
  assert.equal((await refused).ok, false);
  assert.equal((await accepted).ok, true);
  assert.equal(store.state.session?.spec.mission.clock.horizon_s, 50 * 3600);
});

test("listeners hear progress, its end, then the spec, in the order they subscribed", async () => {
  const { store } = startedStore();
  /** @type {string[]} */
  const heard = [];
  store.subscribe((change, st) => heard.push(`a:${change}:${change === "progress" ? st.progress?.stage ?? "none" : st.session?.spec.mission.clock.horizon_s}`));
  store.subscribe((change) => heard.push(`b:${change}`));
  await store.commit(horizon(48));
  assert.deepEqual(heard, [
    "a:progress:build", "b:progress", "a:progress:plan", "b:progress", "a:progress:none", "b:progress",
    `a:spec:${48 * 3600}`, "b:spec",
  ]);
});

test("a refused commit notifies its progress and a refusal, never a spec change", async () => {
  const { store } = startedStore();
  /** @type {string[]} */
  const heard = [];
  store.subscribe((change) => heard.push(change));
  await store.commit(horizon(12));
  assert.deepEqual(heard, ["progress", "refused", "progress"]);
});

test("an unsubscribed listener hears nothing more, and one dropped mid-notification is skipped", async () => {
  const { store } = startedStore();
  /** @type {string[]} */
  const heard = [];
  /** @type {() => void} */
  let offB = () => {};
  const offA = store.subscribe((change) => { heard.push(`a:${change}`); offB(); });
  offB = store.subscribe((change) => heard.push(`b:${change}`));
  store.set({ tab: "routes" }, "tab");
  assert.deepEqual(heard, ["a:tab"], "b unsubscribed by a before its turn");
  offA();
  store.set({ tab: "mission" }, "tab");
  assert.deepEqual(heard, ["a:tab"]);
  assert.equal(store.state.tab, "mission");
});

test("set without a change updates the state silently; changed notifies an edit in place", () => {
  const { store } = startedStore();
  /** @type {string[]} */
  const heard = [];
  store.subscribe((change) => heard.push(change));
  store.set({ tab: "validate" });
  assert.equal(store.state.tab, "validate");
  store.state.session?.kept.push({ name: "A", route: CSF.route, source: "direct", waypoints: 1, sha: "x", skill: null, distance: null });
  store.changed("session");
  assert.deepEqual(heard, ["session"]);
});

test("the store starts no worker and needs no DOM: it runs here, under node", () => {
  assert.equal(typeof globalThis.document, "undefined");
  const store = createStore({ client: /** @type {any} */ ({ request: async () => { throw new Error("not called"); }, cancel() {} }) });
  assert.equal(store.state.session, null);
  assert.throws(() => store.specText(), /the session has not started/);
});
