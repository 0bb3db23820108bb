#!/usr/bin/env bash
# Builds the playground into web/pkg/: two release modules of crates/wasm with their JavaScript
# glue (wasm-bindgen-cli at exactly the version crates/wasm pins, installed if missing), shrunk by
# binaryen's wasm-opt: the page's (waylay_wasm, feature `page`) and the tuning worker's
# (waylay_tuner, feature `tuner`), which the page fetches only when Tune is pressed. Beside them:
# the parameter specs the page builds its controls from (specs.json), the paper's scenario, and a
# gzip and a brotli copy of each file for web/serve.sh to send.
set -euo pipefail
cd "$(dirname "$0")/.."
version=$(sed -n 's/^wasm-bindgen = "=\(.*\)"/\1/p' crates/wasm/Cargo.toml)
installed=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$installed" != "$version" ]; then
  echo "installing wasm-bindgen-cli $version (found: ${installed:-none})" >&2
  # Without --locked: with it, resolution fails against this machine's registry. Without its
  # default TLS (rustls and ring, a C build): only the test runner downloads, and it is not used.
  cargo install wasm-bindgen-cli --version "$version" --no-default-features
fi
missing=()
command -v wasm-opt >/dev/null 2>&1 || missing+=(binaryen)
command -v brotli >/dev/null 2>&1 || missing+=(brotli)
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing ${missing[*]} (Debian's packages)" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq "${missing[@]}" >/dev/null
fi
rustup target add wasm32-unknown-unknown >/dev/null 2>&1 || true
out=web/pkg
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# module NAME FEATURE: the crate built with only FEATURE, as $tmp/NAME.js and $tmp/NAME_bg.wasm.
# wasm-opt runs before wasm-bindgen: Debian's binaryen (108) predates the externref table that
# wasm-bindgen adds, and mis-handles it afterwards. The features come from the module's
# target_features section; the names and debug sections go.
# The dependencies' panic locations name their files from the crate's own folder
# (`toml_edit-0.25.21/src/…`) instead of this machine's registry path: the module is then the same
# size wherever CARGO_HOME is, and 2 KB smaller.
registry_prefixes=()
for dir in "${CARGO_HOME:-$HOME/.cargo}"/registry/src/*/; do
  registry_prefixes+=("--remap-path-prefix=$dir=")
done
module() {
  CARGO_ENCODED_RUSTFLAGS=$(IFS=$'\x1f'; echo "${registry_prefixes[*]}") \
    cargo build --profile wasm-release -p waylay-wasm --target wasm32-unknown-unknown \
    --no-default-features --features "$2"
  wasm-opt --flatten --rereloop --merge-similar-functions -Oz -Oz -Oz --converge --strip-debug --strip-producers \
    target/wasm32-unknown-unknown/wasm-release/waylay_wasm.wasm -o "$tmp/$1.wasm"
  wasm-bindgen --target web --no-typescript --out-name "$1" --out-dir "$tmp" "$tmp/$1.wasm"
  rm "$tmp/$1.wasm"
}
module waylay_wasm page
module waylay_tuner tuner
cargo run -q -p waylay-wasm --example specs > "$tmp/specs.json"
cp scenarios/paper-circle.toml "$tmp/paper-circle.toml"
# The robot that takes velocity commands, with its committed robust gains (README, "A robot that
# takes velocity commands").
cp docs/turtlebot3-burger/tuned-30hz.toml "$tmp/turtlebot3-burger.toml"
for f in "$tmp"/*; do
  gzip -9 -k -n "$f"
  brotli -q 11 -k "$f"
done
mkdir -p "$out"
rm -f "$out"/*
mv "$tmp"/* "$out"/
wc -c "$out"/waylay_*_bg.wasm*
