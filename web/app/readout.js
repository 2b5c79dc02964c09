// What the map says about the point under the pointer: the position with hemispheres
// (87.500°W, not -87.500°E), the mission grid's depth there and what the masks make of it.
// Pure functions of the state, so node can test them.

import { nearestNode } from "./raster.js";

/** @typedef {import("./store.js").State} State */

const CLASSES = ["open water", "shallow water", "land", "no-go zone", "no relief data"];

/** `-87.5, 29.25` → "29.250°N 87.500°W". */
export function lonLatText(/** @type {number} */ lon, /** @type {number} */ lat) {
  const ns = `${Math.abs(lat).toFixed(3)}°${lat < 0 ? "S" : "N"}`;
  const ew = `${Math.abs(lon).toFixed(3)}°${lon < 0 ? "W" : "E"}`;
  return `${ns} ${ew}`;
}

/**
 * The position, and where it is on the mission grid the depth of the nearest node and
 * its class: "29.250°N 87.500°W · depth 84 m · open water".
 * @param {Pick<State, "built">} st
 * @param {number} lon
 * @param {number} lat
 */
export function pointerText(st, lon, lat) {
  const at = lonLatText(lon, lat);
  const b = st.built;
  if (!b) return at;
  const k = nearestNode(b.grid, lon, lat);
  if (k < 0) return `${at} · outside the mission grid`;
  const d = b.depths[k], c = CLASSES[b.classes[k]] ?? "";
  if (!Number.isFinite(d)) return `${at} · ${c}`;
  return d > 0 ? `${at} · depth ${d.toFixed(0)} m · ${c}` : `${at} · ${(-d).toFixed(0)} m above sea level · ${c}`;
}
