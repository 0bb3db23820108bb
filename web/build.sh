#!/usr/bin/env bash
# Builds the playground: the release wasm of crates/wasm and its JavaScript glue in web/pkg/,
# with wasm-bindgen-cli at exactly the version crates/wasm pins (installed if missing).
set -euo pipefail
cd "$(dirname "$0")/.."
version=$(sed -n 's/^wasm-bindgen = "=\(.*\)"/\1/p' crates/wasm/Cargo.toml)
installed=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$installed" != "$version" ]; then
  echo "installing wasm-bindgen-cli $version (found: ${installed:-none})" >&2
  # Without --locked: with it, resolution fails against this machine's registry.
  cargo install wasm-bindgen-cli --version "$version"
fi
rustup target add wasm32-unknown-unknown >/dev/null 2>&1 || true
cargo build --profile wasm-release -p waylay-wasm --target wasm32-unknown-unknown
wasm-bindgen --target web --no-typescript --out-dir web/pkg target/wasm32-unknown-unknown/wasm-release/waylay_wasm.wasm
cp scenarios/paper-circle.toml web/pkg/paper-circle.toml
wc -c web/pkg/waylay_wasm_bg.wasm
