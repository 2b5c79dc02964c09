// The share-link codec (web/app/share.js): a spec survives the round trip through the URL
// hash byte for byte, the hash is deflate-raw + base64url as docs/page.md says (checked by
// inflating it with node's zlib, an independent implementation), a damaged hash is refused
// with the page's message, anything that is not `#spec=…` is no link, and a spec too long
// for a link is refused with what to do instead.
import assert from "node:assert/strict";
import { randomBytes } from "node:crypto";
import { readFileSync } from "node:fs";
import { test } from "node:test";
import { deflateRawSync, inflateRawSync } from "node:zlib";
import { MAX_HASH_CHARS, hashFor, specFromHash } from "../../web/app/share.js";

/** `glider-range spec --dive fixed`, as the page holds it. */
const CSF = readFileSync(new URL("./csf-spec.json", import.meta.url), "utf8").trim();

test("a spec survives the round trip through a share link", async () => {
  const hash = await hashFor(CSF);
  assert.match(hash, /^#spec=[A-Za-z0-9_-]+$/);
  assert.equal(await specFromHash(hash), CSF);
});

test("the link is the spec deflated raw and base64url-encoded, without padding", async () => {
  const hash = await hashFor(CSF);
  const bytes = Buffer.from(hash.slice("#spec=".length), "base64url");
  assert.equal(inflateRawSync(bytes).toString("utf8"), CSF);
  assert.ok(hash.length < CSF.length, `the default spec compresses (${hash.length} < ${CSF.length} characters)`);
});

test("non-ASCII text (a zone named in Spanish) survives", async () => {
  const spec = JSON.stringify({ ...JSON.parse(CSF), note: "zona de exclusión — área 51" });
  assert.equal(await specFromHash(await hashFor(spec)), spec);
});

test("a damaged hash is refused with the page's message", async () => {
  const hash = await hashFor(CSF);
  const cut = hash.slice(0, Math.floor(hash.length / 2));
  await assert.rejects(specFromHash(cut), { message: "the link's #spec is damaged (it does not decompress); the saved session was kept" });
  await assert.rejects(specFromHash("#spec=AAAAAAAA"), /damaged/);
});

test("a hash that is not a share link is no link", async () => {
  for (const hash of ["", "#", "#section-2", "#spec=", "#spec=has spaces", "#spec=+/+/", "#other=abc"]) {
    assert.equal(await specFromHash(hash), null, JSON.stringify(hash));
  }
});

test("a spec whose link would pass the length limit is refused, saying to use spec.json or the bundle", async () => {
  // Random hex compresses to about half, and base64 grows it by a third: over the limit.
  const grid = randomBytes(50000).toString("hex");
  const spec = JSON.stringify({ ...JSON.parse(CSF), region: { relief: grid } });
  await assert.rejects(hashFor(spec), (e) => {
    assert.ok(e instanceof Error);
    assert.match(e.message, new RegExp(`^This experiment holds imported grids \\(${(spec.length / 1024).toFixed(0)} KiB of spec\\); a link would be too long\\. Download spec\\.json or the bundle instead\\.$`));
    return true;
  });
});

/** `n` hex digits from a fixed linear congruential sequence: incompressible, and the same every run. */
function noise(/** @type {number} */ n) {
  let x = 1, s = "";
  for (let i = 0; i < n; i++) {
    x = (Math.imul(x, 1103515245) + 12345) >>> 0;
    s += "0123456789abcdef"[x >>> 28];
  }
  return s;
}

test("the limit is on the link's length: handed out up to MAX_HASH_CHARS, refused past it", async () => {
  // zlib's raw deflate (node:zlib, not the page's CompressionStream) predicts each length.
  let handed = 0, refused = 0;
  for (const n of [80000, 82000, 83000, 83100, 83200, 84000, 86000]) {
    const text = JSON.stringify({ grid: noise(n) });
    const predicted = `#spec=${deflateRawSync(Buffer.from(text)).toString("base64url")}`;
    if (predicted.length <= MAX_HASH_CHARS) {
      assert.equal(await hashFor(text), predicted);
      handed++;
    } else {
      await assert.rejects(hashFor(text), /a link would be too long/);
      refused++;
    }
  }
  assert.ok(handed >= 3 && refused >= 2, `both sides of the limit were tried (${handed} handed out, ${refused} refused)`);
});
