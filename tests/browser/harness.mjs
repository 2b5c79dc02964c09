// What the browser tests and the page benchmark share: Debian's chromium headless with the
// flags this machine needs (its closed network refuses Chromium's background connections),
// checks that print ok/FAIL, console errors collected per page, and the exit status.
import { existsSync } from "node:fs";
import { mkdir } from "node:fs/promises";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { chromium } from "playwright-core";

/** The repository, and the folder the browser tests write their screenshots and files to. */
export const root = fileURLToPath(new URL("../../", import.meta.url));
export const out = join(root, "target/browser");

/** Makes `out` and finds the CLI the tests compare the page with (debug, else release). */
export async function workspace() {
  await mkdir(out, { recursive: true });
  const cli = ["target/debug/glider-range", "target/release/glider-range"].map((p) => join(root, p)).find(existsSync);
  if (!cli) throw new Error("build the CLI first (cargo build -p glider_cli)");
  return { root, out, cli };
}

const ARGS = ["--no-sandbox", "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync"];

/** The flags WebGPU needs on SwiftShader (../shared/TOOLCHAIN.md); WebGL2 works under them too. */
export const WEBGPU = ["--enable-unsafe-webgpu", "--enable-features=Vulkan", "--use-vulkan=swiftshader", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"];

/** Launches headless chromium with `extra` flags after the common ones. */
export function launch(extra = []) {
  return chromium.launch({ executablePath: "/usr/bin/chromium", args: [...ARGS, ...extra] });
}

/** A check list: `check(ok, what)`, `watch(page)` for console errors, `finish()` to exit 1 on any failure. */
export function checks() {
  const failures = [], errors = [];
  return {
    check(ok, what) {
      console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
      if (!ok) failures.push(what);
    },
    watch(page) {
      page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
      page.on("pageerror", (e) => errors.push(String(e)));
    },
    /** Console errors other than the missing favicon and any text in `allowed`. */
    consoleErrors(allowed = []) {
      return errors.filter((e) => !e.includes("favicon") && !allowed.some((a) => e.includes(a)));
    },
    finish() {
      if (failures.length) {
        console.error(`${failures.length} browser check(s) failed`);
        process.exit(1);
      }
    },
  };
}
