// Mission refusals in the Mission form's words. The core names a field by its spec path and
// its value in the spec's units (`mission field \`clock.horizon_s\` = -36000: …`), which is
// right for a spec file and the CLI but not for a student who typed -10 into "Horizon (h)";
// this puts the form's label and units first and keeps the path after it. The labels are
// the form's (web/index.html); tests/page/fieldwords.test.mjs checks each is on the page.

/** Spec path (its glider index as K) → the form's label, and the scale to the form's unit. */
const FIELDS = /** @type {Record<string, {label: string, scale?: number}>} */ ({
  "clock.horizon_s": { label: "Horizon (h)", scale: 1 / 3600 },
  "clock.output_dt_s": { label: "Output step (s)" },
  "clock.integration_dt_s": { label: "Integration step (s)" },
  "fleet[K].recovery_radius_m": { label: "Recovery radius (m)" },
  "fleet[K].vehicle.speed_mps": { label: "Speed through water (m/s)" },
  "fleet[K].vehicle.max_turn_rate_deg_s": { label: "Max turn rate (°/s)" },
  "fleet[K].vehicle.max_vertical_speed_mps": { label: "Max vertical speed (m/s)" },
  "fleet[K].dive.target_depth_m": { label: "Turnaround depth (m)" },
  "fleet[K].dive.min_altitude_m": { label: "Clearance above seabed (m)" },
  "fleet[K].dive.surface_interval_s": { label: "Surface every (h)", scale: 1 / 3600 },
  "waypoints.acceptance_radius_m": { label: "Acceptance radius (m)" },
  "waypoints.dwell_s": { label: "Dwell (s)" },
  "observation.interval_s": { label: "Sensor interval (s)" },
  "observation.min_depth_m": { label: "Sensor min depth (m)" },
  "observation.noise_std": { label: "Sensor noise σ" },
});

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
  const f = FIELDS[path.replace(/^fleet\[\d+\]/, "fleet[K]")], v = Number(value);
  if (!f || !Number.isFinite(v)) return text;
  const k = /^fleet\[(\d+)\]/.exec(path);
  const who = k && k[1] !== "0" ? ` of glider ${Number(k[1]) + 1}` : "";
  const shown = f.scale ? +(v * f.scale).toPrecision(6) : v;
  return `${text.slice(0, m.index)}${f.label}${who} = ${shown}: ${reason} (mission field \`${path}\` = ${value})`;
}

/** The labels, for the test that holds them to the page's form. */
export const FORM_LABELS = Object.values(FIELDS).map((f) => f.label);
