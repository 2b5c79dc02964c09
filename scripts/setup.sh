#!/usr/bin/env bash
# Installs what the build and tests need, only when missing, at pinned versions.
# Safe to run repeatedly: on a warm machine it checks and returns in seconds.
#   scripts/setup.sh           Rust wasm target and wasm-bindgen CLI
#   scripts/setup.sh browser   also npm tools (playwright-core) and Debian's chromium
set -euo pipefail
cd "$(dirname "$0")/.."

WASM_BINDGEN_VERSION=0.2.130 # must equal the wasm-bindgen crate in Cargo.lock

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  rustup target add wasm32-unknown-unknown
fi

if [ "$(wasm-bindgen --version 2>/dev/null || true)" != "wasm-bindgen $WASM_BINDGEN_VERSION" ]; then
  # No --locked: a dependency locked upstream is missing from this registry (TOOLCHAIN.md).
  cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
fi

if [ "${1:-}" = "browser" ]; then
  pinned=$(node -p 'require("./package.json").devDependencies["playwright-core"]')
  installed=$(node -p 'try { require("./node_modules/playwright-core/package.json").version } catch { "" }')
  if [ "$installed" != "$pinned" ]; then
    npm ci --no-audit --no-fund
  fi
  if [ ! -x /usr/bin/chromium ]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null
  fi
fi
