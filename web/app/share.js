// Share links: a spec travels in the URL hash as deflate-raw + base64url (`#spec=…`), so a
// link re-opens the same experiment elsewhere. Specs holding imported grids are too long
// for a link and are refused with the reason (download spec.json or the bundle instead).
// Pure apart from the platform's CompressionStream, so node's test runner checks it.

/** Longest share link we hand out; specs with imported grids go by bundle instead. */
export const MAX_HASH_CHARS = 60000;

/**
 * @param {Uint8Array} bytes
 * @param {CompressionStream | DecompressionStream} stream
 */
async function pipe(bytes, stream) {
  const out = new Blob([/** @type {Uint8Array<ArrayBuffer>} */ (bytes)]).stream().pipeThrough(stream);
  return new Uint8Array(await new Response(out).arrayBuffer());
}

function toBase64Url(/** @type {Uint8Array} */ bytes) {
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

function fromBase64Url(/** @type {string} */ text) {
  const b = atob(text.replace(/-/g, "+").replace(/_/g, "/"));
  return Uint8Array.from(b, (c) => c.charCodeAt(0));
}

/**
 * `#spec=…` for a spec (JSON text); throws, saying what to do instead, when the link would
 * be longer than `MAX_HASH_CHARS`.
 */
export async function hashFor(/** @type {string} */ specText) {
  const packed = await pipe(new TextEncoder().encode(specText), new CompressionStream("deflate-raw"));
  const hash = `#spec=${toBase64Url(packed)}`;
  if (hash.length > MAX_HASH_CHARS) {
    throw new Error(`This experiment holds imported grids (${(specText.length / 1024).toFixed(0)} KiB of spec); a link would be too long. Download spec.json or the bundle instead.`);
  }
  return hash;
}

/** The spec text in a `#spec=…` hash, or null when there is none; throws when it is damaged. */
export async function specFromHash(/** @type {string} */ hash) {
  const m = /^#spec=([A-Za-z0-9_-]+)$/.exec(hash || "");
  if (!m) return null;
  try {
    const bytes = await pipe(fromBase64Url(m[1]), new DecompressionStream("deflate-raw"));
    return new TextDecoder().decode(bytes);
  } catch {
    throw new Error("the link's #spec is damaged (it does not decompress); the saved session was kept");
  }
}
