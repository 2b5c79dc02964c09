#!/usr/bin/env bash
# Installs what the build and tests need, only when missing, at pinned versions.
# Safe to run repeatedly: on a warm machine it checks and returns in seconds.
#   scripts/setup.sh           Rust wasm target, wasm-bindgen CLI, wasm-pack, npm tools (binaryen's
#                              wasm-opt, playwright-core; package-lock.json pins them)
#   scripts/setup.sh browser   also Debian's chromium
#   (always) Mesa's Vulkan drivers (lavapipe) for the Mission View's offscreen tests
set -euo pipefail
cd "$(dirname "$0")/.."

WASM_BINDGEN_VERSION=0.2.130 # must equal the wasm-bindgen crate in Cargo.lock
WASM_PACK_VERSION=0.13.1

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi

if [ "$(wasm-bindgen --version 2>/dev/null || true)" != "wasm-bindgen $WASM_BINDGEN_VERSION" ]; then
  # No --locked: a dependency locked upstream is missing from this registry (TOOLCHAIN.md).
  cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
fi

# `wasm-pack test --node` runs the wasm tests (scripts/test.sh); it uses the wasm-bindgen
# above, found on PATH at the locked version, so it downloads nothing.
if [ "$(wasm-pack --version 2>/dev/null || true)" != "wasm-pack $WASM_PACK_VERSION" ]; then
  cargo install wasm-pack --version "$WASM_PACK_VERSION" --locked
fi

# npm tools: reinstall when any pinned version differs from what node_modules holds.
stale=$(node -e '
  const want = require("./package.json").devDependencies;
  const have = (n) => { try { return require("./node_modules/" + n + "/package.json").version; } catch { return ""; } };
  console.log(Object.entries(want).some(([n, v]) => have(n) !== v) ? "yes" : "no");')
if [ "$stale" = yes ]; then
  npm ci --no-audit --no-fund
fi

# The Mission View's native tests render offscreen through Vulkan: Mesa's lavapipe.
if [ ! -e /usr/share/vulkan/icd.d/lvp_icd.x86_64.json ] && [ ! -e /usr/share/vulkan/icd.d/lvp_icd.json ]; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq mesa-vulkan-drivers >/dev/null
fi

if [ "${1:-}" = "browser" ] && [ ! -x /usr/bin/chromium ]; then
  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
fi
