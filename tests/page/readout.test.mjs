// The map's pointer readout: hemispheres instead of signed degrees east, and the mission
// grid's depth and class at the nearest node.
import { test } from "node:test";
import assert from "node:assert/strict";
import { lonLatText, pointerText } from "../../web/app/readout.js";

test("west and south read as such", () => {
  assert.equal(lonLatText(-87.5, 29.25), "29.250°N 87.500°W");
  assert.equal(lonLatText(12.25, -4.5), "4.500°S 12.250°E");
});

test("the nearest node's depth and class follow the position", () => {
  const built = /** @type {any} */ ({
    grid: { lon: { start: -88, step: 0.5, len: 3 }, lat: { start: 29, step: 0.5, len: 2 } },
    depths: Float32Array.from([100, 12, -5, 250, 300, NaN]),
    classes: Uint8Array.from([0, 1, 2, 0, 3, 4]),
  });
  assert.equal(pointerText({ built }, -87.9, 29.1), "29.100°N 87.900°W · depth 100 m · open water");
  assert.equal(pointerText({ built }, -87.4, 29.0), "29.000°N 87.400°W · depth 12 m · shallow water");
  assert.equal(pointerText({ built }, -87.0, 29.1), "29.100°N 87.000°W · 5 m above sea level · land");
  assert.equal(pointerText({ built }, -87.5, 29.5), "29.500°N 87.500°W · depth 300 m · no-go zone");
  assert.equal(pointerText({ built }, -87.0, 29.5), "29.500°N 87.000°W · no relief data");
  assert.equal(pointerText({ built }, -89.0, 29.5), "29.500°N 89.000°W · outside the mission grid");
  assert.equal(pointerText({ built: null }, -89.0, 29.5), "29.500°N 89.000°W");
});
