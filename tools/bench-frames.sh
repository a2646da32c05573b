#!/usr/bin/env bash
# Frame-time table of the app: every scene's `--bench-frames` JSON line at the given sizes,
# under a private Xvfb (lavapipe when there is no GPU), one JSON line per scene and size.
#
#   tools/bench-frames.sh [FRAMES] [SIZE ...]      e.g. tools/bench-frames.sh 600 1280x720 640x360
#
# Uses target/release/cgar-app (build it first: cargo build --release -p cgar-app); set
# CGAR_APP to time another binary. Scenes run one after the other, so compare ratios against
# the vectors scene of the same run (the machine drifts).
set -euo pipefail
cd "$(dirname "$0")/.."
FRAMES="${1:-300}"
shift || true
SIZES=("$@")
[ ${#SIZES[@]} -gt 0 ] || SIZES=(1280x720 640x360)
APP="${CGAR_APP:-target/release/cgar-app}"
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-$(mktemp -d)}"
DISPLAY_NUM=97
Xvfb ":$DISPLAY_NUM" -screen 0 1920x1080x24 >/dev/null 2>&1 &
XVFB=$!
trap 'kill $XVFB 2>/dev/null || true' EXIT
sleep 2
for size in "${SIZES[@]}"; do
  for scene in $("$APP" --list-scenes); do
    DISPLAY=":$DISPLAY_NUM" "$APP" --scene "$scene" --bench-frames "$FRAMES" --size "$size" 2>/dev/null \
      | grep '^{' | sed "s/^{/{\"size\":\"$size\",/"
  done
done
