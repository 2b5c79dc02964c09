// Validate's "compare planners over many oceans": the robust benchmark's seeded families
// flown in the page over a pool of workers (one ocean per job, every chosen planner on it),
// then the core's comparison of their results (the `stats.json` of `glider-range bench`):
// each planner's mean skill with its bootstrap interval, its difference paired by seed
// against a baseline, its win rate and its chance of ranking first, drawn as a forest plot
// and a skill-against-distance scatter. The numbers are the CLI's for the same oceans.
import { $, button, esc, field, fillSelect, input, num, say, value } from "./dom.js";
import { runJobs } from "./protocol.js";

/** @typedef {import("./store.js").Store} Store */
/** @typedef {import("./types.js").OceanRow} OceanRow */
/** @typedef {import("./types.js").MetricTable} MetricTable */

const BOOTSTRAP = { resamples: 10000, bootstrapSeed: 1 };
const SKILL = 0, DISTANCE = 2;
const fmt = (/** @type {number} */ x, d = 4) => (x >= 0 ? "+" : "−") + Math.abs(x).toFixed(d);
const ci = (/** @type {import("./types.js").Interval | null} */ i, d = 4, signed = false) =>
  i ? `${signed ? fmt(i.estimate, d) : i.estimate.toFixed(d)} [${signed ? fmt(i.lo, d) : i.lo.toFixed(d)}, ${signed ? fmt(i.hi, d) : i.hi.toFixed(d)}]` : "—";

/** The form's choices from the core: families, planners (all ticked), the baseline. */
function fill(/** @type {import("./types.js").Hello} */ hello) {
  fillSelect("robust-family", hello.families);
  const ids = hello.planners.map((p) => p.id);
  $("robust-planners").innerHTML = ids.map((id) =>
    `<label><input type="checkbox" data-planner="${esc(id)}" checked>${esc(id)}</label>`).join("");
  fillSelect("robust-baseline", ids);
}

/** A forest plot: each planner's mean skill with its interval, the baseline's mean as a line. */
function forest(/** @type {MetricTable} */ t, /** @type {string} */ baseline) {
  const rows = t.rows.filter((r) => r.mean);
  if (!rows.length) return "";
  const lo = Math.min(...rows.map((r) => r.mean?.lo ?? 0)), hi = Math.max(...rows.map((r) => r.mean?.hi ?? 1));
  const pad = (hi - lo) * 0.08 || 0.01, x0 = lo - pad, x1 = hi + pad, w = 600, left = 150, h = 22 * rows.length + 30;
  const x = (/** @type {number} */ v) => left + ((v - x0) / (x1 - x0)) * (w - left - 10);
  const base = rows.find((r) => r.planner === baseline)?.mean?.estimate;
  const marks = rows.map((r, k) => {
    const m = /** @type {import("./types.js").Interval} */ (r.mean), y = 20 + 22 * k;
    return `<text x="${left - 6}" y="${y + 4}" text-anchor="end">${esc(r.planner)}</text>
      <line x1="${x(m.lo)}" x2="${x(m.hi)}" y1="${y}" y2="${y}" stroke="#1f4e79" stroke-width="2"/>
      <circle cx="${x(m.estimate)}" cy="${y}" r="4" fill="#1f4e79"/>`;
  }).join("");
  const line = base == null ? "" : `<line x1="${x(base)}" x2="${x(base)}" y1="8" y2="${h - 18}" stroke="#b33" stroke-dasharray="4 3"/>`;
  return `<svg viewBox="0 0 ${w} ${h}" width="${w}" height="${h}" role="img" aria-label="mean skill per planner with 95 % intervals">
    ${line}${marks}<text x="${left}" y="${h - 4}">${x0.toFixed(3)}</text><text x="${w - 10}" y="${h - 4}" text-anchor="end">${x1.toFixed(3)} S_rec</text></svg>`;
}

/** Skill against executed distance, one dot per mission, one colour per planner. */
function scatter(/** @type {OceanRow[]} */ rows, /** @type {string[]} */ planners) {
  const pts = rows.filter((r) => r.values?.[SKILL] != null && r.values?.[DISTANCE] != null);
  if (!pts.length) return "";
  const xs = pts.map((r) => Number(r.values?.[DISTANCE])), ys = pts.map((r) => Number(r.values?.[SKILL]));
  const [ax, bx, ay, by] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
  const w = 600, h = 300, sx = (/** @type {number} */ v) => 50 + ((v - ax) / (bx - ax || 1)) * (w - 70), sy = (/** @type {number} */ v) => h - 30 - ((v - ay) / (by - ay || 1)) * (h - 80);
  const colour = (/** @type {string} */ p) => `hsl(${(planners.indexOf(p) * 360) / planners.length}, 60%, 40%)`;
  const dots = pts.map((r, k) => `<circle cx="${sx(xs[k])}" cy="${sy(ys[k])}" r="3" fill="${colour(r.planner)}"><title>${esc(r.planner)}, ocean ${r.seed}</title></circle>`).join("");
  const key = planners.map((p, k) => `<text x="${50 + 135 * (k % 4)}" y="${14 + 15 * Math.floor(k / 4)}" fill="${colour(p)}">● ${esc(p)}</text>`).join("");
  return `<svg viewBox="0 0 ${w} ${h}" width="${w}" height="${h}" role="img" aria-label="skill against executed distance, every mission">
    ${key}${dots}<text x="50" y="${h - 8}">${ax.toFixed(1)} km</text><text x="${w - 20}" y="${h - 8}" text-anchor="end">${bx.toFixed(1)} km executed</text>
    <text x="4" y="${sy(by) + 4}">${by.toFixed(3)}</text><text x="4" y="${sy(ay)}">${ay.toFixed(3)}</text></svg>`;
}

/** Shows a comparison: the line of what was flown, the table, its explanation and the plots. */
function show(/** @type {import("./types.js").RobustKept} */ k) {
  const { family, n, planners, baseline, workers, ms, rows, stats } = k;
  const skill = stats.families[0]?.metrics.find((m) => m.metric === "skill");
  const failed = rows.filter((r) => r.error || r.values?.[4] == null);
  /** @type {Record<string, number>} */
  const byPlanner = {};
  for (const r of failed) byPlanner[r.planner] = (byPlanner[r.planner] ?? 0) + 1;
  const which = failed.length ? ` (${Object.entries(byPlanner).map(([p, c]) => `${p} ${c}`).join(", ")}; a mission that was flown but not recovered keeps its skill and counts in n)` : "";
  say("robust-info", `Flew ${rows.length} missions (${n} oceans of ${family} × ${planners.length} planners) on ${workers} workers in ${(ms / 1000).toFixed(2)} s, ${(rows.length / (ms / 1000)).toFixed(1)} missions/s; ${failed.length} not recovered or not planned${which}.`);
  $("robust-results").innerHTML = !skill ? "" : `<table id="robust-table"><thead><tr><th>planner</th><th>n</th><th>mean S_rec [95 %]</th><th>− ${esc(baseline)} [95 %]</th><th>wins</th><th>P(1st)</th></tr></thead><tbody>${
    skill.rows.map((r) => `<tr><td>${esc(r.planner)}</td><td>${r.n}</td><td>${ci(r.mean)}</td><td>${r.vs_baseline ? ci(r.vs_baseline.difference, 4, true) : "—"}</td><td>${r.vs_baseline ? r.vs_baseline.win_rate.toFixed(2) : "—"}</td><td>${r.p_first == null ? "—" : r.p_first.toFixed(3)}</td></tr>`).join("")
  }</tbody></table><p class="muted">Mean S_rec: each planner's mean skill over the oceans (1 − RMSE after its samples / RMSE of
    the prior: 1 is perfect, 0 no better than the prior, below 0 further from the truth than the prior alone), with its 95 % bootstrap interval. − ${esc(baseline)}: its mean difference from
    ${esc(baseline)} ocean by ocean (above 0: better than ${esc(baseline)}; an interval across 0 cannot tell them apart).
    Wins: the fraction of oceans in which it beat ${esc(baseline)}, a tie counting half (so a planner that flies ${esc(baseline)}'s own route scores 0.50). P(1st): the chance it has the highest mean, over
    ${stats.resamples} bootstrap resamples of the oceans. Rank stability: how closely each ocean's order of the planners follows
    the order of their means (Kendall τ-b, 1 the same order, 0 none), on average ${skill.kendall_tau_mean == null ? "—" : skill.kendall_tau_mean.toFixed(3)}
    over ${skill.complete_seeds} oceans.</p>
    ${forest(skill, baseline)}${scatter(rows, planners)}`;
}

async function run(/** @type {Store} */ store, /** @type {URL} */ workerUrl) {
  const family = value("robust-family"), baseline = value("robust-baseline"), n = Math.round(num("robust-seeds"));
  const forecastError = num("robust-error");
  const planners = [...document.querySelectorAll("#robust-planners input:checked")].map((el) => /** @type {HTMLElement} */ (el).dataset.planner ?? "");
  if (!(n >= 1 && n <= 30)) { say("robust-error-text", "Not run: choose 1 to 30 oceans."); return; }
  if (!planners.includes(baseline)) { say("robust-error-text", `Not run: tick the baseline, ${baseline}, among the planners.`); return; }
  say("robust-error-text", "");
  const workers = Math.max(1, Math.min(navigator.hardwareConcurrency || 2, 4));
  const seeds = Array.from({ length: n }, (_, k) => k + 1);
  const t0 = performance.now();
  // One comparison at a time: a second click while the oceans fly would start another.
  button("robust-run").disabled = true;
  say("robust-info", `Flying ${n} ocean${n === 1 ? "" : "s"} × ${planners.length} planners on ${workers} workers…`);
  try {
    const answers = await runJobs(workerUrl, seeds.map((seed) => ({ op: /** @type {const} */ ("robustOcean"), args: { family, seed, planners, forecastError } })),
      workers, (p) => say("robust-info", `Ocean ${p.done} of ${p.total} flown (${workers} workers)…`));
    const ms = performance.now() - t0, rows = answers.flat();
    const stats = await store.client.request("compareRows", { rows, family, baseline, ...BOOTSTRAP });
    /** @type {import("./types.js").RobustKept} */
    const kept = { family, n, planners, baseline, forecastError, workers, ms, rows, stats };
    show(kept);
    // Kept with the session, so a reload does not lose a comparison that took minutes.
    const session = store.state.session;
    if (session) {
      session.robust = kept;
      store.changed("session");
      store.save().catch(() => {});
    }
  } catch (e) {
    say("robust-info", "");
    say("robust-error-text", `Not run: ${e instanceof Error ? e.message : e}.`);
  } finally {
    button("robust-run").disabled = false;
  }
}

/** Wires the comparison form; its choices come with the core's hello. */
export function bindRobust(/** @type {Store} */ store, /** @type {URL} */ workerUrl) {
  store.subscribe((change, st) => {
    if (change !== "restored" || !st.hello) return;
    fill(st.hello);
    const kept = st.session?.robust;
    if (kept) {
      field("robust-family").value = kept.family; field("robust-baseline").value = kept.baseline;
      field("robust-seeds").value = String(kept.n); field("robust-error").value = String(kept.forecastError);
      for (const el of document.querySelectorAll("#robust-planners input")) {
        if (el instanceof HTMLInputElement) el.checked = kept.planners.includes(el.dataset.planner ?? "");
      }
      show(kept);
    }
  });
  $("robust-run").addEventListener("click", () => run(store, workerUrl));
  input("robust-seeds").addEventListener("change", () => say("robust-error-text", ""));
}
