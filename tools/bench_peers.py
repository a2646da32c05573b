"""Driver of tools/bench-peers.sh: each peer script of benches/peers/ and the criterion bench of
the same work, alternately, ROUNDS times; then the ratio table. Run through bench-peers.sh
(it installs the peers and builds the benches)."""
import json
import os
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PEERS = ROOT / "benches" / "peers"
CRITERION = ROOT / "target" / "criterion"
CRITERION_ARGS = os.environ.get("CGAR_CRITERION_ARGS", "--warm-up-time 1 --measurement-time 3").split()

# work -> (peer commands, (package, bench target, criterion filter))
WORK = {
    "cloth": ([["cloth.py", kind, str(n)] + (["--threads", "2"] if kind == "taichi" else [])
               for n in (32, 64, 128) for kind in ("numpy", "taichi")],
              ("cgar-sim", "sim", "cloth_symplectic/")),
    "particles": ([["particles.py", "numpy"], ["particles.py", "taichi", "--threads", "2"],
                   ["particles.py", "memcpy"]],
                  ("cgar-sim", "sim", "particles_1M/")),
    "ik": ([["ik.py"]], ("cgar-sim", "anim", "ik/")),
    "pnp": ([["pnp.py"]], ("cgar-math", "pnp", "pnp/")),
    "rigid": ([["rigid.py"]], ("cgar-sim", "sim", "rigid_container_1000/")),
}


def run_peers(commands):
    lines = []
    for cmd in commands:
        out = subprocess.run([sys.executable, *cmd], cwd=PEERS, check=True, capture_output=True,
                             text=True).stdout
        lines += [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    return lines


def run_cgar(package, bench, filt):
    """Runs the criterion bench and returns {criterion id: median seconds} for the filter (the
    estimates this run wrote, none left from an earlier one)."""
    started = time.time()
    subprocess.run(["cargo", "bench", "-q", "-p", package, "--bench", bench, "--", filt,
                    "--noplot", *CRITERION_ARGS], cwd=ROOT, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    medians = {}
    for est in CRITERION.glob("**/new/estimates.json"):
        if est.stat().st_mtime < started:
            continue
        bench_id = str(est.parent.parent.relative_to(CRITERION))
        bench_json = est.parent / "benchmark.json"
        if bench_json.exists():
            bench_id = json.loads(bench_json.read_text())["full_id"]
        if bench_id.startswith(filt):
            medians[bench_id] = json.loads(est.read_text())["median"]["point_estimate"] * 1e-9
    return medians


def pairs(peer_lines, cgar):
    """(cgar id, cgar s, peer, peer s) for every cgar bench a peer line names ('*' matches a
    path segment, as in ik/*/6)."""
    out = []
    for line in peer_lines:
        pattern = "^" + re.escape(line["bench"]).replace(r"\*", "[^/]+") + "$"
        for bench_id, t in sorted(cgar.items()):
            if re.match(pattern, bench_id):
                out.append((bench_id, t, line["peer"], line["median_s"]))
    return out


def fmt(seconds):
    for unit, scale in (("s", 1), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def main():
    works = sys.argv[1:] or list(WORK)
    unknown = [w for w in works if w not in WORK]
    if unknown:
        sys.exit(f"unknown work {unknown}; choose from {' '.join(WORK)}")
    rounds = int(os.environ.get("ROUNDS", "2"))
    results = {}
    for r in range(1, rounds + 1):
        for work in works:
            commands, (package, bench, filt) = WORK[work]
            # alternate which side goes first, so a drift of the machine hits both
            if r % 2:
                peer_lines, cgar = run_peers(commands), run_cgar(package, bench, filt)
            else:
                cgar, peer_lines = run_cgar(package, bench, filt), run_peers(commands)
            for bench_id, t, peer, tp in pairs(peer_lines, cgar):
                print(json.dumps({"round": r, "work": work, "cgar": bench_id, "cgar_s": t,
                                  "peer": peer, "peer_s": tp, "ratio": tp / t}), flush=True)
                results.setdefault((bench_id, peer), []).append((t, tp))
    print()
    print("| cgar bench | cgar median | peer | peer median | peer / cgar |")
    print("|---|---:|---|---:|---:|")
    for (bench_id, peer), runs in results.items():
        t = statistics.median(x for x, _ in runs)
        tp = statistics.median(y for _, y in runs)
        ratio = statistics.median(y / x for x, y in runs)
        print(f"| `{bench_id}` | {fmt(t)} | {peer} | {fmt(tp)} | {ratio:.3g}× |")
    print(f"\n({rounds} rounds, alternating; the medians of the rounds)")


if __name__ == "__main__":
    main()
