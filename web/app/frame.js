// What surrounds the tabs: the header (the session status line, the progress bar of the
// request in flight and its Cancel), the tab strip (click, arrow keys, Home and End), and
// the "persisted object" card beside the map, which shows what the selected tab persisted
// with its checksum and provenance. The card and the progress bar follow the store.
import { $, button, esc } from "./dom.js";

/** @typedef {import("./store.js").Store} Store */
/** @typedef {import("./store.js").State} State */
/** @typedef {import("./types.js").Provenance} Provenance */

/** The header's status line; errors in the error style. */
export function status(/** @type {string} */ text, isError = false) {
  $("session-status").textContent = text;
  $("session-status").className = isError ? "error" : "muted";
}

/** Shows a request's progress in the header; `null` when it is over. */
function showProgress(/** @type {import("./types.js").Progress | null} */ p) {
  const bar = $("progress");
  if (bar instanceof HTMLProgressElement) bar.value = p ? (p.total ? (p.done + 0.5) / p.total : 0.5) : 0;
  $("progress-text").textContent = p ? p.stage : "";
  button("cancel").disabled = !p;
}

function short(/** @type {unknown} */ v) {
  const t = typeof v === "string" ? v : JSON.stringify(v);
  return t.length > 420 ? `${t.slice(0, 420)}…` : t;
}

/**
 * A provenance record in words: files with their checksum and window, operations, generators.
 * @param {Provenance} p
 * @returns {string}
 */
function provenance(p) {
  if (!p || typeof p !== "object") return esc(String(p));
  if (p.kind === "source") {
    const w = p.window ? `, window ${p.window.west_deg}..${p.window.east_deg}°E ${p.window.south_deg}..${p.window.north_deg}°N` : "";
    const conv = (p.conversions || []).length ? `; ${(p.conversions || []).map(esc).join("; ")}` : "";
    return `file <strong>${esc(p.source)}</strong> (${esc(p.variable)}, <code>${esc(p.sha256)}</code>${w})${conv}`;
  }
  if (p.kind === "derived") return `${esc(p.operation)} ← ${p.from.map(provenance).join(" + ")}`;
  if (p.kind === "generator") return `generator <code>${esc(p.name)}</code> <code>${esc(short(p.params))}</code>`;
  return `<code>${esc(short(p))}</code>`;
}

/** The card's rows (term, HTML) for the selected tab. */
function cardRows(/** @type {State} */ st) {
  const b = st.built;
  if (!b) return [];
  /** @type {Record<string, string>} */
  const stages = { bathymetry: "Bathymetry", currents: "Currents", science: "Science", segments: "Segments", mission: "Mission" };
  const stage = stages[st.tab];
  /** @type {[string, string][]} */
  const rows = [];
  if (stage) {
    for (const p of b.summary.parts.filter((p) => p.stage === stage)) {
      rows.push(["object", p.object], ["sha256", `<code>${esc(p.sha256)}</code>`], ["provenance", provenance(p.provenance)]);
    }
    if (stage === "Bathymetry") {
      const g = b.summary.grid, c = b.summary.cells;
      rows.push(["grid", `${g.lon.len} × ${g.lat.len} nodes at ${g.lon.step}°`],
        ["cells", `ocean ${c.ocean}, shallow ${c.shallow}, land ${c.land}, no-go ${c.no_go}, no data ${c.no_data}`]);
    }
    if (stage === "Currents") {
      const c = b.summary.currents;
      rows.push(["support", c.mode !== "gridded" ? esc(c.mode === "off" ? "still water" : "analytic: exact everywhere")
        : `${c.times_s.length} times (${c.times_s.map((t) => (t / 3600).toFixed(1)).join(", ")} h), depths ${c.depths_m.join(", ")} m, `
          + `${c.geometry.lon.len} × ${c.geometry.lat.len} nodes at ${Number(c.geometry.lon.step.toPrecision(6))}°; outside: time ${c.policy.time}, depth ${c.policy.depth}, horizontal ${c.policy.horizontal}; multilinear inside`]);
    }
    if (stage === "Science") {
      const sc = b.summary.science;
      rows.push(["variable", `${esc(sc.variable)} (${esc(sc.units)})`], ["depths", sc.depths_m.join(", ") + " m"],
        ["times", sc.times_s.map((t) => (t / 3600).toFixed(0)).join(", ") + " h"], ["evaluation lattice", `${sc.lattice_points} points`],
        ["QC", `values outside ${sc.qc.valid_min}..${sc.qc.valid_max} ${esc(sc.units)} fail`],
        ["kernel", `Lh ${sc.kernel.horizontal_scale_m / 1000} km, Lz ${sc.kernel.vertical_scale_m} m, prior weight ${sc.kernel.prior_weight}`],
        ["reference", "sealed: evaluator-only, never shown before scoring"]);
    }
  } else if (st.tab === "routes" && st.plan) {
    rows.push(["object", "ordered waypoint plan"], ["sha256", `<code>${esc(st.plan.sha256)}</code>`],
      ["planner", `${esc(st.plan.planner.id)} ${esc(st.plan.planner.version)}, seed ${st.plan.planner.seed}`],
      ["provenance", `<code>${esc(short(st.plan.plan.plans[0].provenance))}</code>`]);
  } else if ((st.tab === "simulate" || st.tab === "validate") && st.result) {
    rows.push(["object", st.tab === "simulate" ? "executed 4D trajectory (lon, lat, depth, time)" : "MissionResult, plan, trajectory, observations, report, manifest"],
      ["fingerprint", `<code>${esc(st.result.fingerprint)}</code>`], ["episode", `<code>${esc(st.result.digest)}</code>`]);
  }
  rows.push(["episode digest", `<code>${esc(b.summary.digest)}</code>`]);
  return rows;
}

function showCard(/** @type {State} */ st) {
  if (!st.built) return;
  $("card-title").textContent = `Persisted object — ${($(`tab-${st.tab}`).textContent || "").replace(/^\d /, "")}`;
  // Checksums and provenance records are for researchers; learning mode folds them away.
  const technical = new Set(["sha256", "provenance", "fingerprint", "episode", "episode digest"]);
  $("card-body").innerHTML = cardRows(st).map(([k, v]) => {
    const c = technical.has(k) ? ' class="researcher"' : "";
    return `<dt${c}>${esc(k)}</dt><dd${c}>${v}</dd>`;
  }).join("");
}

/** Shows tab `name`'s panel, tells the store, and moves focus to its tab when asked. */
function selectTab(/** @type {Store} */ store, /** @type {string} */ name, focus = false) {
  for (const t of document.querySelectorAll('[role="tab"]')) {
    if (!(t instanceof HTMLElement)) continue;
    const on = t.id === `tab-${name}`;
    t.setAttribute("aria-selected", String(on));
    t.tabIndex = on ? 0 : -1;
    $(t.getAttribute("aria-controls") || "").hidden = !on;
    if (on && focus) t.focus();
  }
  store.set({ tab: name }, "tab");
  // The open tab is part of the saved session, so a reload comes back to it.
  const session = store.state.session;
  if (session && session.tab !== name) {
    session.tab = name;
    store.save().catch(() => {});
  }
}

/** Wires the header's Cancel, the tab strip, and the card and progress bar to the store. */
export function bindFrame(/** @type {Store} */ store) {
  const tabs = [...document.querySelectorAll('[role="tab"]')].filter((t) => t instanceof HTMLElement);
  const nameOf = (/** @type {number} */ k) => tabs[(k + tabs.length) % tabs.length].id.slice(4);
  tabs.forEach((t, k) => {
    t.addEventListener("click", () => selectTab(store, t.id.slice(4)));
    t.addEventListener("keydown", (e) => {
      if (!(e instanceof KeyboardEvent)) return;
      const step = /** @type {Record<string, number>} */ ({ ArrowRight: 1, ArrowLeft: -1 })[e.key];
      if (step) selectTab(store, nameOf(k + step), true);
      if (e.key === "Home") selectTab(store, nameOf(0), true);
      if (e.key === "End") selectTab(store, nameOf(tabs.length - 1), true);
    });
  });
  $("cancel").addEventListener("click", () => store.client.cancel());
  store.subscribe((change, st) => {
    if (change === "progress") showProgress(st.progress);
    if (change === "spec" || change === "tab" || change === "run") showCard(st);
    if (change === "restored" && st.session?.tab && $(`tab-${st.session.tab}`)) selectTab(store, st.session.tab);
  });
}
