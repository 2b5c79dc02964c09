// The Validate tab's "Field audit": real glider dives replayed in the engine, and how far
// the predicted surfacings land from where the gliders surfaced (docs/field-audit.md).
// Drop a deployment's Slocum flight files with their .cac caches (or IOOS DAC profile files,
// or a fix CSV), or pick a
// built-in example (real deployments the build copies from ../shared/data when it is
// there). The audit runs in files-worker.js with the same code as `glider-range audit`, so
// the numbers are the CLI's; it is started on first use and is independent of the
// experiment.
import { $, bindDrop, button, esc, input } from "./dom.js";

/**
 * The parts of audit.json the view shows.
 * @typedef {{estimate: number, lo: number, hi: number}} Interval
 * @typedef {{n: number, median_m: Interval, q25_m: number, q75_m: number, iqr_m: Interval}} Spread
 * @typedef {{n: number, improved: number, worsened: number, median_change_m: Interval}} Paired
 * @typedef {Record<string, {spread: Spread | null, growth: {slope_m_per_h: Interval} | null}> & {paired: Record<string, Paired | null>}} PerVariant
 * @typedef {{predicted_lat_deg: number, predicted_lon_deg: number, error_m: number} | null} Outcome
 * @typedef {{deployment: string, index: number, role: string, duration_s: number,
 *   start: {lat_deg: number, lon_deg: number}, end: {lat_deg: number, lon_deg: number},
 *   replays: Record<string, Record<string, Outcome>>}} AuditSegment
 * @typedef {{name: string, fixes: number, fix_source: string, notes: string[], segments: number, max_depth_m: number,
 *   fitted_speed_mps: Record<string, number | null>, summary: Record<string, PerVariant>}} AuditDeployment
 * @typedef {{ground: string, deployments: AuditDeployment[], overall: Record<string, PerVariant>,
 *   segments: AuditSegment[], fix_tracks: Array<Record<string, any>>, notes: string[]}} AuditReport
 * @typedef {{name: string, title: string, files: string[]}} AuditExample
 */

const HYPOTHESES = ["no-current", "persistence", "file"];
const COLOURS = { "no-current": "#d62728", persistence: "#1f77b4", file: "#2ca02c" };
const km = (/** @type {number | undefined} */ m) => (m == null || !Number.isFinite(m) ? "–" : (m / 1000).toFixed(2));
const interval = (/** @type {Interval} */ i) => `${km(i.estimate)} <span class="muted">[${km(i.lo)}, ${km(i.hi)}]</span>`;

const VARIANTS = [["kinematic", "kinematic"], ["steady-flight", "steady flight"], ["fitted-kinematic", "speed fitted (later half)"]];

/** The summary table of one deployment (or all): per variant the median error per hypothesis and the paired counts. */
function summaryTable(/** @type {Record<string, PerVariant>} */ s) {
  // The file hypothesis needs a current file, which only the CLI takes so far.
  const shown = HYPOTHESES.filter((h) => h !== "file" || VARIANTS.some(([v]) => s[v]?.file?.spread));
  const rows = VARIANTS.filter(([v]) => s[v]).map(([variant, label]) => {
    const per = s[variant];
    const cells = shown.map((h) => {
      const sp = per[h]?.spread;
      return `<td>${sp ? `${interval(sp.median_m)} <span class="muted">n=${sp.n}</span>` : "–"}</td>`;
    });
    const p = per.paired["persistence-vs-no-current"];
    const pair = p ? `${p.improved} / ${p.worsened} of ${p.n}, ${km(p.median_change_m.estimate)} km` : "–";
    return `<tr><td>${esc(label)}</td>${cells.join("")}<td>${pair}</td></tr>`;
  });
  // The reference vehicle on the fitted variant's own (later-half) segments, like for like.
  const later = /** @type {Record<string, {kinematic_spread: Spread | null, fitted_vs_kinematic: Paired | null}> | undefined} */ (
    /** @type {unknown} */ (s["later-half"]));
  if (later) {
    const cells = shown.map((h) => {
      const k = later[h]?.kinematic_spread;
      return `<td>${k ? `${interval(k.median_m)} <span class="muted">n=${k.n}</span>` : "–"}</td>`;
    });
    const f = later["no-current"]?.fitted_vs_kinematic;
    const gain = f ? `fit vs reference (no current): ${f.improved} / ${f.worsened} of ${f.n}, ${km(f.median_change_m.estimate)} km` : "–";
    rows.push(`<tr><td>kinematic on the later half</td>${cells.join("")}<td>${gain}</td></tr>`);
  }
  const heads = shown.map((h) => `<th>${h.replace("-", " ")} (km)</th>`).join("");
  return `<table class="audit-summary"><thead><tr><th>variant</th>${heads}
    <th>persistence vs no current: improved / worsened, median change</th></tr></thead><tbody>${rows.join("")}</tbody></table>`;
}

/** A map of one deployment's segments: start fix grey, real surfacing black, predictions coloured (kinematic tier). */
function segmentMap(/** @type {AuditSegment[]} */ segs) {
  /** @type {[number, number][]} */
  const pts = [];
  for (const s of segs) {
    pts.push([s.start.lat_deg, s.start.lon_deg], [s.end.lat_deg, s.end.lon_deg]);
    for (const h of HYPOTHESES) {
      const o = s.replays.kinematic?.[h];
      if (o) pts.push([o.predicted_lat_deg, o.predicted_lon_deg]);
    }
  }
  if (!pts.length) return "";
  const lats = pts.map((p) => p[0]), lons = pts.map((p) => p[1]);
  const [s0, n0, w0, e0] = [Math.min(...lats), Math.max(...lats), Math.min(...lons), Math.max(...lons)];
  const coslat = Math.max(0.05, Math.cos(((s0 + n0) / 2) * Math.PI / 180));
  const span = Math.max((e0 - w0) * coslat, n0 - s0, 1e-4) * 1.1;
  const size = 360, cx = (w0 + e0) / 2, cy = (s0 + n0) / 2;
  const x = (/** @type {number} */ lon) => (size / 2 + ((lon - cx) * coslat / span) * size).toFixed(1);
  const y = (/** @type {number} */ lat) => (size / 2 - ((lat - cy) / span) * size).toFixed(1);
  const parts = [];
  for (const s of segs) {
    parts.push(`<line x1="${x(s.start.lon_deg)}" y1="${y(s.start.lat_deg)}" x2="${x(s.end.lon_deg)}" y2="${y(s.end.lat_deg)}" stroke="#999"/>`,
      `<circle cx="${x(s.start.lon_deg)}" cy="${y(s.start.lat_deg)}" r="2" fill="#999"/>`);
    for (const h of HYPOTHESES) {
      const o = s.replays.kinematic?.[h];
      if (!o) continue;
      const c = COLOURS[/** @type {keyof typeof COLOURS} */ (h)];
      parts.push(`<line x1="${x(s.end.lon_deg)}" y1="${y(s.end.lat_deg)}" x2="${x(o.predicted_lon_deg)}" y2="${y(o.predicted_lat_deg)}" stroke="${c}" stroke-dasharray="2 2"/>`,
        `<circle cx="${x(o.predicted_lon_deg)}" cy="${y(o.predicted_lat_deg)}" r="2.5" fill="${c}"><title>segment ${s.index}, ${h}: ${o.error_m.toFixed(0)} m</title></circle>`);
    }
    parts.push(`<circle cx="${x(s.end.lon_deg)}" cy="${y(s.end.lat_deg)}" r="3" fill="#000"><title>segment ${s.index}: real surfacing</title></circle>`);
  }
  const kmSpan = span * 111.32, bar = [5, 2, 1].map((m) => m * 10 ** Math.floor(Math.log10(kmSpan / 4))).find((v) => v <= kmSpan / 4) ?? 1;
  parts.push(`<line x1="10" y1="${size - 12}" x2="${(10 + (bar / kmSpan) * size).toFixed(1)}" y2="${size - 12}" stroke="#000" stroke-width="2"/>`,
    `<text x="10" y="${size - 16}" font-size="11">${bar} km</text>`);
  return `<svg class="audit-map" width="${size}" height="${size}" viewBox="0 0 ${size} ${size}" role="img"
    aria-label="start fixes, real and predicted surfacings"><rect width="100%" height="100%" fill="#f7f9fb"/>${parts.join("")}</svg>`;
}

function download(/** @type {string} */ name, /** @type {string} */ text, /** @type {string} */ type) {
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([text], { type }));
  a.download = name;
  a.textContent = name;
  return a;
}

function show(/** @type {AuditReport} */ r, /** @type {string} */ csv, /** @type {number} */ ms) {
  const parts = [`<p class="muted">${esc(r.ground)}. Legend: grey start fix, black real surfacing, predicted surfacing
    <span style="color:${COLOURS["no-current"]}">no current</span>, <span style="color:${COLOURS.persistence}">persistence</span>
    (kinematic tier, the range's reference vehicle). Audited in ${ms.toFixed(0)} ms.</p>`];
  if (r.notes.length) parts.push(`<ul class="muted">${r.notes.map((n) => `<li>${esc(n)}</li>`).join("")}</ul>`);
  if (r.deployments.length) parts.push(`<h4>All deployments (${r.segments.length} segments)</h4>${summaryTable(r.overall)}`);
  for (const d of r.deployments) {
    const segs = r.segments.filter((s) => s.deployment === d.name);
    const fitted = Object.entries(d.fitted_speed_mps).filter(([, v]) => v != null).map(([h, v]) => `${h} ${Number(v).toFixed(3)}`).join(", ");
    const fixes = d.fix_source === "gps" ? `${d.fixes} GPS fixes` : `${d.fixes} file positions (not GPS fixes)`;
    const notes = d.notes.length ? `<ul class="muted">${d.notes.map((n) => `<li>${esc(n)}</li>`).join("")}</ul>` : "";
    parts.push(`<h4>${esc(d.name)}</h4><p class="muted">${fixes}, ${d.segments} dive segments, deepest ${d.max_depth_m.toFixed(0)} m;
      speed fitted on the earlier half (m/s): ${esc(fitted || "–")}</p>${notes}<div class="audit-row">${segmentMap(segs)}${summaryTable(d.summary)}</div>`);
  }
  for (const t of r.fix_tracks) {
    const p = t.previous_velocity_vs_stay_put;
    parts.push(`<h4>${esc(t.name)} (fix track: no heading, not replayed)</h4><p>${t.fixes} fixes, ${t.legs} legs of 1–6 h, speed over ground median
      ${t.speed_over_ground_mps ? t.speed_over_ground_mps.median.toFixed(3) : "–"} m/s. Keeping the previous leg's velocity misses by
      ${km(t.previous_velocity_error?.median_m.estimate)} km against ${km(t.stay_put_error?.median_m.estimate)} km for staying put
      (better on ${p ? p.improved : 0} of ${p ? p.n : 0} legs).</p>`);
  }
  $("audit-results").innerHTML = parts.join("");
  const links = $("audit-downloads");
  links.replaceChildren("Download: ", download("audit.json", JSON.stringify(r, null, 1), "application/json"), " · ",
    download("audit.csv", csv, "text/csv"));
}

/**
 * Wires the Field audit controls to the files worker's client (started on the first audit).
 * @param {import("./types.js").Client} files
 */
export function bindFieldAudit(files) {
  const status = (/** @type {string} */ text, isError = false) => {
    $("audit-status").textContent = text;
    $("audit-status").className = isError ? "error" : "muted";
  };
  function run(/** @type {{files?: File[], urls?: string[]}} */ what, /** @type {string} */ label) {
    status(`Replaying ${label}…`);
    // The CLI's default number of resamples, so the page's audit.json is the CLI's.
    files.request("fieldAudit", { ...what, resamples: 10_000 }).then(
      ({ report, csv, elapsedMs }) => {
        show(report, csv, elapsedMs);
        status(`Audited ${label}.`);
      },
      // A bad file leaves the last audit shown: only the status line changes.
      (e) => status(e instanceof Error ? e.message : String(e), true),
    );
  }
  const fromFiles = (/** @type {FileList} */ list) => {
    const files = [...list];
    if (!files.some((f) => /\.(sbd|dbd|tbd|ebd|nc|csv)$/i.test(f.name))) {
      return status("Drop Slocum flight files (.sbd or .dbd) with their .cac caches, IOOS DAC profile files (.nc), or a fix CSV.", true);
    }
    run({ files }, `${files.length} files`);
  };
  $("audit-input").addEventListener("change", () => {
    const files = input("audit-input").files;
    if (files?.length) fromFiles(files);
  });
  bindDrop("audit-drop", fromFiles);
  const select = /** @type {HTMLSelectElement} */ ($("audit-example"));
  const loadExamples = () => fetch(new URL("../examples/field/index.json", import.meta.url))
    .then((r) => (r.ok ? r.json() : []))
    .then((/** @type {AuditExample[]} */ list) => {
      if (!list.length) {
        $("audit-examples").hidden = true;
        return;
      }
      select.replaceChildren(...list.map((e) => new Option(e.title, e.name)));
      button("audit-run-example").disabled = false;
      button("audit-run-example").addEventListener("click", () => {
        const e = list.find((x) => x.name === select.value);
        if (e) run({ urls: e.files.map((f) => new URL(`../examples/field/${e.name}/${f}`, import.meta.url).href) }, e.title);
      });
    })
    .catch(() => { $("audit-examples").hidden = true; });
  // The examples' list is fetched when the Validate tab is first opened, not at start-up
  // (nor only once the list is scrolled to: it read as empty until then).
  const seen = new IntersectionObserver((entries) => {
    if (entries.some((e) => e.isIntersecting)) {
      seen.disconnect();
      loadExamples();
    }
  });
  seen.observe($("audit-examples").closest('[role="tabpanel"]') ?? $("audit-examples"));
}
