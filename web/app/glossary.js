// Learning mode and the glossary. Learning mode (the default on a first visit) keeps the
// main flow in plain words: checksums, provenance records and the rarely changed mission
// fields are folded away, and every technical term marked in the page (`data-term`)
// opens a short explanation when clicked. The "Researcher view" switch shows everything.
// The choice is display state, kept in localStorage: it never enters a spec, an artifact
// or a checksum.
import { $ } from "./dom.js";

/** Plain-words explanations, by term id (`data-term="…"` in index.html). */
export const TERMS = /** @type {const} */ ({
  osse: ["OSSE", "An Observing System Simulation Experiment: the 'true' ocean is simulated, so a sampling plan can be scored against the answer, which real oceans never give."],
  reference: ["hidden reference", "The simulated true field the glider samples. Planners never see it; only the scorer does, after the run."],
  prior: ["prior", "What is believed about the field before the glider samples it: the first guess the observations improve on."],
  skill: ["skill (S_rec)", "How much the glider's observations improved the map of the field: 1 − (error after) / (error before). 0 means no help, 1 a perfect map."],
  rmse: ["RMSE", "Root-mean-square error: the typical size of the difference between a map and the true field."],
  lattice: ["evaluation lattice", "The fixed grid of points where the reconstructed map is compared with the truth to score a run."],
  fingerprint: ["fingerprint", "A SHA-256 checksum over every input and result of a run. Two runs with the same fingerprint are identical, bit for bit, on any computer."],
  provenance: ["provenance", "Where an input came from: the file (with its checksum) or the generator and its settings, so anyone can rebuild it."],
  horizon: ["horizon", "The longest the mission may last. The run ends earlier if the glider is recovered."],
  preflight: ["preflight", "Checks before anything runs: can the glider cover the distance within the horizon at its speed through the water?"],
  through_water: ["speed through water", "How fast the glider moves relative to the water around it. The current adds its own velocity, so the speed over the ground differs."],
  cross_track: ["off the plan (cross-track)", "How far the glider is to the side of the planned line it is flying, as a pilot measures it; positive to the right."],
  current_pack: ["frozen current field", "Currents stored on a grid of positions, depths and times, fixed for the experiment so every planner faces the same ocean."],
  kinematic: ["kinematic flight model", "The glider flies at fixed horizontal and vertical speeds; the Slocum flight models instead compute them from pitch and buoyancy."],
  segment: ["segment", "A named part of the mission area (a region, a corridor, a depth band) used to plan and to score where the glider sampled."],
  dive_policy: ["dive policy", "How deep the glider dives before it turns to climb, how close it may come to the seabed, and how often it surfaces."],
  acceptance: ["acceptance radius", "How close the glider must come to a waypoint for it to count as reached."],
  forecast: ["forecast", "A prediction of the ocean made before the glider meets it. Forecasts err: features sit a few kilometres off, flow too weakly or too late. Planners here see the forecast; the glider flies the truth."],
  kernel: ["reconstruction kernel", "How far each observation's information spreads when the map is rebuilt: a bell curve over distance, depth and time, with the prior counting as a few observations' worth."],
  catmull_rom: ["smooth curve (Catmull-Rom)", "A curve through the points you draw, used to shape a region smoothly."],
});

const KEY = "glider-range-mode";

/** The saved mode, or learning for a first visit. */
function savedMode() {
  try {
    return localStorage.getItem(KEY) === "researcher" ? "researcher" : "learning";
  } catch {
    return "learning";
  }
}

/** Applies a mode: the body's data-mode (CSS hides `.researcher` in learning mode) and the switch. */
export function setMode(/** @type {"learning" | "researcher"} */ mode) {
  document.body.dataset.mode = mode;
  const sw = $("mode-switch");
  sw.setAttribute("aria-pressed", String(mode === "researcher"));
  sw.textContent = mode === "researcher" ? "Researcher view: on (checksums, provenance, every field)" : "Researcher view: off (plain words)";
  for (const d of document.querySelectorAll("details.more")) if (d instanceof HTMLDetailsElement) d.open = mode === "researcher";
  try { localStorage.setItem(KEY, mode); } catch { /* private windows: the mode lasts for this visit */ }
}

/** Shows term `id`'s explanation under the element that asked; the same click again closes it. */
function explain(/** @type {HTMLElement} */ el) {
  const pop = $("glossary-pop");
  const id = /** @type {keyof typeof TERMS} */ (el.dataset.term);
  const open = el.getAttribute("aria-expanded") === "true";
  for (const t of document.querySelectorAll("[data-term]")) t.setAttribute("aria-expanded", "false");
  if (open || !TERMS[id]) { pop.hidden = true; return; }
  const [name, text] = TERMS[id];
  pop.innerHTML = "";
  const title = document.createElement("strong");
  title.textContent = `${name}: `;
  pop.append(title, text, " ");
  const close = document.createElement("button");
  close.type = "button"; close.className = "small"; close.textContent = "Close";
  close.addEventListener("click", () => { pop.hidden = true; el.setAttribute("aria-expanded", "false"); el.focus(); });
  pop.append(close);
  const r = el.getBoundingClientRect();
  pop.style.left = `${Math.max(8, Math.min(window.innerWidth - 340, r.left + window.scrollX))}px`;
  pop.style.top = `${r.bottom + window.scrollY + 4}px`;
  pop.hidden = false;
  el.setAttribute("aria-expanded", "true");
}

/** Makes every marked term a button that explains it, and wires the mode switch. */
export function bindGlossary() {
  for (const el of document.querySelectorAll("[data-term]")) {
    if (!(el instanceof HTMLElement)) continue;
    el.setAttribute("role", "button");
    el.tabIndex = 0;
    el.setAttribute("aria-expanded", "false");
    el.setAttribute("aria-controls", "glossary-pop");
    el.title = "What is this? Click for an explanation";
    el.addEventListener("click", () => explain(el));
    el.addEventListener("keydown", (e) => { if (e.key === "Enter" || e.key === " ") { e.preventDefault(); explain(el); } });
  }
  document.addEventListener("keydown", (e) => {
    if (e.key === "Escape" && !$("glossary-pop").hidden) {
      $("glossary-pop").hidden = true;
      const open = document.querySelector('[data-term][aria-expanded="true"]');
      open?.setAttribute("aria-expanded", "false");
      if (open instanceof HTMLElement) open.focus();
    }
  });
  $("mode-switch").addEventListener("click", () => setMode(document.body.dataset.mode === "researcher" ? "learning" : "researcher"));
  setMode(savedMode());
}
