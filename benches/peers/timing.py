"""Timing and output shared by cgar's peer scripts.

Every script prints one JSON line per measurement:
  {"bench": ID, "peer": NAME, "median_s": SECONDS, "unit": "...", ...}
where ID is the criterion id of the cgar benchmark doing the same work (tools/bench-peers.sh
pairs them by it) and median_s the median time of one unit of that work.
"""
import json
import statistics
import time


def median_time(fn, *, min_samples=10, budget_s=3.0, warmup=2):
    """Median wall time of fn() over at least min_samples calls and about budget_s seconds."""
    for _ in range(warmup):
        fn()
    times = []
    start = time.perf_counter()
    while len(times) < min_samples or time.perf_counter() - start < budget_s:
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
        if len(times) >= 10_000:
            break
    return statistics.median(times), len(times)


def report(bench, peer, median_s, unit, **extra):
    line = {"bench": bench, "peer": peer, "median_s": median_s, "unit": unit}
    line.update(extra)
    print(json.dumps(line), flush=True)
