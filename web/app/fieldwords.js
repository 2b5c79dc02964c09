// Refusals in the page's words. The core names a field by its spec path and its value in
// the spec's units (`mission field \`clock.horizon_s\` = -36000: …`), which is right for a
// spec file and the CLI but not for a student who typed -10 into "Horizon (h)": `inFormWords`
// puts the form's label and units first and keeps the path after it. The labels are the
// form's (web/index.html); tests/page/fieldwords.test.mjs checks each is on the page. And a
// refused plan says what to do about it (`routeHint`), and a field's out-of-support policy
// is said one way wherever the page says it (`supportInWords`).

/**
 * Spec path (its glider index as K) → the form's label, the scale to the form's unit, and
 * the field's key in the form's values (`MissionValues` in edits.js).
 */
const FIELDS = /** @type {Record<string, {label: string, key: string, scale?: number}>} */ ({
  "clock.horizon_s": { label: "Horizon (h)", key: "horizon_h", scale: 1 / 3600 },
  "clock.output_dt_s": { label: "Output step (s)", key: "output_dt_s" },
  "clock.integration_dt_s": { label: "Integration step (s)", key: "integration_dt_s" },
  "fleet": { label: "Gliders in the fleet", key: "fleet" },
  "fleet[K].recovery_radius_m": { label: "Recovery radius (m)", key: "recovery_radius_m" },
  "fleet[K].vehicle.speed_mps": { label: "Speed through water (m/s)", key: "speed_mps" },
  "fleet[K].vehicle.max_turn_rate_deg_s": { label: "Max turn rate (°/s)", key: "max_turn_rate_deg_s" },
  "fleet[K].vehicle.max_vertical_speed_mps": { label: "Max vertical speed (m/s)", key: "max_vertical_speed_mps" },
  "fleet[K].vehicle.flight.pitch_deg": { label: "Pitch (°)", key: "pitch_deg" },
  "fleet[K].vehicle.flight.pump_cc": { label: "Pump volume (cm³)", key: "pump_cc" },
  "fleet[K].dive.target_depth_m": { label: "Turnaround depth (m)", key: "target_depth_m" },
  "fleet[K].dive.min_altitude_m": { label: "Clearance above seabed (m)", key: "min_altitude_m" },
  "fleet[K].dive.surface_interval_s": { label: "Surface every (h)", key: "surface_interval_h", scale: 1 / 3600 },
  "waypoints.acceptance_radius_m": { label: "Acceptance radius (m)", key: "acceptance_radius_m" },
  "waypoints.dwell_s": { label: "Dwell (s)", key: "dwell_s" },
  "observation.interval_s": { label: "Sensor interval (s)", key: "interval_s" },
  "observation.min_depth_m": { label: "Sensor min depth (m)", key: "min_depth_m" },
  "observation.noise_std": { label: "Sensor noise σ", key: "noise_std" },
});
/** A spec path as FIELDS and OTHER_KEYS key it: any glider's index as K. */
const anyGlider = (/** @type {string} */ path) => path.replace(/^fleet\[\d+\]/, "fleet[K]");
/** Form fields refused without a number in the core's words (a point, a timestamp). */
const OTHER_KEYS = /** @type {Record<string, string>} */ ({
  "fleet[K].deployment": "deployment", "fleet[K].recovery": "recovery", "clock.start_utc": "start_utc",
});

/**
 * The key in the Mission form's values (`MissionValues`) of the first mission field a
 * refusal names, or null when it names none the form holds (a preflight's lower bound,
 * a plan on land): the one field to put back when the rest of an edit may still apply.
 * @param {string} text
 */
export function refusedKey(text) {
  const m = /mission field `([^`]+)`/.exec(text);
  if (!m) return null;
  const path = anyGlider(m[1]);
  return FIELDS[path]?.key ?? OTHER_KEYS[path] ?? null;
}

/**
 * A core refusal, `mission field \`PATH\` = VALUE: REASON`, in the form's words when the
 * form shows that field: `Horizon (h) = -10: REASON (mission field \`clock.horizon_s\` =
 * -36000)`, naming the glider after the first; anything else unchanged.
 * @param {string} text
 */
export function inFormWords(text) {
  const m = /mission field `([^`]+)` = ([^:]+): (.*)$/s.exec(text);
  if (!m) return text;
  const [, path, value, reason] = m;
  const f = FIELDS[anyGlider(path)], v = Number(value);
  if (!f || !Number.isFinite(v)) return text;
  const k = /^fleet\[(\d+)\]/.exec(path);
  const who = k && k[1] !== "0" ? ` of glider ${Number(k[1]) + 1}` : "";
  const shown = f.scale ? +(v * f.scale).toPrecision(6) : v;
  return `${text.slice(0, m.index)}${f.label}${who} = ${shown}: ${reason} (mission field \`${path}\` = ${value})`;
}

/**
 * What to do about a plan refused for crossing land or a no-go zone (the worker's refusal
 * code `plan-crossing`, from `PlanError::is_crossing`), given the route it came from: a
 * straight or hand-drawn route cannot avoid the edit, an A* planner's can. Empty for any
 * other refusal.
 * @param {string | undefined} code  the refusal's code
 * @param {import("./types.js").Spec["route"]} route  the route of the spec that was refused
 */
export function routeHint(code, route) {
  if (code !== "plan-crossing") return "";
  const fixed = route.source === "planner" ? (["direct", "transect"].includes(route.planner) ? `\`${route.planner}\` draws its legs straight` : "") : "the route is fixed";
  return fixed ? ` (${fixed}: on Routes, choose a planner that goes around land and no-go zones, such as bathy-astar, or move the waypoints; then try again)` : "";
}

/** The labels, for the test that holds them to the page's form. */
export const FORM_LABELS = Object.values(FIELDS).map((f) => f.label);

const SUPPORT = /** @type {Record<string, string>} */ ({ clamp: "held at the edge value", zero: "zero", error: "not defined (a glider there stops)" });
/** What a field does outside an axis's support (`grid::Support`: clamp, zero, error), in words. */
export function supportInWords(/** @type {string} */ policy) {
  return SUPPORT[policy] ?? `policy ${policy}`;
}
