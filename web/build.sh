#!/usr/bin/env bash
# Builds the explorer's web page into web/dist/: index.html, the JS glue and the wasm module,
# plain files any static host serves. Needs the Rust toolchain with the wasm32-unknown-unknown
# target (`rustup target add wasm32-unknown-unknown`); wasm-bindgen-cli, pinned to the
# `wasm-bindgen` version in Cargo.lock (the glue must match the library exactly), is installed
# from crates.io into a cache folder the first time.
#
#   web/build.sh                          # then: python3 -m http.server -d web/dist
#
# CSPACE_WEB_TOOLS: where wasm-bindgen-cli is installed (default ~/.cache/cspace/web-tools,
# outside the clone, so a fresh clone or a cleaned target reuses it);
# CSPACE_WASM_TARGET_DIR: the cargo target dir of the wasm build (default target/wasm, apart
# from the native builds, so neither invalidates the other).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
version="$(awk '$0 == "name = \"wasm-bindgen\"" { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)"
test -n "$version" || { echo "web/build.sh: no wasm-bindgen in Cargo.lock" >&2; exit 1; }
tools="${CSPACE_WEB_TOOLS:-${XDG_CACHE_HOME:-$HOME/.cache}/cspace/web-tools}"
bindgen="$tools/bin/wasm-bindgen"
if [ "$("$bindgen" --version 2>/dev/null || true)" != "wasm-bindgen $version" ]; then
    echo "== installing wasm-bindgen-cli $version into $tools"
    # Its own target dir: a native build of the CLI's dependencies, kept apart from the project's.
    # --locked: the CLI's own Cargo.lock. Where the registry lacks a version it pins (an index
    # mirror behind crates.io, a yanked crate), the newest compatible versions are taken instead.
    install() {
        CARGO_TARGET_DIR="$tools/build" cargo install --quiet --root "$tools" "$@" \
            wasm-bindgen-cli --version "=$version"
    }
    install --locked || { echo "== not as locked; resolving wasm-bindgen-cli's dependencies anew"; install; }
    rm -rf "$tools/build"
fi
export CARGO_TARGET_DIR="${CSPACE_WASM_TARGET_DIR:-$root/target/wasm}"
echo "== cargo build (wasm32-unknown-unknown, release, --features web)"
# `cargo rustc --crate-type cdylib`: the explorer stays an rlib for every native build.
cargo rustc --release --locked -p cspace-explorer --lib --target wasm32-unknown-unknown \
    --features web --crate-type cdylib
wasm="$CARGO_TARGET_DIR/wasm32-unknown-unknown/release/cspace_explorer.wasm"
out="$root/web/dist"
rm -rf "$out"
mkdir -p "$out"
"$bindgen" --target web --no-typescript --out-dir "$out" --out-name cspace_explorer "$wasm"
cp web/index.html "$out/index.html"
ls -l "$out"
