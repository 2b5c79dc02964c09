// The map's colour bar: ticks 1, 2 or 5 × 10ⁿ apart inside the range, labels with the
// decimals their step needs, and each tick placed at its share of the range.
import { test } from "node:test";
import assert from "node:assert/strict";
import { barHtml, niceTicks, tickLabel } from "../../web/app/colourbar.js";

test("ticks are nice numbers inside the range, at most six", () => {
  assert.deepEqual(niceTicks(25.754, 27.446), [26, 26.5, 27]);
  assert.deepEqual(niceTicks(0, 1), [0, 0.2, 0.4, 0.6, 0.8, 1]);
  assert.deepEqual(niceTicks(0.031, 0.29), [0.05, 0.1, 0.15, 0.2, 0.25]);
  for (const [lo, hi] of [[-3.2, 41.7], [0.0001, 0.00093], [1000, 1001], [-87.7, -87.1]]) {
    const t = niceTicks(lo, hi);
    assert.ok(t.length >= 2 && t.length <= 6, `${lo}..${hi}: ${t}`);
    assert.ok(t.every((v) => v >= lo - 1e-12 && v <= hi + 1e-12), `${lo}..${hi}: ${t}`);
    const steps = t.slice(1).map((v, k) => v - t[k]);
    const s = steps[0], m = s / 10 ** Math.floor(Math.log10(s));
    assert.ok([1, 2, 5].some((n) => Math.abs(m - n) < 1e-9), `step ${s}`);
    assert.ok(steps.every((d) => Math.abs(d - s) < 1e-9 * s), `even steps ${steps}`);
  }
  assert.deepEqual(niceTicks(2, 2), [2]);
  // A flat field whose range is rounding noise: one tick, at once.
  assert.deepEqual(niceTicks(27.000000000000004, 27.00000000000001), [27.000000000000004]);
  assert.deepEqual(niceTicks(NaN, 1), []);
});

test("labels carry the decimals of their step", () => {
  assert.equal(tickLabel(26.5, 0.5), "26.5");
  assert.equal(tickLabel(0.15, 0.05), "0.15");
  assert.equal(tickLabel(1000, 200), "1000");
});

test("each tick sits at its share of the range", () => {
  const html = barHtml("prior (degC)", 25, 27, ["#000", "#fff"]);
  // Ticks every 0.5 from 25 to 27.
  assert.match(html, /left: 0\.00%">25\.0</);
  assert.match(html, /left: 25\.00%">25\.5</);
  assert.match(html, /left: 100\.00%">27\.0</);
  assert.match(html, /prior \(degC\)/);
});
