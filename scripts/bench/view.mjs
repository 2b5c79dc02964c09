// Mission View in headless Chromium (SwiftShader): frame time and draw calls for a 1024² and
// a 4096² fixture terrain with a 10,000-state trajectory, on WebGL2 and on WebGPU, 960 × 640.
// `node scripts/bench/view.mjs [frames]` after scripts/build-web.sh; numbers go in BENCHMARKS.md.
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { startStaticServer } from "../static-server.mjs";
import { WEBGPU, launch } from "../../tests/browser/harness.mjs";

const root = fileURLToPath(new URL("../../", import.meta.url));
const frames = Number(process.argv[2] || 20);
const { server, url } = await startStaticServer(join(root, "web/dist"));
const browser = await launch(WEBGPU);
try {
  for (const backend of ["webgl2", "webgpu"]) {
    for (const cells of [1024, 4096]) {
      const page = await browser.newPage({ viewport: { width: 1000, height: 700 } });
      const t0 = Date.now();
      await page.goto(`${url}view.html?fixture=bench-${cells + 1}&backend=${backend}&w=960&h=640`);
      const info = await page.evaluate(() => window.viewReady);
      if (info.error) { console.log(`${backend} ${cells}²: ${info.error}`); await page.close(); continue; }
      const ready_ms = Date.now() - t0;
      const b = await page.evaluate((n) => window.viewClient.request("bench", { frames: n, orbit: true }), frames);
      console.log(`${backend} ${cells}²: open + scene ${ready_ms} ms; frame ${b.frame_median_ms.toFixed(1)} ms to GPU completion (submit ${b.submit_median_ms.toFixed(1)} ms; medians of ${frames}); ${b.draw_calls} draw calls, ${b.tiles} tiles, ${b.triangles} triangles`);
      await page.close();
    }
  }
} finally {
  await browser.close();
  server.close();
}
