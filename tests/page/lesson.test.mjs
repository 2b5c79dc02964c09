// Lessons (web/app/lesson.js) under node's test runner: conditions evaluated against fake
// contexts (the last run's metrics, the spec, the runs and the tabs), malformed lessons
// refused with the exact path of the problem, where a student is and what "Check my work"
// says, lesson links, and every shipped lesson in web/lessons/: listed in the index, valid,
// naming only known metrics (types.js's `Metrics`, or the plan-versus-track metrics being
// added) and JSON pointers that resolve in the default experiment, in agreement with
// lesson.schema.json, and walkable to its end by a student on the default experiment.
import assert from "node:assert/strict";
import { readFileSync, readdirSync } from "node:fs";
import { test } from "node:test";
import {
  LessonError, MAX_LESSON_BYTES, METRICS, TABS, checkStep, contextOf, describe, evaluate, explain, goTo, lessonFromHash,
  lessonHash, parseCondition, parseIndex, parseLesson, readProgress, references, resolvePointer, startProgress, stepView,
  validateLesson,
} from "../../web/app/lesson.js";

/** @typedef {import("../../web/app/lesson.js").Context} Context */
/** @typedef {import("../../web/app/lesson.js").Lesson} Lesson */

const read = (/** @type {string} */ rel) => readFileSync(new URL(rel, import.meta.url), "utf8");
/** `glider-range spec --dive fixed`: the default CSF experiment. */
const CSF = JSON.parse(read("./csf-spec.json"));
const LESSONS = new URL("../../web/lessons/", import.meta.url);

/**
 * Fleet metrics of the default run (direct, frozen currents, fixed dive) as `glider-range
 * run --spec tests/page/csf-spec.json` gives them, with plan-versus-track values of the
 * size that run has (2.5 km off the line, 8.5 h sooner than in still water).
 */
const RUN = {
  executed_distance_km: 74.2467, through_water_distance_km: 61.4376, duration_h: 42.2167, completed: true, recovered: true,
  recovery_time_h: 42.2167, hard_violations: 0, clearance_violations: 0, waypoints_reached: 2, min_altitude_m: 5, shallow_time_h: 0,
  states: 121, dives: 171, max_sampled_depth_m: 95.5, mean_observation_depth_m: 35.97, accepted_observations: 233,
  total_observations: 253, skill: 0.1676, rmse_prior: 0.2126, rmse_post: 0.1769, lattice_points: 1267, observations_used: 233,
  obs_to_lattice_ratio: 0.1839, planned_distance_km: 74.25, max_cross_track_km: 2.48, mean_cross_track_km: 0.71,
  mean_along_track_current_mps: 0.06, mean_cross_track_current_mps: 0.05, still_water_duration_h: 50.68,
  still_water_recovery_time_h: 50.68, current_time_gain_h: 8.47,
};

/** @returns {Context} */
const ctx = (/** @type {Partial<Context>} */ over = {}) => ({ metrics: RUN, spec: CSF, runs: 1, tabsVisited: ["bathymetry"], fresh: true, ...over });
const yes = (/** @type {unknown} */ c, /** @type {Partial<Context>} */ over = {}) => evaluate(parseCondition(c), ctx(over));

/** A valid lesson with `steps` (each a check) for the refusal tests. */
const lessonWith = (/** @type {unknown[]} */ checks) => ({
  format: "glider-range-lesson/1", id: "t", title: "T", summary: "S", level: "beginner",
  steps: checks.map((check, i) => ({ title: `step ${i + 1}`, text: "Do it.", tab: "simulate", ...(check === undefined ? {} : { check }) })),
});
/** Asserts that `value` is refused with exactly `message` (path first). */
function refused(/** @type {unknown} */ value, /** @type {string} */ message) {
  assert.throws(() => (typeof value === "string" ? parseLesson(value) : validateLesson(value)), (e) => {
    assert.ok(e instanceof LessonError);
    assert.equal(e.message, message);
    assert.equal(e.path, message.slice(0, message.indexOf(": ")));
    return true;
  });
}

test("metric tests compare the last run's fleet metrics", () => {
  assert.equal(yes({ metric: "max_cross_track_km", above: 1 }), true);
  assert.equal(yes({ metric: "max_cross_track_km", above: 2.48 }), false);
  assert.equal(yes({ metric: "max_cross_track_km", at_least: 2.48 }), true);
  assert.equal(yes({ metric: "current_time_gain_h", below: 0 }), false);
  assert.equal(yes({ metric: "skill", at_most: 0.1676 }), true);
  assert.equal(yes({ metric: "hard_violations", equals: 0 }), true);
  assert.equal(yes({ metric: "recovered", equals: true }), true);
  assert.equal(yes({ metric: "recovered", equals: false }), false);
  // A missing value (a run without science, or a still-water run never recovered) meets
  // no comparison, only `exists: false`.
  const noScience = { metrics: { ...RUN, skill: null, current_time_gain_h: null } };
  assert.equal(yes({ metric: "skill", below: 1 }, noScience), false);
  assert.equal(yes({ metric: "skill", exists: false }, noScience), true);
  assert.equal(yes({ metric: "current_time_gain_h", exists: true }, noScience), false);
  assert.equal(yes({ metric: "pump_work_j", exists: false }), true, "absent on the kinematic tier");
  // Before any run every metric test fails, `exists: false` included.
  assert.equal(yes({ metric: "skill", exists: false }, { metrics: null }), false);
});

test("spec tests read the experiment by JSON pointer", () => {
  assert.equal(yes({ spec: "/currents/source", equals: "frozen" }), true);
  assert.equal(yes({ spec: "/currents/source", equals: "off" }), false);
  assert.equal(yes({ spec: "/mission/fleet/0/dive/target_depth_m", at_least: 100 }), true);
  assert.equal(yes({ spec: "/mission/fleet/0/dive/name", one_of: ["shallow", "deep"] }), false);
  assert.equal(yes({ spec: "/mission/fleet/0/dive/name", one_of: ["fixed", "deep"] }), true);
  assert.equal(yes({ spec: "/mission/fleet/1", exists: false }), true, "one glider: no second");
  assert.equal(yes({ spec: "/currents/field", exists: true }), false);
  assert.equal(yes({ spec: "/currents/field/u_mps", equals: 0.2 }), false, "through a missing object");
  assert.equal(yes({ spec: "/route/planner", above: 1 }), false, "a string is not above a number");
  assert.deepEqual(resolvePointer({ "a/b": { "~": [7] } }, "/a~1b/~0/0"), { found: true, value: 7 });
  assert.deepEqual(resolvePointer([1, 2], "/2"), { found: false });
  assert.deepEqual(resolvePointer([1, 2], "/01"), { found: false });
  assert.deepEqual(resolvePointer(CSF, "/mission/fleet/0/vehicle/speed_mps"), { found: true, value: 0.42 });
});

test("runs, tabs, fresh, and all/any/not combine", () => {
  assert.equal(yes({ runs: { at_least: 2 } }), false);
  assert.equal(yes({ runs: { at_least: 2 } }, { runs: 2 }), true);
  assert.equal(yes({ runs: { equals: 0 } }, { runs: 0, metrics: null }), true);
  assert.equal(yes({ tab: "validate" }), false);
  assert.equal(yes({ tab: "validate" }, { tabsVisited: ["bathymetry", "validate"] }), true);
  assert.equal(yes({ fresh: true }), true);
  assert.equal(yes({ fresh: true }, { fresh: false }), false);
  assert.equal(yes({ fresh: false }, { fresh: false }), true);
  assert.equal(yes({ fresh: true }, { metrics: null, fresh: false }), false, "no run is no fresh run");
  const both = { all: [{ spec: "/currents/source", equals: "off" }, { metric: "max_cross_track_km", below: 0.5 }] };
  assert.equal(yes(both), false);
  assert.equal(yes(both, { spec: { ...CSF, currents: { source: "off" } }, metrics: { ...RUN, max_cross_track_km: 0.02 } }), true);
  assert.equal(yes({ any: [{ tab: "routes" }, { runs: { at_least: 1 } }] }), true);
  assert.equal(yes({ any: [{ tab: "routes" }, { runs: { at_least: 3 } }] }), false);
  assert.equal(yes({ not: { spec: "/route/planner", equals: "direct" } }), false);
  assert.equal(yes({ not: { not: { tab: "bathymetry" } } }), true);
});

test("an unmet check says what is missing, in words", () => {
  const c = parseCondition({ all: [
    { tab: "validate" }, { metric: "skill", above: 0.2 }, { spec: "/currents/source", equals: "off" },
    { runs: { at_least: 2 } }, { metric: "max_cross_track_km", below: 0.5 },
  ] });
  assert.deepEqual(explain(c, ctx()), [
    "you have not opened the Validate tab yet",
    "the last run's skill S_rec is 0.1676; this step needs it above 0.2",
    'the experiment\'s /currents/source is "frozen"; this step needs /currents/source to be "off"',
    "you have made 1 run since the lesson started; this step needs at least 2 runs",
    "the last run's largest cross-track distance is 2.48 km; this step needs it below 0.5 km",
  ]);
  // Without a run, both metric tests give one reason.
  assert.deepEqual(explain(c, ctx({ metrics: null, runs: 0 })), [
    "you have not opened the Validate tab yet", "there is no run yet: run the mission in the Simulate tab",
    'the experiment\'s /currents/source is "frozen"; this step needs /currents/source to be "off"',
    "you have made 0 runs since the lesson started; this step needs at least 2 runs",
  ]);
  assert.deepEqual(explain(parseCondition({ fresh: true }), ctx({ fresh: false })), ["the experiment has changed since the last run: run it again in the Simulate tab"]);
  assert.deepEqual(explain(parseCondition({ any: [{ tab: "routes" }, { metric: "dives", above: 200 }] }), ctx()),
    ["one of these is needed: the Routes tab opened; or dives above 200 in the last run"]);
  assert.deepEqual(explain(parseCondition({ metric: "skill", above: 0.1 }), ctx()), []);
  assert.equal(describe(parseCondition({ not: { spec: "/mission/fleet/0/dive/name", one_of: ["fixed", "deep"] } })),
    'not (/mission/fleet/0/dive/name to be one of "fixed", "deep")');
});

test("malformed lessons are refused with the path of the problem", () => {
  refused(lessonWith([undefined, { tab: "currents" }, { all: [{ metric: "skill", above: 0.2 }, { metric: "skill", greater: 0.2 }] }]),
    'steps[2].check.all[1]: unknown op "greater" (ops: equals, one_of, at_least, at_most, above, below, exists)');
  refused({ ...lessonWith([undefined]), colour: "red" },
    'lesson: unknown key "colour" (allowed: $schema, format, id, title, summary, level, author, steps)');
  refused({ ...lessonWith([undefined]), format: "glider-range-lesson/2" }, 'format: must be "glider-range-lesson/1", not "glider-range-lesson/2"');
  refused({ ...lessonWith([undefined]), id: "My Lesson" }, 'id: must be lower-case letters, digits and hyphens (at most 64), not "My Lesson"');
  refused({ ...lessonWith([undefined]), level: "easy" }, 'level: must be one of beginner, intermediate, advanced, not "easy"');
  refused({ ...lessonWith([]) }, "steps: must be an array of 1 to 50 steps");
  const html = lessonWith([undefined]);
  Object.assign(html.steps[0], { html: "<b>hi</b>" });
  refused(html, 'steps[0]: unknown key "html" (allowed: title, text, tab, hints, check, success)');
  const untitled = lessonWith([undefined]);
  Object.assign(untitled.steps[0], { title: 3 });
  refused(untitled, "steps[0].title: must be a string, not a number");
  const badTab = lessonWith([undefined]);
  Object.assign(badTab.steps[0], { tab: "map" });
  refused(badTab, 'steps[0].tab: unknown tab "map" (tabs: bathymetry, currents, science, segments, routes, mission, simulate, validate, files)');
  const badHint = lessonWith([undefined]);
  Object.assign(badHint.steps[0], { hints: ["ok", ""] });
  refused(badHint, "steps[0].hints[1]: must not be empty");
  refused(lessonWith([{ metric: "speed", above: 1 }]), 'steps[0].check.metric: unknown metric "speed"');
  refused(lessonWith([{ metric: "recovered", at_least: 1 }]), "steps[0].check.at_least: does not apply here (ops: equals, exists)");
  refused(lessonWith([{ metric: "skill", above: "0.2" }]), "steps[0].check.above: must be a number, not a string");
  refused(lessonWith([{ metric: "skill", above: 0.2, below: 0.5 }]), 'steps[0].check: needs exactly one op besides "metric", not 2');
  refused(lessonWith([{ metric: "skill" }]), 'steps[0].check: needs exactly one op besides "metric", not 0');
  refused(lessonWith([{ spec: "currents/source", equals: "off" }]), 'steps[0].check.spec: must be a JSON pointer such as "/currents/source", not "currents/source"');
  refused(lessonWith([{ spec: "/currents", equals: { source: "off" } }]), "steps[0].check.equals: compares a string, number, boolean or null, not an object");
  refused(lessonWith([{ spec: "/currents/source", one_of: [] }]), "steps[0].check.one_of: must be a non-empty array of strings, numbers, booleans or null");
  refused(lessonWith([{ runs: { at_least: -1 } }]), "steps[0].check.runs.at_least: must be a whole number of runs, not -1");
  refused(lessonWith([{ runs: { exists: true } }]), "steps[0].check.runs.exists: does not apply here (ops: equals, at_least, at_most, above, below)");
  refused(lessonWith([{ runs: 2 }]), 'steps[0].check.runs: must be an object such as {"at_least": 1}, not a number');
  refused(lessonWith([{ tab: "validate", fresh: true }]), 'steps[0].check: unknown key "fresh" (allowed: tab)');
  refused(lessonWith([{ fresh: "yes" }]), "steps[0].check.fresh: must be true or false, not a string");
  refused(lessonWith([{ any: [] }]), "steps[0].check.any: must be a non-empty array of conditions, not an array");
  refused(lessonWith([{ all: [{ script: "alert(1)" }] }]), 'steps[0].check.all[0]: unknown condition "script" (kinds: all, any, not, metric, spec, runs, tab, fresh)');
  refused(lessonWith([{}]), "steps[0].check: an empty condition (kinds: all, any, not, metric, spec, runs, tab, fresh)");
  refused(lessonWith([[{ tab: "routes" }]]), "steps[0].check: a condition is an object, not an array");
  // The JSON error is the platform's own words.
  const jsonError = (() => { try { JSON.parse('{"format": '); return ""; } catch (e) { return /** @type {Error} */ (e).message; } })();
  refused('{"format": ', `lesson: not JSON (${jsonError})`);
  refused("[]", "lesson: must be a JSON object, not an array");
});

test("nesting deeper than 8 levels and files over 64 KiB are refused", () => {
  /** @type {unknown} */
  let deep = { tab: "routes" };
  for (let i = 0; i < 7; i++) deep = { not: deep };
  assert.doesNotThrow(() => validateLesson(lessonWith([deep])), "8 levels are allowed");
  refused(lessonWith([{ not: deep }]), `steps[0].check${".not".repeat(8)}: nested deeper than 8 levels`);
  refused(lessonWith([{ all: [{ any: [{ not: { not: { not: { not: { not: { all: [{ tab: "routes" }] } } } } } }] }] }]),
    "steps[0].check.all[0].any[0].not.not.not.not.not.all[0]: nested deeper than 8 levels");
  const big = lessonWith([undefined]);
  big.steps = Array.from({ length: 20 }, (_, i) => ({ title: `step ${i}`, text: "x".repeat(3500), tab: "simulate" }));
  const text = JSON.stringify(big);
  assert.ok(text.length > MAX_LESSON_BYTES);
  refused(text, `lesson: the file is ${text.length} bytes; a lesson may be at most 65536 bytes (64 KiB)`);
  // The limit is on UTF-8 bytes, not characters.
  const accents = lessonWith([undefined]);
  accents.steps = Array.from({ length: 10 }, () => ({ title: "é", text: "é".repeat(3400), tab: "simulate" }));
  const t2 = JSON.stringify(accents);
  assert.ok(t2.length < MAX_LESSON_BYTES && new TextEncoder().encode(t2).length > MAX_LESSON_BYTES);
  assert.throws(() => parseLesson(t2), /the file is \d+ bytes/);
});

test("where a student is: the counter, Next after a passed check, and saved progress", () => {
  const lesson = validateLesson(lessonWith([undefined, { runs: { at_least: 1 } }, { tab: "validate" }, { metric: "skill", above: 0.2 }, undefined]));
  let p = startProgress(3, "bathymetry");
  let v = stepView(lesson, p);
  assert.equal(v.counter, "Step 1 of 5");
  assert.equal(v.canAdvance, true, "a step without a check is open");
  p = goTo(lesson, p, 1);
  v = stepView(lesson, p);
  assert.deepEqual([v.counter, v.canAdvance, v.isLast], ["Step 2 of 5", false, false]);
  // Three runs were in the session when the lesson started: they do not count.
  const session = { spec: CSF, runs: [{}, {}, {}], last: { metrics: RUN, spec: structuredClone(CSF) } };
  let out = checkStep(lesson, p, contextOf(session, p));
  assert.deepEqual([out.ok, out.reasons], [false, ["you have made 0 runs since the lesson started; this step needs at least 1 run"]]);
  assert.equal(stepView(lesson, out.progress).canAdvance, false);
  session.runs.push({});
  out = checkStep(lesson, p, contextOf(session, p));
  assert.equal(out.ok, true);
  assert.equal(stepView(lesson, out.progress).canAdvance, true);
  assert.equal(stepView(lesson, goTo(lesson, out.progress, 2)).canAdvance, false, "the next step has its own check");
  assert.equal(stepView(lesson, goTo(lesson, goTo(lesson, out.progress, 2), 1)).passed, true, "a passed step stays passed");
  assert.equal(stepView(lesson, goTo(lesson, p, 99)).counter, "Step 5 of 5");
  assert.equal(stepView(lesson, goTo(lesson, p, 99)).isLast, true);
  // Fresh: the last run is of the spec as it is now.
  assert.equal(contextOf(session, p).fresh, true);
  assert.equal(contextOf({ ...session, spec: { ...CSF, currents: { source: "off" } } }, p).fresh, false);
  assert.equal(contextOf({ spec: CSF, runs: [] }, p).metrics, null);
  // Saved progress is checked against the lesson; anything odd starts over.
  assert.deepEqual(readProgress(JSON.parse(JSON.stringify(out.progress)), lesson), out.progress);
  for (const bad of [null, "x", { ...out.progress, step: 5 }, { ...out.progress, passed: [9] }, { ...out.progress, tabs: ["nowhere"] },
    { ...out.progress, runsAtStart: -1 }, { ...out.progress, hints: 0.5 }]) {
    assert.equal(readProgress(bad, lesson), null, JSON.stringify(bad));
  }
});

test("lesson links: a built-in by id, any other lesson as base64url of its JSON", () => {
  const text = JSON.stringify({ ...lessonWith([undefined]), title: "Corrientes — zona de exclusión" });
  const hash = lessonHash({ text });
  assert.match(hash, /^#lesson=[A-Za-z0-9_-]+$/);
  assert.equal(Buffer.from(hash.slice(8), "base64url").toString("utf8"), text);
  assert.deepEqual(lessonFromHash(hash, []), { text });
  assert.equal(parseLesson(/** @type {{text: string}} */ (lessonFromHash(hash, [])).text).title, "Corrientes — zona de exclusión");
  assert.equal(lessonHash({ id: "sampling-a-front" }), "#lesson=sampling-a-front");
  assert.deepEqual(lessonFromHash("#lesson=sampling-a-front", ["sampling-a-front"]), { id: "sampling-a-front" });
  for (const other of ["", "#", "#spec=abc", "#lessons=x"]) assert.equal(lessonFromHash(other, []), null);
  assert.throws(() => lessonFromHash("#lesson=sampling-a-frnt", ["sampling-a-front"]),
    { message: 'link: there is no built-in lesson "sampling-a-frnt" (built-in: sampling-a-front)' });
  assert.throws(() => lessonFromHash("#lesson=has spaces", []), { message: "link: the link's #lesson is damaged (it is not base64url)" });
  assert.throws(() => lessonFromHash(`#lesson=${Buffer.from("not a lesson").toString("base64url")}`, []), { message: "link: the link's #lesson is damaged" });
  // A linked lesson is data like any other: it is refused the same way.
  assert.throws(() => parseLesson(/** @type {{text: string}} */ (lessonFromHash(lessonHash({ text: '{"format": "x"}' }), [])).text), { name: "LessonError", message: /^format: must be/ });
});

// ---- The shipped lessons ----

/** The metric names of types.js's `Metrics` typedef, with their declared types. */
function typedMetrics() {
  const src = read("../../web/app/types.js");
  const block = src.slice(src.indexOf("@typedef {object} Metrics"), src.indexOf("*/", src.indexOf("@typedef {object} Metrics")));
  return new Map([...block.matchAll(/@property \{([^}]+)\} \[?(\w+)\]?/g)].map((m) => [m[2], m[1]]));
}
/** Plan-versus-track metrics the core is gaining (glider_core `PlanTrackMetrics`); drop from here once types.js lists them. */
const COMING = ["planned_distance_km", "max_cross_track_km", "mean_cross_track_km", "mean_along_track_current_mps",
  "mean_cross_track_current_mps", "still_water_duration_h", "still_water_recovery_time_h", "current_time_gain_h"];

const index = parseIndex(readFileSync(new URL("index.json", LESSONS), "utf8"));
/** @type {[string, Lesson][]} */
const shipped = index.map((id) => [id, parseLesson(readFileSync(new URL(`${id}.json`, LESSONS), "utf8"))]);

test("every lesson file is listed in the index, and every listed one parses under its own id", () => {
  const files = readdirSync(LESSONS).filter((f) => f.endsWith(".json") && f !== "index.json" && f !== "lesson.schema.json");
  assert.deepEqual(files.map((f) => f.replace(/\.json$/, "")).sort(), [...index].sort());
  assert.ok(index.length >= 3);
  for (const [id, lesson] of shipped) assert.equal(lesson.id, id);
});

test("every metric the lesson list knows is a run metric, of the kind types.js declares", () => {
  const typed = typedMetrics();
  assert.ok(typed.has("skill") && typed.has("recovered"), "types.js's Metrics was read");
  for (const [name, m] of Object.entries(METRICS)) {
    if (!typed.has(name)) { assert.ok(COMING.includes(name), `${name} is neither in types.js's Metrics nor a coming metric`); continue; }
    assert.equal(/boolean/.test(String(typed.get(name))), m.kind === "boolean", `${name}: ${typed.get(name)} vs ${m.kind}`);
  }
  for (const name of typed.keys()) assert.ok(name in METRICS, `types.js's metric ${name} is missing from lesson.js's METRICS`);
});

test("the shipped lessons name only known metrics and pointers that resolve in the default experiment", () => {
  for (const [id, lesson] of shipped) {
    const refs = references(lesson);
    assert.ok(refs.metrics.length && refs.pointers.length, id);
    for (const { name, path } of refs.metrics) assert.ok(name in METRICS, `${id} ${path}: ${name}`);
    for (const { pointer, path } of refs.pointers) assert.ok(resolvePointer(CSF, pointer).found, `${id} ${path}: ${pointer} is not in csf-spec.json`);
    for (const s of lesson.steps) assert.ok(TABS.includes(s.tab));
    assert.ok(lesson.steps[lesson.steps.length - 1].check, `${id}: the last step has a check`);
  }
});

test("lesson.schema.json says what the validator accepts", () => {
  const schema = JSON.parse(readFileSync(new URL("lesson.schema.json", LESSONS), "utf8"));
  assert.deepEqual(Object.keys(schema.properties), ["$schema", "format", "id", "title", "summary", "level", "author", "steps"]);
  assert.deepEqual(Object.keys(schema.definitions.Step.properties), ["title", "text", "tab", "hints", "check", "success"]);
  assert.deepEqual(schema.definitions.Tab.enum, TABS);
  assert.deepEqual(schema.definitions.MetricTest.properties.metric.enum, Object.keys(METRICS));
  assert.deepEqual(Object.keys(schema.definitions.SpecTest.properties).slice(1), ["equals", "one_of", "at_least", "at_most", "above", "below", "exists"]);
  for (const [id] of shipped) assert.equal(JSON.parse(readFileSync(new URL(`${id}.json`, LESSONS), "utf8")).$schema, "lesson.schema.json");
});

/**
 * Walks `lesson` as a student on the default experiment: after each step's action its check
 * must pass, and before it fail (so it tests the action), except on the steps in
 * `holdsBefore` (already so in the default, or done by the step before).
 * @param {Lesson} lesson
 * @param {((s: {spec: any, runs: number, tabs: string[], metrics: any, runSpec: any}) => void)[]} actions  one per step
 * @param {number[]} holdsBefore
 */
function walk(lesson, actions, holdsBefore) {
  const s = { spec: structuredClone(CSF), runs: 0, tabs: ["bathymetry"], metrics: /** @type {any} */ (null), runSpec: /** @type {any} */ (null) };
  const context = () => ({ metrics: s.metrics, spec: s.spec, runs: s.runs, tabsVisited: s.tabs, fresh: JSON.stringify(s.runSpec) === JSON.stringify(s.spec) });
  assert.equal(actions.length, lesson.steps.length);
  lesson.steps.forEach((step, i) => {
    if (step.check) {
      assert.equal(explain(step.check, context()).length === 0, holdsBefore.includes(i), `step ${i + 1} “${step.title}” before the student acts`);
    }
    actions[i](s);
    if (!s.tabs.includes(step.tab)) s.tabs.push(step.tab);
    if (step.check) assert.deepEqual(explain(step.check, context()), [], `step ${i + 1} “${step.title}”`);
  });
}
const fly = (/** @type {any} */ s, /** @type {object} */ metrics) => { s.runs += 1; s.runSpec = structuredClone(s.spec); s.metrics = { ...RUN, ...metrics }; };
const lessonNamed = (/** @type {string} */ id) => /** @type {Lesson} */ (shipped.find(([x]) => x === id)?.[1]);

test("“What currents do to a straight route” can be walked to its end on the default experiment", () => {
  walk(lessonNamed("currents-and-a-straight-route"), [
    () => {},
    (s) => { s.tabs.push("currents"); },
    // Already direct in the default: the check holds at once, so only "after" is tested.
    () => {},
    (s) => fly(s, {}),
    (s) => { s.tabs.push("validate"); },
    (s) => { s.spec.currents = { source: "off" }; },
    // Measured: 73.7 km, 50.7 h, 0.02 km off the line in still water.
    (s) => fly(s, { duration_h: 50.68, max_cross_track_km: 0.02, mean_cross_track_km: 0.01, current_time_gain_h: 0 }),
    (s) => { s.spec.currents = { source: "frozen" }; },
  ], [2]);
});

test("“Choosing where to sample across a front” can be walked to its end on the default experiment", () => {
  walk(lessonNamed("sampling-a-front"), [
    (s) => { s.tabs.push("science"); },
    (s) => fly(s, {}),
    (s) => {
      s.tabs.push("routes");
      s.spec.route = { source: "plan", plan: { plans: [{ glider_id: "g1", waypoints: [], provenance: { planner: "manual", version: "page", seed: 0, params: null } }] } };
    },
    // The hint's route (-87.30 29.70, -87.60 29.60) as `glider-range run --spec` flies it.
    (s) => fly(s, { duration_h: 46.49, executed_distance_km: 84.43, accepted_observations: 246, skill: 0.401 }),
    () => {},
    (s) => { s.spec.route = { source: "planner", planner: "science-astar", seed: 1 }; fly(s, { duration_h: 45.25, skill: 0.243 }); },
  ], [4]);
});

test("“Shallow dives or deep dives?” can be walked to its end on the default experiment", () => {
  const dive = (/** @type {any} */ s, /** @type {string} */ name, /** @type {number} */ depth) => {
    s.spec.mission.fleet[0].dive = { ...s.spec.mission.fleet[0].dive, name, target_depth_m: depth };
  };
  walk(lessonNamed("shallow-or-deep-dives"), [
    (s) => { s.tabs.push("mission"); },
    (s) => dive(s, "shallow", 40),
    (s) => fly(s, { dives: 268, max_sampled_depth_m: 36, skill: 0.184 }),
    (s) => dive(s, "deep", 200),
    (s) => fly(s, { dives: 167, max_sampled_depth_m: 166.7, skill: 0.168 }),
    (s) => { s.tabs.push("validate"); dive(s, "fixed", 100); },
  ], []);
});

test("docs/lessons.md's worked example is a valid lesson a student can finish", () => {
  const doc = read("../../docs/lessons.md");
  const from = doc.indexOf("## A worked example");
  const block = /```json\n([\s\S]*?)\n```/.exec(doc.slice(from));
  assert.ok(from > 0 && block, "the worked example's JSON block");
  const lesson = parseLesson(block[1]);
  for (const { pointer } of references(lesson).pointers) assert.ok(resolvePointer(CSF, pointer).found, pointer);
  const speed = (/** @type {any} */ s, /** @type {number} */ v) => { s.spec.mission.fleet[0].vehicle.speed_mps = v; };
  // `glider-range run` on the default spec at 0.5 m/s: recovered after 36.45 h.
  walk(lesson, [(s) => speed(s, 0.5), (s) => fly(s, { duration_h: 36.45, recovery_time_h: 36.45 }), (s) => { s.tabs.push("validate"); speed(s, 0.42); }], []);
});
