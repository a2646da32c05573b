#!/usr/bin/env bash
# The peer comparisons the README quotes, measured in the same minutes:
#
#   tools/bench-peers.sh [WORK...]     WORK: cloth particles ik pnp rigid (default: all)
#
# Installs benches/peers/requirements.txt (NumPy, Taichi, ikpy, OpenCV, pymunk; pinned) into a
# virtual environment ($CGAR_PEERS_VENV, default ~/.cache/cgar-peers), then for ROUNDS rounds
# (default 2) runs each peer script of benches/peers/ and the criterion bench doing the same
# work alternately, and prints one line per pair and round and a table of the median ratios
# (peer time / cgar time: how many times faster cgar is). Criterion runs shortened:
# CGAR_CRITERION_ARGS (default "--warm-up-time 1 --measurement-time 3").
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${CGAR_PEERS_VENV:-$HOME/.cache/cgar-peers}"
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
fi
# pip is quiet when everything is installed at the pinned versions already
"$VENV/bin/pip" install -q -r benches/peers/requirements.txt
echo "== building cgar's benches (release)"
cargo bench --no-run -q -p cgar-sim --bench sim --bench anim
cargo bench --no-run -q -p cgar-math --bench pnp
exec "$VENV/bin/python" tools/bench_peers.py "$@"
