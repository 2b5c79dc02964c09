// Reading a file on a web server in pieces, from a worker: synchronous HTTP requests are
// allowed there, so the wasm readers can ask for `(offset, length)` and get the bytes back
// at once. Used by files-worker.js (Inspect files, and a COG relief for the Bathymetry
// tab). The server must answer HTTP Range requests, as static hosts do.

/** @typedef {(offset: number, length: number) => Uint8Array} RangeReader */

/** A reader that fetches `[offset, offset + length)` of `url` with one Range request. */
export function httpReader(/** @type {string} */ url) {
  return /** @type {RangeReader} */ ((offset, length) => {
    const xhr = new XMLHttpRequest();
    xhr.open("GET", url, false);
    xhr.responseType = "arraybuffer";
    xhr.setRequestHeader("Range", `bytes=${offset}-${offset + length - 1}`);
    xhr.send();
    if (xhr.status !== 206) throw new Error(`${url}: the server answered ${xhr.status} to a range request (it must support HTTP Range)`);
    return new Uint8Array(xhr.response);
  });
}

/** The length of `url` from a HEAD request. */
export function httpLength(/** @type {string} */ url) {
  const xhr = new XMLHttpRequest();
  xhr.open("HEAD", url, false);
  xhr.send();
  const len = Number(xhr.getResponseHeader("content-length"));
  if (xhr.status !== 200 || !Number.isFinite(len)) throw new Error(`${url}: HEAD gave status ${xhr.status} and no length`);
  return len;
}
