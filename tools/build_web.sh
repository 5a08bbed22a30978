#!/usr/bin/env bash
# Builds the app as a web page: a folder of static files (index.html, quadgait.js and
# quadgait_bg.wasm) to serve from anywhere, e.g. `python3 -m http.server -d OUT_DIR 8000`.
# Usage: bash tools/build_web.sh [OUT_DIR]   (default: target/web/site)
# Needs the wasm32 target (`rustup target add wasm32-unknown-unknown`) and wasm-bindgen-cli at
# the version of the wasm-bindgen crate in Cargo.lock (docs/app.md, "In a browser").
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/target/web/site}
if [[ $# -gt 1 ]]; then
    echo "usage: bash tools/build_web.sh [OUT_DIR]" >&2
    exit 2
fi
if [[ -e $out && ! -d $out ]]; then
    echo "build_web: $out exists and is not a folder" >&2
    exit 2
fi

# The CLI must match the crate byte for byte in its glue's protocol: same version.
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' \
    "$root/Cargo.lock")
if ! command -v wasm-bindgen >/dev/null 2>&1; then
    echo "build_web: wasm-bindgen not found; install it: cargo install wasm-bindgen-cli --version $want" >&2
    exit 1
fi
have=$(wasm-bindgen --version | awk '{ print $2 }')
if [[ $have != "$want" ]]; then
    echo "build_web: wasm-bindgen $have, but Cargo.lock has $want; install it: cargo install wasm-bindgen-cli --version $want" >&2
    exit 1
fi
if command -v rustup >/dev/null 2>&1 &&
    ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
    echo "build_web: the wasm32 target is missing; add it: rustup target add wasm32-unknown-unknown" >&2
    exit 1
fi

# Its own target folder, so it neither waits on nor invalidates the native build's.
target=${CARGO_TARGET_DIR:-$root/target/web}
CARGO_TARGET_DIR=$target cargo build --quiet --release --locked \
    --target wasm32-unknown-unknown -p quadgait-web --manifest-path "$root/Cargo.toml"
mkdir -p "$out"
wasm-bindgen --target web --no-typescript --out-name quadgait --out-dir "$out" \
    "$target/wasm32-unknown-unknown/release/quadgait_web.wasm"
cp "$root/crates/quadgait-web/static/index.html" "$out/index.html"
echo "build_web: wrote $out ($(du -sh "$out" | cut -f1)); serve it: python3 -m http.server -d $out 8000"
