"""cgar's camera calibration against cv2.calibrateCamera on the same synthetic views.

Projects the corner grid of a planar board (9 × 6 points, 3 cm apart) from 15 random tilted
views through a known camera with radial distortion (k1, k2), adds 0.2 px of noise, then
calibrates with cgar's `calibrate` example and with OpenCV (same model: k1, k2 free, no
tangential distortion, k3 fixed at 0).

usage (repository root, opencv-python-headless installed):
  python tools/aruco/calibrate_compare.py [--check] [--seed 3]
--check  exit 1 unless cgar's fx, fy, cx, cy are within 0.5 % of the truth and its RMS is no
         larger than OpenCV's (to 1e-6 relative: both solve the same least squares problem)
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np

TRUTH = {"fx": 805.0, "fy": 798.0, "cx": 322.0, "cy": 236.5, "k1": -0.11, "k2": 0.04}


def views(rng, count, noise):
    obj = np.array([[(i % 9) * 0.03, (i // 9) * 0.03, 0.0] for i in range(54)])
    k = np.array([[TRUTH["fx"], 0, TRUTH["cx"]], [0, TRUTH["fy"], TRUTH["cy"]], [0, 0, 1]])
    dist = np.array([TRUTH["k1"], TRUTH["k2"], 0, 0, 0])
    out = []
    while len(out) < count:
        axis = rng.uniform(-1, 1, 3)
        axis[2] = 0
        if np.linalg.norm(axis) < 0.2:
            continue
        rvec = axis / np.linalg.norm(axis) * rng.uniform(0.2, 0.8)
        r = cv2.Rodrigues(rvec)[0] @ cv2.Rodrigues(np.array([0, 0, rng.uniform(-0.5, 0.5)]))[0]
        t = np.array([rng.uniform(-0.12, 0.12), rng.uniform(-0.09, 0.09), rng.uniform(0.3, 0.55)])
        t = t - r @ np.array([0.12, 0.075, 0])
        img, _ = cv2.projectPoints(obj, cv2.Rodrigues(r)[0], t, k, dist)
        img = img.reshape(-1, 2) + rng.normal(0, noise, (54, 2))
        if (img < 0).any() or (img[:, 0] > 639).any() or (img[:, 1] > 479).any():
            continue
        # both solvers get the same numbers: OpenCV takes float32 points, so round them once
        out.append((obj.astype(np.float32).astype(np.float64),
                    img.astype(np.float32).astype(np.float64)))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--seed", type=int, default=3)
    ap.add_argument("--calibrate", default="target/release/examples/calibrate")
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    vs = views(rng, 15, 0.2)
    path = os.path.join(tempfile.mkdtemp(prefix="cgar-calib-"), "views.json")
    with open(path, "w") as f:
        json.dump({"views": [{"object": o[:, :2].tolist(), "image": i.tolist()} for o, i in vs],
                   "radial_distortion": True}, f)
    proc = subprocess.run([args.calibrate, path], capture_output=True, text=True)
    if proc.returncode != 0:
        raise SystemExit(f"calibrate failed: {proc.stderr}")
    cgar = json.loads(proc.stdout)
    flags = cv2.CALIB_ZERO_TANGENT_DIST | cv2.CALIB_FIX_K3
    rms, k, d, _, _ = cv2.calibrateCamera([o.astype(np.float32) for o, _ in vs],
                                          [i.astype(np.float32) for _, i in vs], (640, 480),
                                          None, None, flags=flags)
    opencv = {"fx": k[0, 0], "fy": k[1, 1], "cx": k[0, 2], "cy": k[1, 2], "k1": d[0, 0],
              "k2": d[0, 1], "rms_px": rms}
    rel = {name: {key: abs(side[key] / TRUTH[key] - 1) for key in ("fx", "fy", "cx", "cy")}
           for name, side in (("cgar", cgar), ("opencv", opencv))}
    print(json.dumps({"truth": TRUTH, "cgar": cgar, "opencv": {k: float(v) for k, v in opencv.items()},
                      "relative_error": rel}))
    if args.check:
        failures = [f"{key} off by {100 * e:.3f} %" for key, e in rel["cgar"].items() if e > 0.005]
        if cgar["rms_px"] > opencv["rms_px"] * (1 + 1e-6):
            failures.append(f"RMS {cgar['rms_px']:.6f} > OpenCV's {opencv['rms_px']:.6f}")
        if failures:
            print("calibrate_compare: " + "; ".join(failures), file=sys.stderr)
            sys.exit(1)


if __name__ == "__main__":
    main()
