#!/usr/bin/env bash
# The viewer in a browser: builds the water-ssr-web crate for wasm32-unknown-unknown, runs
# wasm-bindgen --target web, writes the page, and serves or tests it (docs/web.md).
#
#   scripts/web.sh build        build into target-web/site/
#   scripts/web.sh serve [PORT] build, then serve target-web/site/ on http://localhost:PORT/ (8000)
#   scripts/web.sh test         build, then run the headless-Chromium test (tests/web/browser_test.py)
#
# Two ways to build for wasm, chosen in this order:
#   1. rustup's target, where installed (`rustup target add wasm32-unknown-unknown`);
#   2. Debian's rustc-web/cargo-web (apt-get install rustc-web cargo-web lld-22), where the
#      rustup target cannot be installed: their rustc builds the standard library from the
#      source they ship (-Zbuild-std, allowed on this stable compiler by RUSTC_BOOTSTRAP=1).
# Either way the build has its own target folder (target-web/), apart from the native one.
set -euo pipefail
cd "$(dirname "$0")/.."

TARGET_DIR=target-web
SITE="$TARGET_DIR/site"
WASM="$TARGET_DIR/wasm32-unknown-unknown/release/water_ssr_web.wasm"

# The wasm-bindgen CLI must be the exact version of the wasm-bindgen crate in Cargo.lock.
bindgen_version() {
  awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock
}

build_wasm() {
  if command -v rustup >/dev/null 2>&1 && rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
    echo "web.sh: building with rustup's wasm32-unknown-unknown target"
    cargo build --release --target wasm32-unknown-unknown -p water-ssr-web --target-dir "$TARGET_DIR"
  elif [[ -x /usr/bin/rustc && -x /usr/bin/cargo && -d /usr/lib/rustlib/src/rust/library ]]; then
    echo "web.sh: no rustup wasm32 target here; building with Debian's rustc-web (/usr/bin/rustc $(/usr/bin/rustc --version | cut -d' ' -f2)) and -Zbuild-std"
    RUSTC_BOOTSTRAP=1 RUSTC=/usr/bin/rustc PATH=/usr/bin:/bin /usr/bin/cargo build --release \
      -Zbuild-std=std,panic_abort --target wasm32-unknown-unknown -p water-ssr-web --target-dir "$TARGET_DIR"
  else
    echo "web.sh: no way to build for wasm32 here. Either: rustup target add wasm32-unknown-unknown" >&2
    echo "        or (Debian): apt-get install rustc-web cargo-web lld-22" >&2
    exit 1
  fi
}

bindgen() {
  local want have
  want="$(bindgen_version)"
  have="$(wasm-bindgen --version 2>/dev/null | cut -d' ' -f2 || true)"
  if [[ "$have" != "$want" ]]; then
    echo "web.sh: wasm-bindgen $want is needed (found: ${have:-none}); install it with:" >&2
    echo "        cargo install wasm-bindgen-cli --version $want" >&2
    exit 1
  fi
  rm -rf "$SITE"
  mkdir -p "$SITE"
  wasm-bindgen --target web --no-typescript --out-dir "$SITE" "$WASM"
  cp crates/water-ssr-web/page/index.html "$SITE/index.html"
  echo "web.sh: wrote $SITE/ (water_ssr_web_bg.wasm: $(stat -c %s "$SITE/water_ssr_web_bg.wasm") bytes)"
}

cmd="${1:-serve}"
case "$cmd" in
  build)
    build_wasm
    bindgen
    ;;
  serve)
    build_wasm
    bindgen
    port="${2:-8000}"
    echo "web.sh: serving $SITE/ on http://localhost:$port/ (Ctrl-C stops)"
    exec python3 -m http.server "$port" --bind 127.0.0.1 --directory "$SITE"
    ;;
  test)
    build_wasm
    bindgen
    exec python3 tests/web/browser_test.py --site "$SITE"
    ;;
  *)
    echo "usage: scripts/web.sh build | serve [PORT] | test" >&2
    exit 2
    ;;
esac
