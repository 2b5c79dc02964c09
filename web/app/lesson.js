// Guided lessons as declarative files (`glider-range-lesson/1`, docs/lessons.md): the strict
// parser, the evaluator of a step's check, which step a student is on, and the lesson link
// (`#lesson=<built-in id>` or `#lesson=<base64url of the JSON>`). Pure — no DOM, no fetch,
// no store — so node's test runner checks it and lessonpanel.js only renders what it says.
//
// Why data and why strict: anyone can write a lesson and send it as a link, so a lesson must
// be unable to run anything. Its words are shown with textContent only; its checks are a
// closed language of conditions on the last run's metrics, the spec, the runs and the tabs;
// and everything else (an unknown key or op, a wrong type, nesting deeper than 8, a file
// over 64 KiB) is refused with the path of the problem, so the teacher sees what to fix.
// Lessons only read: nothing here edits a spec, and progress lives outside the session.

export const LESSON_FORMAT = "glider-range-lesson/1";
export const INDEX_FORMAT = "glider-range-lesson-index/1";
export const MAX_LESSON_BYTES = 64 * 1024;
/** Deepest nesting of a check: `{"all": [{"not": …}]}` is depth 2. */
export const MAX_DEPTH = 8;
/** The page's tabs, as the store names them (`state.tab`). */
export const TABS = ["bathymetry", "currents", "science", "segments", "routes", "mission", "simulate", "validate", "files"];
/** What the tab strip calls each tab, for the panel's words. */
export const TAB_LABELS = /** @type {Record<string, string>} */ ({
  bathymetry: "Bathymetry", currents: "Currents", science: "Science", segments: "Segments", routes: "Routes",
  mission: "Mission", simulate: "Simulate", validate: "Validate", files: "Inspect files",
});
export const LEVELS = ["beginner", "intermediate", "advanced"];

/**
 * The fleet metrics of a run a check may name (`Metrics` in types.js, mirroring the core's
 * `Metrics`): kind, what a student reads in the Validate tab, unit. A lesson naming any
 * other metric is refused when it is read, not when a student reaches the step.
 * @type {Record<string, {kind: "number" | "boolean", label: string, unit: string}>}
 */
export const METRICS = Object.fromEntries(/** @type {[string, "number" | "boolean", string, string][]} */ ([
  ["executed_distance_km", "number", "executed distance", "km"],
  ["through_water_distance_km", "number", "through-water distance", "km"],
  ["planned_distance_km", "number", "planned distance", "km"],
  ["duration_h", "number", "mission duration", "h"],
  ["completed", "boolean", "completed", ""],
  ["recovered", "boolean", "recovered", ""],
  ["recovery_time_h", "number", "recovery time", "h"],
  ["hard_violations", "number", "hard violations", ""],
  ["clearance_violations", "number", "clearance violations", ""],
  ["waypoints_reached", "number", "waypoints reached", ""],
  ["min_altitude_m", "number", "min altitude", "m"],
  ["shallow_time_h", "number", "time in shallow water", "h"],
  ["states", "number", "states", ""],
  ["max_cross_track_km", "number", "largest cross-track distance", "km"],
  ["mean_cross_track_km", "number", "mean cross-track distance", "km"],
  ["mean_along_track_current_mps", "number", "mean along-track current", "m/s"],
  ["mean_cross_track_current_mps", "number", "mean cross-track current", "m/s"],
  ["still_water_duration_h", "number", "duration in still water", "h"],
  ["still_water_recovery_time_h", "number", "recovery time in still water", "h"],
  ["current_time_gain_h", "number", "time gained from the currents", "h"],
  ["dives", "number", "dives", ""],
  ["max_sampled_depth_m", "number", "max sampled depth", "m"],
  ["mean_observation_depth_m", "number", "mean observation depth", "m"],
  ["accepted_observations", "number", "accepted observations", ""],
  ["total_observations", "number", "observations", ""],
  ["pump_work_j", "number", "pump work", "J"],
  ["skill", "number", "skill S_rec", ""],
  ["rmse_prior", "number", "RMSE of the prior", ""],
  ["rmse_post", "number", "RMSE after the observations", ""],
  ["lattice_points", "number", "lattice points", ""],
  ["observations_used", "number", "observations used", ""],
  ["obs_to_lattice_ratio", "number", "observations per lattice point", ""],
]).map(([name, kind, label, unit]) => [name, { kind, label, unit }]));

/** Comparisons a `metric` or `spec` test may make, and `runs` (counts: no `one_of`, no `exists`). */
export const OPS = ["equals", "one_of", "at_least", "at_most", "above", "below", "exists"];
const NUMERIC_OPS = ["at_least", "at_most", "above", "below"];
const COUNT_OPS = ["equals", "at_least", "at_most", "above", "below"];
const KINDS = ["all", "any", "not", "metric", "spec", "runs", "tab", "fresh"];
const LESSON_KEYS = ["$schema", "format", "id", "title", "summary", "level", "author", "steps"];
const STEP_KEYS = ["title", "text", "tab", "hints", "check", "success"];

/**
 * @typedef {"equals" | "one_of" | "at_least" | "at_most" | "above" | "below" | "exists"} Op
 * @typedef {{all: Condition[]} | {any: Condition[]} | {not: Condition}
 *   | ({metric: string} & {[op in Op]?: unknown}) | ({spec: string} & {[op in Op]?: unknown})
 *   | {runs: {[op in Op]?: number}} | {tab: string} | {fresh: boolean}} Condition
 *   A check, as written in the file (docs/lessons.md); only `parseCondition` makes one.
 * @typedef {object} Step
 * @property {string} title
 * @property {string | string[]} text  one paragraph, or several
 * @property {string} tab  where the step happens (`TABS`)
 * @property {string[]} [hints]  shown one at a time on request
 * @property {Condition} [check]  what "Check my work" evaluates; without one, Next is open
 * @property {string} [success]  shown when the check passes
 * @typedef {object} Lesson
 * @property {string} format
 * @property {string} id
 * @property {string} title
 * @property {string} summary
 * @property {string} level
 * @property {string} [author]
 * @property {Step[]} steps
 * @typedef {object} Context  what a check is evaluated against (lessonpanel.js builds it from the store)
 * @property {Record<string, unknown> | null} metrics  the last run's fleet metrics; null before a run
 * @property {unknown} spec  the experiment as it is now
 * @property {number} runs  runs made since the lesson started
 * @property {string[]} tabsVisited  tabs opened since the lesson started, the open one included
 * @property {boolean} [fresh]  the last run was made of the experiment as it is now
 * @typedef {object} Progress  where a student is (display state: localStorage, never a spec)
 * @property {number} step  index of the step shown
 * @property {number[]} passed  indices of the steps whose check has passed
 * @property {number} hints  hints shown on the step shown
 * @property {number} runsAtStart  the session's runs when the lesson started
 * @property {string[]} tabs  tabs opened since the lesson started
 */

/** A lesson refused: `path` says where (`steps[2].check.all[1]`), the message says what. */
export class LessonError extends Error {
  /** @param {string} path @param {string} what */
  constructor(path, what) {
    super(`${path}: ${what}`);
    this.name = "LessonError";
    this.path = path;
  }
}

const isObject = (/** @type {unknown} */ v) => typeof v === "object" && v !== null && !Array.isArray(v);
const typeName = (/** @type {unknown} */ v) =>
  (v === null ? "null" : v === undefined ? "missing" : Array.isArray(v) ? "an array" : typeof v === "object" ? "an object" : `a ${typeof v}`);
const quote = (/** @type {unknown} */ v) => JSON.stringify(v);

/** Refuses keys of `obj` outside `allowed`. */
function onlyKeys(/** @type {Record<string, unknown>} */ obj, /** @type {string[]} */ allowed, /** @type {string} */ path) {
  for (const k of Object.keys(obj)) if (!allowed.includes(k)) throw new LessonError(path, `unknown key ${quote(k)} (allowed: ${allowed.join(", ")})`);
}

/** A non-empty string of at most `max` characters. */
function text(/** @type {unknown} */ v, /** @type {string} */ path, max = 4000) {
  if (v === undefined) throw new LessonError(path, "is missing");
  if (typeof v !== "string") throw new LessonError(path, `must be a string, not ${typeName(v)}`);
  if (!v.trim()) throw new LessonError(path, "must not be empty");
  if (v.length > max) throw new LessonError(path, `is ${v.length} characters; at most ${max}`);
  return v;
}

function finite(/** @type {unknown} */ v, /** @type {string} */ path) {
  if (typeof v !== "number" || !Number.isFinite(v)) throw new LessonError(path, `must be a number, not ${typeName(v)}`);
  return v;
}

/** The one op key of a `metric` or `spec` test besides its subject, checked against `allowed`. */
function opOf(/** @type {Record<string, unknown>} */ c, /** @type {string} */ subject, /** @type {string[]} */ allowed, /** @type {string} */ path) {
  const ops = Object.keys(c).filter((k) => k !== subject);
  for (const k of ops) if (!OPS.includes(k)) throw new LessonError(path, `unknown op ${quote(k)} (ops: ${OPS.join(", ")})`);
  if (ops.length !== 1) throw new LessonError(path, `needs exactly one op${subject ? ` besides "${subject}"` : ""}, not ${ops.length}`);
  if (!allowed.includes(ops[0])) throw new LessonError(`${path}.${ops[0]}`, `does not apply here (ops: ${allowed.join(", ")})`);
  return /** @type {Op} */ (ops[0]);
}

/** `/a/b/0`: RFC 6901, `~0` and `~1` the only escapes; "" is the whole spec. */
function pointer(/** @type {unknown} */ v, /** @type {string} */ path) {
  if (typeof v !== "string" || (v !== "" && !v.startsWith("/")) || /~[^01]|~$/.test(v) || v.length > 200) {
    throw new LessonError(path, `must be a JSON pointer such as "/currents/source", not ${quote(v)}`);
  }
  return v;
}

const scalar = (/** @type {unknown} */ v) => v === null || ["string", "number", "boolean"].includes(typeof v);

/**
 * A check from a lesson file, validated; throws `LessonError` naming the path.
 * @param {unknown} c
 * @param {string} [path]
 * @param {number} [depth]  1 for a step's check itself
 * @returns {Condition}
 */
export function parseCondition(c, path = "check", depth = 1) {
  if (depth > MAX_DEPTH) throw new LessonError(path, `nested deeper than ${MAX_DEPTH} levels`);
  if (!isObject(c)) throw new LessonError(path, `a condition is an object, not ${typeName(c)}`);
  const obj = /** @type {Record<string, unknown>} */ (c);
  const kind = KINDS.find((k) => k in obj);
  if (!kind) {
    const first = Object.keys(obj)[0];
    throw new LessonError(path, first === undefined ? `an empty condition (kinds: ${KINDS.join(", ")})` : `unknown condition ${quote(first)} (kinds: ${KINDS.join(", ")})`);
  }
  const at = `${path}.${kind}`;
  if (kind === "all" || kind === "any") {
    onlyKeys(obj, [kind], path);
    const list = obj[kind];
    if (!Array.isArray(list) || list.length === 0) throw new LessonError(at, `must be a non-empty array of conditions, not ${typeName(list)}`);
    return /** @type {Condition} */ ({ [kind]: list.map((x, i) => parseCondition(x, `${at}[${i}]`, depth + 1)) });
  }
  if (kind === "not") {
    onlyKeys(obj, ["not"], path);
    return { not: parseCondition(obj.not, at, depth + 1) };
  }
  if (kind === "tab") {
    onlyKeys(obj, ["tab"], path);
    if (typeof obj.tab !== "string" || !TABS.includes(obj.tab)) throw new LessonError(at, `unknown tab ${quote(obj.tab)} (tabs: ${TABS.join(", ")})`);
    return { tab: obj.tab };
  }
  if (kind === "fresh") {
    onlyKeys(obj, ["fresh"], path);
    if (typeof obj.fresh !== "boolean") throw new LessonError(at, `must be true or false, not ${typeName(obj.fresh)}`);
    return { fresh: obj.fresh };
  }
  if (kind === "runs") {
    onlyKeys(obj, ["runs"], path);
    const r = obj.runs;
    if (!isObject(r)) throw new LessonError(at, `must be an object such as {"at_least": 1}, not ${typeName(r)}`);
    const op = opOf(/** @type {Record<string, unknown>} */ (r), "", COUNT_OPS, at);
    const n = /** @type {Record<string, unknown>} */ (r)[op];
    if (typeof n !== "number" || !Number.isInteger(n) || n < 0) throw new LessonError(`${at}.${op}`, `must be a whole number of runs, not ${quote(n)}`);
    return { runs: { [op]: n } };
  }
  if (kind === "metric") {
    const name = obj.metric;
    if (typeof name !== "string" || !(name in METRICS)) throw new LessonError(at, `unknown metric ${quote(name)}`);
    const boolean = METRICS[name].kind === "boolean";
    const op = opOf(obj, "metric", boolean ? ["equals", "exists"] : ["equals", ...NUMERIC_OPS, "exists"], path);
    const v = obj[op];
    if (op === "exists" || boolean) {
      if (typeof v !== "boolean") throw new LessonError(`${path}.${op}`, `must be true or false, not ${typeName(v)}`);
    } else finite(v, `${path}.${op}`);
    return { metric: name, [op]: v };
  }
  // spec
  const p = pointer(obj.spec, at);
  const op = opOf(obj, "spec", OPS, path);
  const v = obj[op];
  if (op === "exists" && typeof v !== "boolean") throw new LessonError(`${path}.${op}`, `must be true or false, not ${typeName(v)}`);
  if (NUMERIC_OPS.includes(op)) finite(v, `${path}.${op}`);
  if (op === "equals" && !scalar(v)) throw new LessonError(`${path}.${op}`, `compares a string, number, boolean or null, not ${typeName(v)}`);
  if (op === "one_of" && (!Array.isArray(v) || v.length === 0 || v.length > 50 || !v.every(scalar))) {
    throw new LessonError(`${path}.${op}`, "must be a non-empty array of strings, numbers, booleans or null");
  }
  return { spec: p, [op]: v };
}

/**
 * A lesson object (already JSON-parsed), validated; throws `LessonError` naming the path.
 * @param {unknown} value
 * @returns {Lesson}
 */
export function validateLesson(value) {
  if (!isObject(value)) throw new LessonError("lesson", `must be a JSON object, not ${typeName(value)}`);
  const l = /** @type {Record<string, unknown>} */ (value);
  onlyKeys(l, LESSON_KEYS, "lesson");
  if (l.format !== LESSON_FORMAT) throw new LessonError("format", `must be ${quote(LESSON_FORMAT)}, not ${quote(l.format)}`);
  if (typeof l.id !== "string" || !/^[a-z0-9][a-z0-9-]{0,63}$/.test(l.id)) {
    throw new LessonError("id", `must be lower-case letters, digits and hyphens (at most 64), not ${quote(l.id)}`);
  }
  if (l.level === undefined || typeof l.level !== "string" || !LEVELS.includes(l.level)) {
    throw new LessonError("level", `must be one of ${LEVELS.join(", ")}, not ${quote(l.level)}`);
  }
  if (!Array.isArray(l.steps) || l.steps.length === 0 || l.steps.length > 50) throw new LessonError("steps", "must be an array of 1 to 50 steps");
  /** @type {Lesson} */
  const lesson = {
    format: LESSON_FORMAT, id: l.id, title: text(l.title, "title", 120), summary: text(l.summary, "summary", 600), level: l.level,
    steps: l.steps.map((s, i) => step(s, `steps[${i}]`)),
  };
  if (l.$schema !== undefined) text(l.$schema, "$schema", 300);
  if (l.author !== undefined) lesson.author = text(l.author, "author", 200);
  return lesson;
}

/** @returns {Step} */
function step(/** @type {unknown} */ s, /** @type {string} */ path) {
  if (!isObject(s)) throw new LessonError(path, `a step is an object, not ${typeName(s)}`);
  const o = /** @type {Record<string, unknown>} */ (s);
  onlyKeys(o, STEP_KEYS, path);
  const body = o.text;
  if (Array.isArray(body)) {
    if (body.length === 0 || body.length > 20) throw new LessonError(`${path}.text`, "must hold 1 to 20 paragraphs");
    body.forEach((p, i) => text(p, `${path}.text[${i}]`));
  } else text(body, `${path}.text`);
  if (typeof o.tab !== "string" || !TABS.includes(o.tab)) throw new LessonError(`${path}.tab`, `unknown tab ${quote(o.tab)} (tabs: ${TABS.join(", ")})`);
  /** @type {Step} */
  const out = { title: text(o.title, `${path}.title`, 120), text: /** @type {string | string[]} */ (body), tab: o.tab };
  if (o.hints !== undefined) {
    if (!Array.isArray(o.hints) || o.hints.length > 10) throw new LessonError(`${path}.hints`, "must be an array of at most 10 hints");
    out.hints = o.hints.map((h, i) => text(h, `${path}.hints[${i}]`, 1000));
  }
  if (o.check !== undefined) out.check = parseCondition(o.check, `${path}.check`);
  if (o.success !== undefined) out.success = text(o.success, `${path}.success`, 1000);
  return out;
}

/**
 * A lesson file's text, parsed and validated; throws `LessonError` for a file over 64 KiB,
 * text that is not JSON, or anything `validateLesson` refuses.
 * @param {string} source
 * @returns {Lesson}
 */
export function parseLesson(source) {
  const bytes = new TextEncoder().encode(source).length;
  if (bytes > MAX_LESSON_BYTES) throw new LessonError("lesson", `the file is ${bytes} bytes; a lesson may be at most ${MAX_LESSON_BYTES} bytes (64 KiB)`);
  let value;
  try { value = JSON.parse(source); } catch (e) {
    throw new LessonError("lesson", `not JSON (${e instanceof Error ? e.message : e})`);
  }
  return validateLesson(value);
}

/** The built-in lessons' ids, in the chooser's order, from `web/lessons/index.json`. */
export function parseIndex(/** @type {string} */ source) {
  const v = JSON.parse(source);
  if (!isObject(v) || v.format !== INDEX_FORMAT || !Array.isArray(v.lessons) || !v.lessons.every((/** @type {unknown} */ id) => typeof id === "string" && /^[a-z0-9][a-z0-9-]{0,63}$/.test(id))) {
    throw new LessonError("index", `must be {"format": "${INDEX_FORMAT}", "lessons": [ids]}`);
  }
  return /** @type {string[]} */ (v.lessons);
}

// ---- Evaluating a check ----

/**
 * The value at `ptr` in `doc` (RFC 6901), or found: false.
 * @param {unknown} doc
 * @param {string} ptr
 * @returns {{found: boolean, value?: unknown}}
 */
export function resolvePointer(doc, ptr) {
  if (ptr === "") return { found: true, value: doc };
  let at = doc;
  for (const raw of ptr.slice(1).split("/")) {
    const key = raw.replace(/~1/g, "/").replace(/~0/g, "~");
    if (Array.isArray(at) && /^(0|[1-9]\d*)$/.test(key) && Number(key) < at.length) at = at[Number(key)];
    else if (isObject(at) && Object.prototype.hasOwnProperty.call(at, key)) at = /** @type {Record<string, unknown>} */ (at)[key];
    else return { found: false };
  }
  return { found: true, value: at };
}

/** Whether `v` passes `op` against `want` (a missing value passes only `exists: false`). */
function compare(/** @type {boolean} */ found, /** @type {unknown} */ v, /** @type {Op} */ op, /** @type {unknown} */ want) {
  const present = found && v !== null && v !== undefined;
  if (op === "exists") return present === want;
  if (!present) return false;
  if (op === "equals") return v === want;
  if (op === "one_of") return Array.isArray(want) && want.includes(v);
  if (typeof v !== "number" || typeof want !== "number") return false;
  return op === "at_least" ? v >= want : op === "at_most" ? v <= want : op === "above" ? v > want : v < want;
}

/** A test's op and the value it compares with. */
function leafOp(/** @type {Record<string, unknown>} */ c, /** @type {string} */ subject) {
  const op = /** @type {Op} */ (Object.keys(c).find((k) => k !== subject));
  return { op, want: c[op] };
}

/**
 * Whether condition `c` holds in `ctx`.
 * @param {Condition} c
 * @param {Context} ctx
 * @returns {boolean}
 */
export function evaluate(c, ctx) {
  if ("all" in c) return c.all.every((x) => evaluate(x, ctx));
  if ("any" in c) return c.any.some((x) => evaluate(x, ctx));
  if ("not" in c) return !evaluate(c.not, ctx);
  if ("tab" in c) return ctx.tabsVisited.includes(c.tab);
  if ("fresh" in c) return Boolean(ctx.metrics) && Boolean(ctx.fresh) === c.fresh;
  if ("runs" in c) {
    const { op, want } = leafOp(c.runs, "");
    return compare(true, ctx.runs, op, want);
  }
  if ("metric" in c) {
    const { op, want } = leafOp(c, "metric");
    if (!ctx.metrics) return false;
    return compare(c.metric in ctx.metrics, ctx.metrics[c.metric], op, want);
  }
  const { op, want } = leafOp(c, "spec");
  const r = resolvePointer(ctx.spec, c.spec);
  return compare(r.found, r.value, op, want);
}

const OP_WORDS = /** @type {Record<Op, string>} */ ({
  equals: "to be", one_of: "to be one of", at_least: "at least", at_most: "at most", above: "above", below: "below", exists: "",
});

/** A number as a student reads it: at most four significant digits. */
const num = (/** @type {unknown} */ v) => (typeof v === "number" ? String(Number(v.toPrecision(4))) : quote(v));
const withUnit = (/** @type {unknown} */ v, /** @type {string} */ unit) => `${num(v)}${unit && typeof v === "number" ? ` ${unit}` : ""}`;
const runsWord = (/** @type {number} */ n) => `${n} run${n === 1 ? "" : "s"}`;

/**
 * What condition `c` asks for, in words ("skill S_rec above 0.2", "the Currents tab opened").
 * @param {Condition} c
 * @returns {string}
 */
export function describe(c) {
  if ("all" in c) return c.all.map(describe).join(" and ");
  if ("any" in c) return `(${c.any.map(describe).join(" or ")})`;
  if ("not" in c) return `not (${describe(c.not)})`;
  if ("tab" in c) return `the ${TAB_LABELS[c.tab]} tab opened`;
  if ("fresh" in c) return c.fresh ? "a run of the experiment as it is now" : "a change to the experiment since the last run";
  if ("runs" in c) {
    const { op, want } = leafOp(c.runs, "");
    return `${op === "equals" ? "exactly" : OP_WORDS[op]} ${runsWord(Number(want))} since the lesson started`;
  }
  if ("metric" in c) {
    const { op, want } = leafOp(c, "metric"), m = METRICS[c.metric];
    if (op === "exists") return `${want ? "a" : "no"} ${m.label} in the last run`;
    return `${m.label} ${OP_WORDS[op]} ${withUnit(want, m.unit)} in the last run`;
  }
  const { op, want } = leafOp(c, "spec");
  if (op === "exists") return `${c.spec} ${want ? "set" : "not set"} in the experiment`;
  return `${c.spec} ${OP_WORDS[op]} ${op === "one_of" && Array.isArray(want) ? want.map(num).join(", ") : num(want)}`;
}

/**
 * Why `c` does not hold in `ctx`, in plain words, one reason per unmet part ([] when it
 * holds), so "Check my work" can say what is missing.
 * @param {Condition} c
 * @param {Context} ctx
 * @returns {string[]}
 */
export function explain(c, ctx) {
  if (evaluate(c, ctx)) return [];
  // "There is no run yet" once, however many parts of the check need a run.
  if ("all" in c) return [...new Set(c.all.flatMap((x) => explain(x, ctx)))];
  if ("any" in c) return [`one of these is needed: ${c.any.map(describe).join("; or ")}`];
  if ("not" in c) return [`this must not be so: ${describe(c.not)}`];
  if ("tab" in c) return [`you have not opened the ${TAB_LABELS[c.tab]} tab yet`];
  if ("fresh" in c) {
    if (!ctx.metrics) return ["there is no run yet: run the mission in the Simulate tab"];
    return [c.fresh ? "the experiment has changed since the last run: run it again in the Simulate tab" : "the last run is of the experiment as it is now: change something first"];
  }
  if ("runs" in c) return [`you have made ${runsWord(ctx.runs)} since the lesson started; this step needs ${describe(c).replace(/ since the lesson started$/, "")}`];
  if ("metric" in c) {
    const m = METRICS[c.metric];
    if (!ctx.metrics) return ["there is no run yet: run the mission in the Simulate tab"];
    const v = ctx.metrics[c.metric];
    const { op, want } = leafOp(c, "metric");
    if (v === null || v === undefined) return [op === "exists" ? `the last run has no ${m.label}` : `the last run has no ${m.label} to compare`];
    if (op === "exists") return [`the last run has a ${m.label} (${withUnit(v, m.unit)}); this step needs none`];
    return [`the last run's ${m.label} is ${withUnit(v, m.unit)}; this step needs it ${OP_WORDS[op]} ${withUnit(want, m.unit)}`];
  }
  const r = resolvePointer(ctx.spec, c.spec);
  if (!r.found) return [`the experiment has no ${c.spec}; this step needs ${describe(c)}`];
  return [`the experiment's ${c.spec} is ${num(r.value)}; this step needs ${describe(c)}`];
}

/**
 * Every metric and JSON pointer a lesson's checks name, with where (for the tests and for
 * teachers: each pointer should resolve in the default experiment).
 * @param {Lesson} lesson
 */
export function references(lesson) {
  /** @type {{metrics: {name: string, path: string}[], pointers: {pointer: string, path: string}[]}} */
  const out = { metrics: [], pointers: [] };
  const walk = (/** @type {Condition} */ c, /** @type {string} */ path) => {
    if ("all" in c) c.all.forEach((x, i) => walk(x, `${path}.all[${i}]`));
    else if ("any" in c) c.any.forEach((x, i) => walk(x, `${path}.any[${i}]`));
    else if ("not" in c) walk(c.not, `${path}.not`);
    else if ("metric" in c) out.metrics.push({ name: c.metric, path });
    else if ("spec" in c) out.pointers.push({ pointer: c.spec, path });
  };
  lesson.steps.forEach((s, i) => s.check && walk(s.check, `steps[${i}].check`));
  return out;
}

// ---- Where a student is ----

/** A step's text as paragraphs. */
export const paragraphs = (/** @type {Step} */ s) => (Array.isArray(s.text) ? s.text : [s.text]);

/** A fresh start of a lesson, `runsNow` runs into the session. @returns {Progress} */
export function startProgress(/** @type {number} */ runsNow, /** @type {string} */ tabNow) {
  return { step: 0, passed: [], hints: 0, runsAtStart: runsNow, tabs: [tabNow] };
}

/**
 * Saved progress (localStorage: anything may be there) checked against the lesson; null
 * when it does not fit, so a damaged entry starts the lesson over instead of breaking it.
 * @param {unknown} v
 * @param {Lesson} lesson
 * @returns {Progress | null}
 */
export function readProgress(v, lesson) {
  if (!isObject(v)) return null;
  const p = /** @type {Record<string, unknown>} */ (v);
  const n = lesson.steps.length;
  const index = (/** @type {unknown} */ x) => Number.isInteger(x) && Number(x) >= 0 && Number(x) < n;
  if (!index(p.step) || !Array.isArray(p.passed) || !p.passed.every(index) || !Number.isInteger(p.hints) || Number(p.hints) < 0
    || !Number.isInteger(p.runsAtStart) || Number(p.runsAtStart) < 0 || !Array.isArray(p.tabs) || !p.tabs.every((t) => TABS.includes(t))) return null;
  return { step: Number(p.step), passed: p.passed.map(Number), hints: Number(p.hints), runsAtStart: Number(p.runsAtStart), tabs: p.tabs.map(String) };
}

/**
 * What the panel shows for `progress`: the step, "Step 2 of 5", whether Next is open (the
 * step has no check, or it has passed) and whether this is the last step.
 * @param {Lesson} lesson
 * @param {Progress} progress
 */
export function stepView(lesson, progress) {
  const index = Math.min(Math.max(0, progress.step), lesson.steps.length - 1);
  const step = lesson.steps[index];
  const passed = progress.passed.includes(index);
  return {
    index, step, passed, counter: `Step ${index + 1} of ${lesson.steps.length}`,
    canAdvance: !step.check || passed, isLast: index === lesson.steps.length - 1,
    hints: (step.hints ?? []).slice(0, progress.hints), moreHints: progress.hints < (step.hints ?? []).length,
  };
}

/**
 * Runs "Check my work" on the step shown: the outcome, and the progress with the step
 * marked passed when it holds (a passed step stays passed, so Next stays open).
 * @param {Lesson} lesson
 * @param {Progress} progress
 * @param {Context} ctx
 * @returns {{ok: boolean, reasons: string[], progress: Progress}}
 */
export function checkStep(lesson, progress, ctx) {
  const { index, step } = stepView(lesson, progress);
  const reasons = step.check ? explain(step.check, ctx) : [];
  const ok = reasons.length === 0;
  return { ok, reasons, progress: ok && !progress.passed.includes(index) ? { ...progress, passed: [...progress.passed, index] } : progress };
}

/** The progress on step `to` (clamped), with no hint shown yet. */
export function goTo(/** @type {Lesson} */ lesson, /** @type {Progress} */ progress, /** @type {number} */ to) {
  return { ...progress, step: Math.min(Math.max(0, to), lesson.steps.length - 1), hints: 0 };
}

/** The context of a check from the session's pieces (what lessonpanel.js reads off the store). */
export function contextOf(/** @type {{spec: unknown, last?: {metrics: object, spec: unknown | null}, runs: unknown[]} | null} */ session,
  /** @type {Progress} */ progress) {
  const last = session?.last;
  return {
    metrics: last ? /** @type {Record<string, unknown>} */ (last.metrics) : null,
    spec: session?.spec ?? null,
    runs: Math.max(0, (session?.runs.length ?? 0) - progress.runsAtStart),
    tabsVisited: progress.tabs,
    fresh: Boolean(last && last.spec && JSON.stringify(last.spec) === JSON.stringify(session?.spec)),
  };
}

// ---- Lesson links ----

const ID = /^[a-z0-9][a-z0-9-]{0,63}$/;

/** `#lesson=…` for a built-in lesson (its id) or any other (its JSON text, base64url, no padding). */
export function lessonHash(/** @type {{id: string} | {text: string}} */ what) {
  if ("id" in what) return `#lesson=${what.id}`;
  const bytes = new TextEncoder().encode(what.text);
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return `#lesson=${btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "")}`;
}

/**
 * What a `#lesson=…` hash names: a built-in id (when it is one of `builtIns`), or a lesson's
 * JSON text; null for any other hash. Throws `LessonError` for a value that is neither.
 * @param {string} hash
 * @param {string[]} builtIns
 * @returns {{id: string} | {text: string} | null}
 */
export function lessonFromHash(hash, builtIns) {
  const m = /^#lesson=(.*)$/.exec(hash);
  if (!m) return null;
  const v = m[1];
  if (ID.test(v) && builtIns.includes(v)) return { id: v };
  if (!/^[A-Za-z0-9_-]+$/.test(v)) throw new LessonError("link", "the link's #lesson is damaged (it is not base64url)");
  if (v.length > Math.ceil((MAX_LESSON_BYTES * 4) / 3)) throw new LessonError("link", `the link's lesson is over ${MAX_LESSON_BYTES} bytes`);
  // A lesson's JSON text starts with "{", so its base64url starts with "e": anything that
  // decodes to something else is a mistyped id or a damaged link, and is called that.
  const none = ID.test(v) ? `there is no built-in lesson ${quote(v)} (built-in: ${builtIns.join(", ")})` : "the link's #lesson is damaged";
  let decoded;
  try {
    const bytes = Uint8Array.from(atob(v.replace(/-/g, "+").replace(/_/g, "/")), (ch) => ch.charCodeAt(0));
    decoded = new TextDecoder("utf-8", { fatal: true }).decode(bytes);
  } catch {
    throw new LessonError("link", none);
  }
  if (!decoded.trimStart().startsWith("{")) throw new LessonError("link", none);
  return { text: decoded };
}
