// The 2D map's colour bar for a science or reference slice: the colours the map paints
// with, from the slice's smallest to its largest value, "nice" ticks (1, 2 or 5 × 10ⁿ
// apart, at most six) and the unit in the title. Pure: the ticks and the bar's HTML are
// computed here and node-tested (tests/page/colourbar.test.mjs); maplayers.js shows it.

/**
 * Tick values between `lo` and `hi`, spaced 1, 2 or 5 × 10ⁿ, at most `max` of them.
 * @param {number} lo
 * @param {number} hi
 * @returns {number[]}
 */
export function niceTicks(lo, hi, max = 6) {
  if (!(Number.isFinite(lo) && Number.isFinite(hi))) return [];
  // A range at the scale of rounding (a flat field) has one tick, not a loop of steps
  // too small to move a float.
  if (hi - lo <= 1e-9 * Math.max(Math.abs(lo), Math.abs(hi), 1e-300)) return [lo];
  const raw = (hi - lo) / Math.max(1, max - 1);
  const p = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 5, 10].map((m) => m * p).find((s) => Math.floor(hi / s) - Math.ceil(lo / s) + 1 <= max) ?? 10 * p;
  const out = [];
  for (let k = Math.ceil(lo / step); k * step <= hi + step * 1e-9 && out.length <= max; k++) out.push(Number((k * step).toPrecision(12)));
  return out;
}

/** A tick's label with as many decimals as its step needs. */
export function tickLabel(/** @type {number} */ v, /** @type {number} */ step) {
  const decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  return v.toFixed(decimals);
}

/**
 * The bar's inner HTML: a title, the gradient (`colours` at 0, ¼, ½, ¾, 1 of the range, as
 * CSS colours) and the ticks at their places.
 * @param {string} title  already escaped
 * @param {number} lo
 * @param {number} hi
 * @param {string[]} colours
 */
export function barHtml(title, lo, hi, colours) {
  const ticks = niceTicks(lo, hi);
  const step = ticks.length > 1 ? ticks[1] - ticks[0] : Math.abs(lo) || 1;
  const at = (/** @type {number} */ v) => (hi > lo ? ((v - lo) / (hi - lo)) * 100 : 0);
  return `<span class="map-bar-title">${title}</span>
    <span class="map-bar-ramp" style="background: linear-gradient(90deg, ${colours.join(", ")})"></span>
    <span class="map-bar-ticks">${ticks.map((t) => `<span style="left: ${at(t).toFixed(2)}%">${tickLabel(t, step)}</span>`).join("")}</span>`;
}
