#!/usr/bin/env bash
# The app as a web page (wasm32, WebGPU with a WebGL2 fallback), with no tool that downloads
# binaries from outside the package registries:
#
#   tools/web.sh build          cargo build --profile web --target wasm32-unknown-unknown -p
#                               cgar-app, wasm-bindgen --target web into target/web/ with
#                               index.html, wasm-opt (binaryen from npm, tools/wasm-opt) on the
#                               one .wasm the page loads, and the size budgets: raw ≤ 7 MB,
#                               gzipped ≤ 2.5 MB (CGAR_WASM_OPT="-O2 …" other flags; a failed
#                               budget fails the build)
#   tools/web.sh serve [PORT]   serves target/web/ on http://127.0.0.1:PORT/ (default 8765)
#   tools/web.sh test [OUT]     the browser checks (tools/web-test/check.mjs) in Debian's headless
#                               Chromium against a private server; screenshots into OUT
#                               (default target/web-shots); with CGAR_FAKE_CAMERA=DIR (made by
#                               tools/aruco/fake_camera.py make) Chromium's fake camera plays
#                               DIR/video.y4m into the live AR scene and fake_camera.py check
#                               (run by CGAR_PYTHON, default python3) judges the logged poses
#
# Adds the wasm32-unknown-unknown target through rustup when it is missing (without it the
# build fails with "can't find crate for `core`"); installs wasm-bindgen-cli from crates.io at
# exactly the wasm-bindgen version in Cargo.lock when that one is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=target/web

wasm_bindgen_version() {
  awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock
}

ensure_wasm_bindgen() {
  local want have
  want=$(wasm_bindgen_version)
  have=$(wasm-bindgen --version 2>/dev/null | awk '{ print $2 }' || true)
  if [ "$have" != "$want" ]; then
    echo "== installing wasm-bindgen-cli $want (Cargo.lock's wasm-bindgen; found: ${have:-none})"
    cargo install wasm-bindgen-cli --version "$want" --force
  fi
}

ensure_wasm_target() {
  if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
    echo "== adding the wasm32-unknown-unknown target (rustup target add)"
    rustup target add wasm32-unknown-unknown
  fi
}

case "${1:-build}" in
  build)
    ensure_wasm_target
    ensure_wasm_bindgen
    cargo build --profile web --target wasm32-unknown-unknown -p cgar-app
    rm -rf "$OUT" && mkdir -p "$OUT"
    wasm-bindgen --target web --no-typescript --out-dir "$OUT" --out-name cgar-app \
      target/wasm32-unknown-unknown/web/cgar-app.wasm
    cp tools/web/index.html "$OUT/"
    # fetched by the page when a scene first shows him (not built into the wasm)
    cp assets/models/CesiumMan/CesiumMan.gltf "$OUT/"
    wasm="$OUT/cgar-app_bg.wasm"
    before=$(stat -c %s "$wasm")
    (cd tools/wasm-opt && npm ci --no-audit --no-fund --loglevel=error)
    # the features rustc's wasm32 target emits; -Os: chosen by size and frame time (README)
    # shellcheck disable=SC2086
    node tools/wasm-opt/node_modules/binaryen/bin/wasm-opt ${CGAR_WASM_OPT:--Os} \
      --enable-bulk-memory --enable-sign-ext --enable-mutable-globals \
      --enable-nontrapping-float-to-int --enable-reference-types --enable-multivalue \
      "$wasm" -o "$wasm.opt"
    mv "$wasm.opt" "$wasm"
    raw=$(stat -c %s "$wasm")
    gz=$(gzip -9 -c "$wasm" | wc -c)
    echo "== $OUT: cgar-app_bg.wasm $((raw / 1024)) KiB ($((before / 1024)) KiB before wasm-opt), $((gz / 1024)) KiB gzipped"
    if [ "$(find "$OUT" -name '*.wasm' | wc -l)" -ne 1 ]; then
      echo "target/web must hold one .wasm, the one the page loads" >&2
      exit 1
    fi
    # the goals (bytes, 1 MB = 10^6): raw 7 MB, gzipped 2.5 MB; measured 5.94 / 2.42 MB with the
    # cut fonts (src/fonts.rs) and without egui's RON memory in the browser
    raw_budget=${CGAR_WASM_RAW_BUDGET:-7000000}
    gz_budget=${CGAR_WASM_GZ_BUDGET:-2500000}
    if [ "$raw" -gt "$raw_budget" ] || [ "$gz" -gt "$gz_budget" ]; then
      echo "over the size budget: raw $raw B (≤ $raw_budget), gzipped $gz B (≤ $gz_budget)" >&2
      exit 1
    fi
    ;;
  serve)
    port="${2:-8765}"
    test -f "$OUT/index.html" || { echo "no $OUT/index.html: run tools/web.sh build first" >&2; exit 1; }
    echo "== http://127.0.0.1:$port/  (?scene=NAME, ?backend=gl)"
    exec python3 -m http.server "$port" --bind 127.0.0.1 --directory "$OUT"
    ;;
  test)
    shots="${2:-target/web-shots}"
    test -f "$OUT/index.html" || { echo "no $OUT/index.html: run tools/web.sh build first" >&2; exit 1; }
    test -x /usr/bin/chromium || { echo "no /usr/bin/chromium: apt-get install chromium" >&2; exit 1; }
    (cd tools/web-test && npm ci --no-audit --no-fund --loglevel=error)
    port=$((20000 + RANDOM % 20000))
    python3 -m http.server "$port" --bind 127.0.0.1 --directory "$OUT" >/dev/null 2>&1 &
    server=$!
    trap 'kill $server 2>/dev/null || true' EXIT
    for _ in $(seq 50); do
      curl -sf "http://127.0.0.1:$port/index.html" >/dev/null && break
      sleep 0.2
    done
    CGAR_WEB_MODEL="${CGAR_WEB_MODEL:-assets/models/BoxTextured/BoxTextured.gltf}" \
      node tools/web-test/check.mjs "http://127.0.0.1:$port" "$shots"
    if [ -n "${CGAR_FAKE_CAMERA:-}" ]; then
      # the poses the page logged from the fake camera, against the sequence's truth
      "${CGAR_PYTHON:-python3}" tools/aruco/fake_camera.py check "$CGAR_FAKE_CAMERA" \
        "$shots/track-gl.jsonl" "$shots/track-webgpu.jsonl"
    fi
    ;;
  *)
    echo "usage: tools/web.sh build | serve [PORT] | test [OUT]" >&2
    exit 2
    ;;
esac
