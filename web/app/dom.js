// Small DOM helpers the page's modules share: elements by id (a missing or mistyped id
// throws at once instead of failing later on null), form values, HTML escaping, select
// options, a dropped file read by the worker (refused by size before reading), the tab's
// alert paragraph for a commit's outcome, and where focus goes when a row it sat on is
// deleted. Nothing here knows the experiment.

/** The element with `id`; throws when there is none. */
export function $(/** @type {string} */ id) {
  const el = document.getElementById(id);
  if (!el) throw new Error(`the page has no element #${id}`);
  return el;
}

const MAX_FILE_BYTES = 256 * 1024 * 1024;

/** @typedef {HTMLInputElement | HTMLSelectElement | HTMLTextAreaElement} Field */

/** The form control with `id` (input, select or textarea). */
export function field(/** @type {string} */ id) {
  const el = $(id);
  if (!(el instanceof HTMLInputElement || el instanceof HTMLSelectElement || el instanceof HTMLTextAreaElement)) {
    throw new Error(`#${id} is a ${el.tagName}, not a form control`);
  }
  return /** @type {Field} */ (el);
}

/** The `<input>` with `id` (checkboxes, ranges, files). */
export function input(/** @type {string} */ id) {
  const el = $(id);
  if (!(el instanceof HTMLInputElement)) throw new Error(`#${id} is a ${el.tagName}, not an input`);
  return el;
}

/** The `<button>` with `id`. */
export function button(/** @type {string} */ id) {
  const el = $(id);
  if (!(el instanceof HTMLButtonElement)) throw new Error(`#${id} is a ${el.tagName}, not a button`);
  return el;
}

/** A control's value as text. */
export const value = (/** @type {string} */ id) => field(id).value;

/** A control's value as a number (`Number("")` is 0, as the forms have always read it). */
export const num = (/** @type {string} */ id) => Number(field(id).value);

/** Text for HTML: `&`, `<`, `>` and `"` escaped. */
export const esc = (/** @type {unknown} */ s) =>
  String(s).replace(/[&<>"]/g, (c) => /** @type {Record<string, string>} */ ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);

/** Sets the text of the element `id`. */
export function say(/** @type {string} */ id, /** @type {string} */ text) {
  $(id).textContent = text;
}

/**
 * Fills a select with `values` (shown through `label`) unless it already holds that many
 * options, so a chosen value survives a refresh.
 * @param {string} id
 * @param {readonly string[]} values
 * @param {(v: string) => string} [label]
 */
export function fillSelect(id, values, label = (v) => v) {
  const el = $(id);
  if (!(el instanceof HTMLSelectElement)) throw new Error(`#${id} is not a select`);
  if (el.options.length === values.length) return;
  el.innerHTML = values.map((v) => `<option value="${esc(v)}">${esc(label(v))}</option>`).join("");
}

/** The `data-*` attribute `key` of the element an event hit, or undefined. */
export function dataOf(/** @type {Event} */ e, /** @type {string} */ key) {
  return e.target instanceof HTMLElement ? e.target.dataset[key] : undefined;
}

/**
 * Shows a commit's outcome in the tab's alert paragraph `errorId`: cleared when the edit
 * was applied, the reason when it was refused. Returns whether it was applied.
 * @param {import("./store.js").Store} store
 * @param {(copy: import("./types.js").Spec) => import("./types.js").Spec | void} edit
 * @param {string | null} errorId
 * @param {string} [what]  what the refusal says is kept ("window", "route", …)
 */
export async function commitIn(store, edit, errorId, what) {
  const origin = focused();
  const outcome = await store.commit(edit, what);
  const text = outcome.ok ? "" : outcome.message;
  if (errorId) refuse(errorId, origin, text);
  else sayNear(origin, text);
  return outcome.ok;
}

/** The control that made an edit (a refusal is shown beside it too), or null. */
export function focused() {
  return document.activeElement instanceof HTMLElement && document.activeElement !== document.body ? document.activeElement : null;
}

/**
 * Shows `text` right after `origin` (its label, where it has one), where the eye is when
 * a click or an entry is refused; an empty text removes it. The tab's alert paragraph
 * says the same for screen readers, so this copy is hidden from them.
 * @param {HTMLElement | null} origin
 * @param {string} text
 * @returns {boolean}  whether a copy was placed
 */
export function sayNear(origin, text) {
  for (const old of document.querySelectorAll(".near-error")) old.remove();
  if (!origin || !text) return false;
  const anchor = origin.closest("label") ?? origin;
  const p = document.createElement("p");
  p.className = "near-error error";
  p.setAttribute("aria-hidden", "true");
  p.textContent = text;
  anchor.insertAdjacentElement("afterend", p);
  return true;
}

/**
 * A refusal that is not an edit (a button asked for something it cannot have yet): in the
 * tab's alert paragraph, and beside the control that asked, where the eye is.
 * @param {string} alertId
 * @param {HTMLElement | null} origin
 * @param {string} text
 */
export function refuse(alertId, origin, text) {
  say(alertId, text);
  // One copy on screen: beside the control when there is one, the alert line then kept
  // for screen readers only (the copy beside the control is hidden from them).
  $(alertId).classList.toggle("aloud-only", sayNear(origin, text));
}

/**
 * After deleting row `k` of a list re-rendered from the spec, focus stays in the list: on
 * the delete button (`[data-key="…"]`) now at `k`, else the last one, else `fallbackId`.
 * @param {string} containerId
 * @param {string} key  the data attribute's name as in HTML (`wp-del`)
 * @param {number} k
 * @param {string} fallbackId
 */
export function focusAfterDelete(containerId, key, k, fallbackId) {
  const buttons = [...$(containerId).querySelectorAll(`[data-${key}]`)];
  const next = /** @type {HTMLElement | undefined} */ (buttons[Math.min(k, buttons.length - 1)]);
  (next ?? $(fallbackId)).focus();
}

/**
 * Reads a dropped file in the files worker with `op`; refuses oversized files before reading
 * them. Returns the file and the worker's answer, or null after saying why in `errorId`.
 * @template {"importRelief" | "importCurrents" | "importScience" | "importPlan"} K
 * @param {import("./store.js").Store} store
 * @param {string} inputId
 * @param {string} errorId
 * @param {K} op
 * @param {object} [extra]  more arguments for the worker (the spec)
 * @returns {Promise<[File, import("./types.js").Replies[K]] | null>}
 */
export async function dropped(store, inputId, errorId, op, extra = {}) {
  const el = input(inputId);
  const file = el.files?.[0];
  el.value = "";
  if (!file) return null;
  if (file.size > MAX_FILE_BYTES) {
    refuse(errorId, el, `${file.name} is ${(file.size / 1048576).toFixed(0)} MiB; the page reads files up to ${MAX_FILE_BYTES / 1048576} MiB. Cut it with ncks or gdal_translate first. Nothing was changed.`);
    return null;
  }
  try {
    // The files worker reads it; what it needs of the experiment beyond the spec (the
    // mission grid, the science units) the science worker answers.
    const context = op === "importCurrents" || op === "importScience"
      ? await store.client.request("importContext", { spec: store.specText() }) : undefined;
    return [file, await store.files.request(op, { file, context, ...extra })];
  } catch (e) {
    // Beside the drop zone as well: the tab's alert line can be a screen further down.
    refuse(errorId, el, `${file.name} was not read: ${e instanceof Error ? e.message : e}. Nothing was changed.`);
    return null;
  }
}

/**
 * Makes the element `id` a drop zone for files: highlighted while files are dragged over
 * it, `take(files)` called with a drop that holds any.
 * @param {string} id
 * @param {(files: FileList) => void} take
 */
export function bindDrop(id, take) {
  const zone = $(id);
  zone.addEventListener("dragover", (e) => { e.preventDefault(); zone.classList.add("over"); });
  zone.addEventListener("dragleave", () => zone.classList.remove("over"));
  zone.addEventListener("drop", (e) => {
    e.preventDefault();
    zone.classList.remove("over");
    if (e.dataTransfer?.files.length) take(e.dataTransfer.files);
  });
}
