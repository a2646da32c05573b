"""cv2.solvePnP on the workload of cgar's `pnp` bench: 640x480, f = 800 px, principal point
(320, 240), 0.5 px Gaussian noise; a 0.10 m square marker (4 corners) at 0.3-1.0 m tilted up
to 45 degrees (IPPE_SQUARE and ITERATIVE, beside `pnp/square4_ippe_lm`), and 50 random points
in a 0.4 m cube at 1-2 m (SQPNP and ITERATIVE, beside `pnp/rand50_dlt_lm`). Each line: the
median time of one solve and the median rotation error against the true pose.

usage: python pnp.py [--cases 256] [--trials 2000]
"""
import argparse
import time

import cv2
import numpy as np

from timing import report

K = np.array([[800.0, 0.0, 320.0], [0.0, 800.0, 240.0], [0.0, 0.0, 1.0]])


def rotation(axis, angle):
    r, _ = cv2.Rodrigues(np.asarray(axis, float) * angle)
    return r


def observe(obj, r, t, rng):
    pc = obj @ r.T + t
    if (pc[:, 2] <= 0.05).any():
        return None
    uv = pc[:, :2] / pc[:, 2:] * 800.0 + [320.0, 240.0]
    if (uv < 0).any() or (uv[:, 0] > 640).any() or (uv[:, 1] > 480).any():
        return None
    return uv + rng.normal(0.0, 0.5, uv.shape)


def cases(square, n, rng):
    h = 0.05  # OpenCV's IPPE_SQUARE corner order: (-h, h), (h, h), (h, -h), (-h, -h)
    marker = np.array([[-h, h, 0], [h, h, 0], [h, -h, 0], [-h, -h, 0]], float)
    out = []
    while len(out) < n:
        if square:
            a = rng.uniform(0, 2 * np.pi)
            r = rotation([np.cos(a), np.sin(a), 0], rng.uniform(0, np.radians(45))) @ \
                rotation([0, 0, 1], rng.uniform(-np.pi, np.pi))
            z = rng.uniform(0.3, 1.0)
            t = np.array([rng.uniform(-0.3, 0.3) * z, rng.uniform(-0.2, 0.2) * z, z])
            obj = marker
        else:
            obj = rng.uniform(-0.2, 0.2, (50, 3))
            q = rng.normal(size=4)
            q /= np.linalg.norm(q)
            r = rotation(q[1:] / np.linalg.norm(q[1:]), 2 * np.arccos(np.clip(q[0], -1, 1)))
            z = rng.uniform(1.0, 2.0)
            t = np.array([rng.uniform(-0.2, 0.2) * z, rng.uniform(-0.15, 0.15) * z, z])
        img = observe(obj, r, t, rng)
        if img is not None:
            out.append((obj, img, r))
    return out


def time_method(data, flag, trials):
    times, errors = [], []
    for k in range(trials):
        obj, img, r_true = data[k % len(data)]
        t0 = time.perf_counter()
        ok, rvec, _ = cv2.solvePnP(obj, img, K, None, flags=flag)
        times.append(time.perf_counter() - t0)
        if ok:
            r, _ = cv2.Rodrigues(rvec)
            c = np.clip((np.trace(r.T @ r_true) - 1) / 2, -1, 1)
            errors.append(np.degrees(np.arccos(c)))
    return float(np.median(times)), float(np.median(errors)), len(errors)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=256)
    ap.add_argument("--trials", type=int, default=2000)
    args = ap.parse_args()
    cv2.setNumThreads(1)
    rng = np.random.default_rng(42)
    square, cloud = cases(True, args.cases, rng), cases(False, args.cases, rng)
    for bench, data, methods in [
        ("pnp/square4_ippe_lm", square, [("IPPE_SQUARE", cv2.SOLVEPNP_IPPE_SQUARE),
                                         ("ITERATIVE", cv2.SOLVEPNP_ITERATIVE)]),
        ("pnp/rand50_dlt_lm", cloud, [("SQPNP", cv2.SOLVEPNP_SQPNP),
                                      ("ITERATIVE", cv2.SOLVEPNP_ITERATIVE)]),
    ]:
        for name, flag in methods:
            t, err, solved = time_method(data, flag, args.trials)
            report(bench, f"cv2-{cv2.__version__}-{name}", t, "one solve",
                   rotation_error_deg_median=err, solved=solved)


if __name__ == "__main__":
    main()
