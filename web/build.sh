#!/usr/bin/env bash
# Builds the explorer's web page into web/dist/: index.html, the planning worker's script, the
# JS glue and the wasm module, plain files any static host serves. Needs the Rust toolchain
# with the wasm32-unknown-unknown target (`rustup target add wasm32-unknown-unknown`);
# wasm-bindgen-cli, pinned to the `wasm-bindgen` version in Cargo.lock (the glue must match
# the library exactly), is installed from crates.io into a cache folder the first time.
#
#   web/build.sh                          # then: python3 -m http.server -d web/dist
#
# CSPACE_WEB_TOOLS: where wasm-bindgen-cli is installed (default ~/.cache/cspace/web-tools,
# outside the clone, so a fresh clone or a cleaned target reuses it);
# CARGO_TARGET_DIR: the cargo target dir (default target/, shared with the native builds: the
# wasm build's files sit under wasm32-unknown-unknown/ and its host tools beside them);
# CSPACE_WEB_PROFILE: the cargo profile of the wasm build (default `release`, what the browser
# test and BENCHMARKS.md measured; `web` is the release profile with fat LTO and one codegen
# unit, for a smaller module, not yet measured: its cold build did not finish on the loaded
# machine).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
fail() { echo "web/build.sh: $*" >&2; exit 1; }
version="$(awk '$0 == "name = \"wasm-bindgen\"" { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)"
test -n "$version" || fail "no wasm-bindgen in Cargo.lock"
rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown \
    || fail "the wasm32-unknown-unknown target is not installed (rustup target add wasm32-unknown-unknown)"
tools="${CSPACE_WEB_TOOLS:-${XDG_CACHE_HOME:-$HOME/.cache}/cspace/web-tools}"
bindgen="$tools/bin/wasm-bindgen"
if [ "$("$bindgen" --version 2>/dev/null || true)" != "wasm-bindgen $version" ]; then
    echo "== installing wasm-bindgen-cli $version into $tools"
    # Only the `wasm-bindgen` binary, without default features (its test runner's HTTPS
    # client, rustls and ring, is not needed to generate glue): about half the build. Its own
    # target dir, removed afterwards. --locked first (the CLI's own Cargo.lock); where the
    # registry lacks a version it pins (crates.io's index mirror here lacks webpki-roots
    # 1.0.11, which wasm-bindgen-cli 0.2.130 locks), the newest compatible versions instead.
    install() {
        CARGO_TARGET_DIR="$tools/build" cargo install --quiet --root "$tools" "$@" \
            --no-default-features --bin wasm-bindgen wasm-bindgen-cli --version "=$version"
    }
    install --locked 2>/dev/null || {
        echo "== wasm-bindgen-cli's Cargo.lock does not resolve on this registry; resolving anew"
        install
    } || fail "could not install wasm-bindgen-cli $version from crates.io (see the error above)"
    rm -rf "$tools/build"
fi
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
profile="${CSPACE_WEB_PROFILE:-release}"
echo "== cargo build (wasm32-unknown-unknown, profile $profile, --features web)"
# `cargo rustc --crate-type cdylib`: the explorer stays an rlib for every native build.
cargo rustc --profile "$profile" --locked -p cspace-explorer --lib --target wasm32-unknown-unknown \
    --features web --crate-type cdylib
wasm="$CARGO_TARGET_DIR/wasm32-unknown-unknown/$profile/cspace_explorer.wasm"
test -f "$wasm" || fail "no $wasm after the build"
out="$root/web/dist"
rm -rf "$out"
mkdir -p "$out"
"$bindgen" --target web --no-typescript --out-dir "$out" --out-name cspace_explorer "$wasm"
cp web/index.html "$out/index.html"
cp web/worker.js "$out/worker.js"
ls -l "$out"
echo "== gzip -9 of the wasm module: $(gzip -9c "$out/cspace_explorer_bg.wasm" | wc -c) bytes"
