#!/usr/bin/env bash
# Same-minute speed comparison of an older commit against the working tree.
#
#   tools/bench-compare.sh REV [FILTER]
#   e.g. tools/bench-compare.sh HEAD~3 'ik/dls'
#        BENCH='-p cgar-render --bench render' tools/bench-compare.sh main 'bvh/cast_100k$'
#
# Builds REV's criterion benches in a git worktree with its own target directory (the working
# tree's build is left alone), then runs every benchmark whose id matches FILTER (a grep -E
# pattern; all when empty) of REV and of the working tree alternately, ROUNDS times (default
# 2, at least 2), so both are measured in the same minutes: this machine drifts by 30–50 %
# over an hour. Prints one line per benchmark — REV's median, the working tree's median (each
# the median of its rounds' criterion medians) and the ratio working tree / REV (below 1:
# faster now) — and the same lines as JSON in $OUT (default target/bench-compare.jsonl).
#
# Environment: BENCH selects the bench targets (cargo arguments; default: every bench target
# of the workspace), ROUNDS the rounds, MEASURE the seconds criterion measures each
# benchmark (default 3), OUT the JSON file, CACHE where REV's build is kept for the next
# comparison against the same commit (default /tmp/cgar-bench-compare; delete it to free the
# space).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
REV="${1:?usage: tools/bench-compare.sh REV [FILTER]}"
FILTER="${2:-}"
ROUNDS="${ROUNDS:-2}"
MEASURE="${MEASURE:-3}"
OUT="${OUT:-$ROOT/target/bench-compare.jsonl}"
read -r -a SEL <<< "${BENCH:---workspace}"
[ "$ROUNDS" -ge 2 ] || { echo "ROUNDS must be at least 2 (same-minute comparison)" >&2; exit 2; }

commit=$(git rev-parse --verify "$REV^{commit}")
short=$(git rev-parse --short "$commit")
CACHE="${CACHE:-/tmp/cgar-bench-compare}"
mkdir -p "$CACHE/$commit"
WORK=$(mktemp -d /tmp/cgar-bench-compare-run.XXXXXX)
cleanup() {
    git -C "$ROOT" worktree remove --force "$WORK/tree" >/dev/null 2>&1 || true
    rm -rf "$WORK"
}
trap cleanup EXIT
git worktree add --detach "$WORK/tree" "$commit" >/dev/null

# The bench executables of a tree, one "target-name path" per line.
executables() {
    (cd "$1" && CARGO_TARGET_DIR="$2" cargo bench --no-run --message-format=json "${SEL[@]}" 2>"$WORK/build.log") |
        python3 -c '
import json, sys
for line in sys.stdin:
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("reason") == "compiler-artifact" and m.get("executable") and "bench" in m["target"]["kind"]:
        print(m["target"]["name"], m["executable"])
'
}

echo "== building the benches of $short (worktree, own target directory) and of the working tree" >&2
old_exes=$(executables "$WORK/tree" "$CACHE/$commit/target")
[ -n "$old_exes" ] || { echo "no bench executables built for $short:" >&2; tail -20 "$WORK/build.log" >&2; exit 1; }
new_exes=$(executables "$ROOT" "${CARGO_TARGET_DIR:-$ROOT/target}")
[ -n "$new_exes" ] || { echo "no bench executables built for the working tree:" >&2; tail -20 "$WORK/build.log" >&2; exit 1; }

# The median of one run of one benchmark, in ns: criterion writes it under CRITERION_HOME.
run_one() {
    local exe=$1 id=$2 home=$3
    rm -rf "$home"
    CRITERION_HOME="$home" "$exe" --bench --exact "$id" --noplot --warm-up-time 1 \
        --measurement-time "$MEASURE" >/dev/null 2>&1 || { echo nan; return; }
    python3 - "$home" <<'PY'
import json, pathlib, sys
files = list(pathlib.Path(sys.argv[1]).glob("**/new/estimates.json"))
print(json.loads(files[0].read_text())["median"]["point_estimate"] if files else "nan")
PY
}

: > "$OUT"
printf '%-52s %14s %14s %8s\n' "benchmark" "$short" "working tree" "ratio"
while read -r name old_exe; do
    new_exe=$(awk -v n="$name" '$1 == n { print $2 }' <<< "$new_exes")
    [ -n "$new_exe" ] || { echo "$name: not in the working tree" >&2; continue; }
    # the ids both sides have, filtered
    ids=$(comm -12 <("$old_exe" --bench --list 2>/dev/null | sed -n 's/: benchmark$//p' | sort) \
                   <("$new_exe" --bench --list 2>/dev/null | sed -n 's/: benchmark$//p' | sort) |
          { if [ -n "$FILTER" ]; then grep -E -- "$FILTER" || true; else cat; fi; })
    while read -r id; do
        [ -n "$id" ] || continue
        olds=() news=()
        for ((r = 1; r <= ROUNDS; r++)); do
            # alternate which side goes first, so neither always runs on a warmer machine
            if ((r % 2)); then
                olds+=("$(run_one "$old_exe" "$id" "$WORK/c")")
                news+=("$(run_one "$new_exe" "$id" "$WORK/c")")
            else
                news+=("$(run_one "$new_exe" "$id" "$WORK/c")")
                olds+=("$(run_one "$old_exe" "$id" "$WORK/c")")
            fi
        done
        python3 - "$id" "$short" "$OUT" "${olds[*]}" "${news[*]}" <<'PY'
import json, math, statistics, sys
id, rev, out, olds, news = sys.argv[1:]
old = statistics.median(float(x) for x in olds.split())
new = statistics.median(float(x) for x in news.split())
ratio = new / old if old > 0 else math.nan
def fmt(ns):
    for unit, f in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= f:
            return f"{ns / f:.3f} {unit}"
    return f"{ns:.1f} ns"
print(f"{id:<52} {fmt(old):>14} {fmt(new):>14} {ratio:8.3f}")
with open(out, "a") as f:
    f.write(json.dumps({"bench": id, "rev": rev, "rev_median_ns": old,
                        "tree_median_ns": new, "ratio": ratio,
                        "rev_rounds_ns": [float(x) for x in olds.split()],
                        "tree_rounds_ns": [float(x) for x in news.split()]}) + "\n")
PY
    done <<< "$ids"
done <<< "$old_exes"
