// A generator's parameter form, built from what the core says about it: the preset's
// values give the fields and their starting values, the core's JSON Schema (where the
// generator has one) gives each field's description, and the names carry their units
// (`width_m`, `drift_u_mps`). Reading the form back walks the same preset, so the object
// handed to the core has exactly the preset's keys; a field that is not a number is
// refused by name before anything is committed. No generator is named here: adding one
// to the core's registry adds it to the page.

/**
 * @typedef {{description?: string, properties?: Record<string, Schema>, $ref?: string,
 *   definitions?: Record<string, Schema>, allOf?: Schema[]}} Schema
 */

const UNITS = { per_m: "/m", per_s: "/s", deg_per_h: "°/h", mps: "m/s", deg: "°", km: "km", m: "m", s: "s", h: "h" };

/** `center.lon_deg` → "center › lon (°)", `drift_u_mps` → "drift u (m/s)". */
export function labelOf(/** @type {string} */ path) {
  return path.split(".").map((part) => {
    const m = /^(.*?)_(per_m|per_s|deg_per_h|mps|deg|km|m|s|h)$/.exec(part);
    const unit = m ? UNITS[/** @type {keyof typeof UNITS} */ (m[2])] : "";
    return m ? `${m[1].replaceAll("_", " ")} (${unit})` : part.replaceAll("_", " ");
  }).join(" › ");
}

/** The schema of `key` under `schema`, following one `$ref` into the root's definitions. */
function child(/** @type {Schema | undefined} */ schema, /** @type {string} */ key, /** @type {Schema | undefined} */ root) {
  const p = schema?.properties?.[key];
  const ref = p?.$ref ?? p?.allOf?.[0]?.$ref;
  if (ref && root?.definitions) return { ...root.definitions[ref.replace("#/definitions/", "")], description: p?.description };
  return p;
}

/**
 * The editable leaves of `values`: `[path, value, description]`, in the preset's order.
 * Strings (a generator's tag) are not editable and are kept as they are.
 * @param {Record<string, unknown>} values
 * @param {Schema | null} schema
 * @returns {[string, number | boolean | null, string][]}
 */
export function leaves(values, schema, prefix = "", root = schema ?? undefined) {
  /** @type {[string, number | boolean | null, string][]} */
  const out = [];
  for (const [key, v] of Object.entries(values)) {
    const path = prefix ? `${prefix}.${key}` : key;
    const s = child(schema ?? undefined, key, root);
    if (v !== null && typeof v === "object" && !Array.isArray(v)) {
      out.push(...leaves(/** @type {Record<string, unknown>} */ (v), s ?? null, path, root));
    } else if (typeof v === "number" || typeof v === "boolean" || v === null) {
      out.push([path, v, s?.description ?? ""]);
    }
  }
  return out;
}

/**
 * `template` with each editable leaf replaced by what `read(path)` gives: a number from
 * its text, a boolean as is; an empty text is `null` where the preset had `null`.
 * Throws an Error naming the first field that is not a finite number.
 * @param {Record<string, unknown>} template
 * @param {(path: string) => string | boolean} read
 * @returns {Record<string, unknown>}
 */
export function collect(template, read, prefix = "") {
  /** @type {Record<string, unknown>} */
  const out = {};
  for (const [key, v] of Object.entries(template)) {
    const path = prefix ? `${prefix}.${key}` : key;
    if (v !== null && typeof v === "object" && !Array.isArray(v)) {
      out[key] = collect(/** @type {Record<string, unknown>} */ (v), read, path);
    } else if (typeof v === "boolean") {
      out[key] = Boolean(read(path));
    } else if (typeof v === "number" || v === null) {
      const text = String(read(path)).trim();
      if (text === "" && v === null) { out[key] = null; continue; }
      const n = Number(text);
      if (text === "" || !Number.isFinite(n)) throw new Error(`${labelOf(path)} must be a number, not “${text}”`);
      out[key] = n;
    } else {
      out[key] = v;
    }
  }
  return out;
}

const esc = (/** @type {string} */ s) => s.replace(/[&<>"]/g, (c) => `&#${c.charCodeAt(0)};`);

/**
 * Fills `container` with one labelled input per editable leaf of `values`.
 * @param {HTMLElement} container
 * @param {Record<string, unknown>} values
 * @param {Schema | null} schema
 */
export function renderParams(container, values, schema) {
  container.innerHTML = leaves(values, schema).map(([path, v, help]) => {
    const id = `${container.id}-${path.replaceAll(".", "-")}`;
    const title = help ? ` title="${esc(help)}"` : "";
    const input = typeof v === "boolean"
      ? `<input id="${id}" data-param="${esc(path)}" type="checkbox"${v ? " checked" : ""}>`
      : `<input id="${id}" data-param="${esc(path)}" type="text" inputmode="decimal" size="9" value="${v === null ? "" : String(v)}">`;
    return `<label${title}>${esc(labelOf(path))} ${input}</label>`;
  }).join("");
  container.dataset.template = JSON.stringify(values);
}

/** The parameters in `container`'s form, or throws naming the field that is wrong. */
export function readParams(/** @type {HTMLElement} */ container) {
  const template = JSON.parse(container.dataset.template || "{}");
  return collect(template, (path) => {
    const el = /** @type {HTMLInputElement | null} */ (container.querySelector(`[data-param="${path}"]`));
    if (!el) return "";
    return el.type === "checkbox" ? el.checked : el.value;
  });
}
