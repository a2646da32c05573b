"""Accuracy of cgar's PnP against cv2.solvePnP on the *same* noisy data.

Generates the peers' PnP cases (a 0.10 m square marker at 0.3–1 m and 50 random points in a
0.4 m cube at 1–2 m, 640×480, f = 800 px, 0.5 px noise; seed 0), solves them with OpenCV, writes them to a JSON file, and runs cgar's `pnp_eval` example on that file.

usage: python tools/pnp_compare.py [--trials 2000] [--out /tmp/pnp_cases.json]
(run from the repository root with the peers' venv: $HOME/.cache/cgar-peers/bin/python)
"""
import argparse
import json
import subprocess

import cv2
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("--trials", type=int, default=2000)
ap.add_argument("--noise", type=float, default=0.5)
ap.add_argument("--out", default="/tmp/pnp_cases.json")
args = ap.parse_args()
K = np.array([[800.0, 0, 320.0], [0, 800.0, 240.0], [0, 0, 1]])
D = np.zeros(5)
rng = np.random.default_rng(0)
S = 0.10
SQUARE = np.array([[-S / 2, S / 2, 0], [S / 2, S / 2, 0], [S / 2, -S / 2, 0], [-S / 2, -S / 2, 0]])


def rodrigues(v):
    return cv2.Rodrigues(np.asarray(v, np.float64).reshape(3, 1))[0]


def rand_rot_uniform():
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def make_case(case):
    while True:
        if case == "square4":
            obj = SQUARE
            tilt = rng.uniform(0, np.deg2rad(45))
            ang = rng.uniform(0, 2 * np.pi)
            axis = np.array([np.cos(ang), np.sin(ang), 0.0])
            R = rodrigues(axis * tilt) @ rodrigues([0, 0, rng.uniform(-np.pi, np.pi)])
            z = rng.uniform(0.3, 1.0)
            t = np.array([rng.uniform(-0.3, 0.3) * z, rng.uniform(-0.2, 0.2) * z, z])
        else:
            obj = rng.uniform(-0.2, 0.2, (50, 3))
            R = rand_rot_uniform()
            z = rng.uniform(1.0, 2.0)
            t = np.array([rng.uniform(-0.2, 0.2) * z, rng.uniform(-0.15, 0.15) * z, z])
        pc = obj @ R.T + t
        if (pc[:, 2] <= 0.05).any():
            continue
        uv = pc[:, :2] / pc[:, 2:3] * 800.0 + np.array([320.0, 240.0])
        if (uv[:, 0] < 0).any() or (uv[:, 0] > 640).any() or (uv[:, 1] < 0).any() or (uv[:, 1] > 480).any():
            continue
        return obj, uv + rng.normal(0, args.noise, uv.shape), R, t


def errors(R, t, rvec, tvec):
    Re = rodrigues(rvec)
    c = (np.trace(Re @ R.T) - 1) / 2
    return np.degrees(np.arccos(np.clip(c, -1, 1))), np.linalg.norm(tvec.ravel() - t) * 1e3


cases = []
for case, methods in [("square4", ["SOLVEPNP_ITERATIVE", "SOLVEPNP_IPPE_SQUARE"]),
                      ("rand50", ["SOLVEPNP_ITERATIVE", "SOLVEPNP_SQPNP"])]:
    data = [make_case(case) for _ in range(args.trials)]
    for m in methods:
        re, te = [], []
        for obj, uv, R, t in data:
            ok, rvec, tvec = cv2.solvePnP(obj, uv, K, D, flags=getattr(cv2, m))
            a, b = errors(R, t, rvec, tvec) if ok else (180.0, 1e9)
            re.append(a)
            te.append(b)
        re, te = np.array(re), np.array(te)
        print(f"cv2  {case:8s} {m:22s}: rot err median {np.median(re):.4f} deg p90 {np.percentile(re, 90):.4f} "
              f"| t err median {np.median(te):.3f} mm p90 {np.percentile(te, 90):.3f}")
    for obj, uv, R, t in data:
        cases.append(dict(case=case, object_points=obj.tolist(), image_points=uv.tolist(),
                          rotation=R.tolist(), translation=t.tolist()))
with open(args.out, "w") as f:
    json.dump(dict(intrinsics=dict(fx=800.0, fy=800.0, cx=320.0, cy=240.0), cases=cases), f)
subprocess.run(["cargo", "run", "-q", "--release", "-p", "cgar-math", "--example", "pnp_eval", "--", args.out],
               check=True)
