"""cgar's marker tracker against OpenCV's ArucoDetector on frames cgar did not make.

Generates a YUV4MPEG2 sequence with opencv-python: markers drawn by
`cv2.aruco.generateImageMarker` (with a one-cell white margin, as printed), warped by known
poses onto textured backgrounds with dark clutter (rectangles, strokes), rendered at 4×4
supersampling in linear light, blurred, dimmed, encoded to sRGB (a camera's curve) and noised;
every fifth frame has no marker. Then runs cgar's `track` example and
`cv2.aruco.ArucoDetector` (CORNER_REFINE_SUBPIX) + `cv2.solvePnP(SOLVEPNP_IPPE_SQUARE)` on
the same frames and scores both against the ground truth.

usage (repository root, opencv-python-headless installed):
  python tools/aruco/track_compare.py [--frames 200] [--seed 1] [--track PATH] [--check]
                                      [--keep DIR]
--track   the built example (default target/release/examples/track)
--check   exit 1 unless cgar meets the bounds: detection rate ≥ OpenCV's, no false
          positives, no wrong ids, corner RMS ≤ OpenCV's, and for markers ≥ 60 px in mild
          noise (σ ≤ 2 levels) rotation error ≤ 1° and translation error ≤ 1 % of the distance
--keep    write video.y4m and truth.json there
Prints one JSON object with both sides' figures.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import cv2
import numpy as np

W, H = 640, 480
FX = FY = 800.0
CX, CY = 319.5, 239.5
SIDE = 0.05
SS = 4  # supersampling
DICT_NAME, CV_DICT = "aruco-4x4-50", cv2.aruco.DICT_4X4_50
MATCH_PX = 4.0  # a report within this corner RMS of a true marker is that marker


def srgb_encode(lin):
    lin = np.clip(lin, 0.0, 1.0)
    return np.where(lin <= 0.0031308, 12.92 * lin, 1.055 * np.power(lin, 1 / 2.4) - 0.055)


def rodrigues_rot(axis, angle):
    return cv2.Rodrigues(np.asarray(axis, np.float64).reshape(3, 1) * angle)[0]


def background(rng):
    """A textured table in linear light: multi-octave noise, a few dark rectangles and strokes
    (clutter that thresholds into dark blobs and quads)."""
    img = np.zeros((H * SS, W * SS), np.float32)
    for octave, amp in [(6, 0.25), (24, 0.12), (96, 0.06)]:
        small = rng.random((octave * H // W + 1, octave)).astype(np.float32)
        img += amp * cv2.resize(small, (W * SS, H * SS), interpolation=cv2.INTER_CUBIC)
    img += 0.2
    for _ in range(rng.integers(2, 7)):
        x, y = rng.integers(0, W * SS, 2), rng.integers(0, H * SS, 2)
        colour = float(rng.uniform(0.01, 0.15))
        if rng.random() < 0.5:
            cv2.rectangle(img, (int(x[0]), int(y[0])), (int(x[1]), int(y[1])), colour, -1)
        else:
            cv2.line(img, (int(x[0]), int(y[0])), (int(x[1]), int(y[1])), colour,
                     int(rng.integers(4, 40)))
    return np.clip(img, 0.0, 1.0)


def marker_object(dictionary, marker_id, cells):
    """The printed marker with a one-cell white margin as a linear-light image, and the map
    from its pixels (centres at integers) to the marker plane, metres (y up)."""
    px_per_cell = 16
    side_px = cells * px_per_cell
    img = cv2.aruco.generateImageMarker(dictionary, marker_id, side_px, borderBits=1)
    img = cv2.copyMakeBorder(img, px_per_cell, px_per_cell, px_per_cell, px_per_cell,
                             cv2.BORDER_CONSTANT, value=255)
    lin = np.where(img > 127, 0.80, 0.03).astype(np.float32)  # paper and ink
    m = SIDE / side_px
    # pixel (u, v) → (x, y): the black square's edge u = px_per_cell − 0.5 is x = −s/2
    t = np.array([[m, 0, -SIDE / 2 - (px_per_cell - 0.5) * m],
                  [0, -m, SIDE / 2 + (px_per_cell - 0.5) * m],
                  [0, 0, 1]])
    return lin, t


def random_pose(rng, placed):
    for _ in range(200):
        z = rng.uniform(0.22, 1.0)
        tilt = rng.uniform(0, np.radians(55))
        phi = rng.uniform(0, 2 * np.pi)
        r = rodrigues_rot([np.cos(phi), np.sin(phi), 0], tilt) @ rodrigues_rot(
            [0, 0, 1], rng.uniform(-np.pi, np.pi))
        # marker z axis towards the camera: camera looks along +z, so flip
        r = r @ np.diag([1.0, -1.0, -1.0])
        u, v = rng.uniform(90, W - 90), rng.uniform(90, H - 90)
        t = np.array([(u - CX) / FX * z, (v - CY) / FY * z, z])
        corners = project(r, t, outer_points(1.5))
        if corners is None:
            continue
        lo, hi = corners.min(axis=0), corners.max(axis=0)
        if lo[0] < 3 or lo[1] < 3 or hi[0] > W - 4 or hi[1] > H - 4:
            continue
        box = (lo, hi)
        if any(not (hi[0] < b[0][0] or b[1][0] < lo[0] or hi[1] < b[0][1] or b[1][1] < lo[1])
               for b in placed):
            continue
        placed.append(box)
        return r, t
    return None


def outer_points(scale):
    h = SIDE / 2 * scale
    return np.array([[-h, h, 0], [h, h, 0], [h, -h, 0], [-h, -h, 0]])


def project(r, t, pts):
    pc = pts @ r.T + t
    if (pc[:, 2] <= 0.05).any():
        return None
    return np.stack([FX * pc[:, 0] / pc[:, 2] + CX, FY * pc[:, 1] / pc[:, 2] + CY], axis=1)


def generate(n_frames, seed):
    rng = np.random.default_rng(seed)
    dictionary = cv2.aruco.getPredefinedDictionary(CV_DICT)
    cells = dictionary.markerSize + 2
    k_hi = np.array([[FX * SS, 0, (CX + 0.5) * SS - 0.5],
                     [0, FY * SS, (CY + 0.5) * SS - 0.5], [0, 0, 1]])
    frames, truth = [], []
    bg = background(rng)
    for i in range(n_frames):
        if i % 40 == 0:
            bg = background(rng)
        img = bg.copy()
        markers = []
        count = 0 if i % 5 == 4 else int(rng.integers(1, 4))
        placed = []
        ids = rng.choice(dictionary.bytesList.shape[0], size=count, replace=False)
        for marker_id in ids:
            pose = random_pose(rng, placed)
            if pose is None:
                continue
            r, t = pose
            lin, t_obj = marker_object(dictionary, int(marker_id), cells)
            hmat = k_hi @ np.column_stack([r[:, 0], r[:, 1], t]) @ t_obj
            warped = cv2.warpPerspective(lin, hmat, (W * SS, H * SS), flags=cv2.INTER_LINEAR,
                                         borderMode=cv2.BORDER_CONSTANT, borderValue=-1.0)
            mask = warped >= 0
            img[mask] = warped[mask]
            corners = project(r, t, outer_points(1.0))
            side_px = float(np.mean(np.linalg.norm(corners - np.roll(corners, 1, axis=0), axis=1)))
            markers.append({"id": int(marker_id), "corners": corners.tolist(),
                            "rotation": r.tolist(), "translation": t.tolist(),
                            "side_px": side_px})
        low = cv2.resize(img, (W, H), interpolation=cv2.INTER_AREA)
        blur = float(rng.uniform(0.3, 1.1))
        low = cv2.GaussianBlur(low, (0, 0), blur)
        exposure = float(rng.uniform(0.35, 1.1))
        noise = float(rng.choice([0.5, 1.0, 2.0, 4.0]))
        enc = srgb_encode(low * exposure) * 255.0 + rng.normal(0, noise, low.shape)
        frames.append(np.clip(np.rint(enc), 0, 255).astype(np.uint8))
        truth.append({"frame": i, "markers": markers, "blur_px": blur, "exposure": exposure,
                      "noise": noise})
    return frames, truth


def write_y4m(path, frames):
    with open(path, "wb") as f:
        f.write(f"YUV4MPEG2 W{W} H{H} F30:1 Ip A1:1 C420jpeg\n".encode())
        chroma = np.full(2 * (W // 2) * (H // 2), 128, np.uint8).tobytes()
        for fr in frames:
            f.write(b"FRAME\n")
            f.write(fr.tobytes())
            f.write(chroma)


def read_y4m(path):
    with open(path, "rb") as f:
        header = f.readline().split()
        w = int([h for h in header if h.startswith(b"W")][0][1:])
        h = int([x for x in header if x.startswith(b"H")][0][1:])
        size = w * h + 2 * ((w + 1) // 2) * ((h + 1) // 2)
        while True:
            line = f.readline()
            if not line:
                return
            data = f.read(size)
            yield np.frombuffer(data[:w * h], np.uint8).reshape(h, w)


def opencv_track(path):
    dictionary = cv2.aruco.getPredefinedDictionary(CV_DICT)
    params = cv2.aruco.DetectorParameters()
    params.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
    detector = cv2.aruco.ArucoDetector(dictionary, params)
    k = np.array([[FX, 0, CX], [0, FY, CY], [0, 0, 1]])
    obj = outer_points(1.0).astype(np.float64)
    out = []
    times = []
    for i, gray in enumerate(read_y4m(path)):
        started = time.perf_counter()
        corners, ids, _ = detector.detectMarkers(gray)
        markers = []
        if ids is not None:
            for c, mid in zip(corners, ids.ravel()):
                c = c.reshape(4, 2).astype(np.float64)
                ok, rvec, tvec = cv2.solvePnP(obj, c, k, None, flags=cv2.SOLVEPNP_IPPE_SQUARE)
                if not ok:
                    continue
                markers.append({"id": int(mid), "corners": c.tolist(),
                                "rotation": cv2.Rodrigues(rvec)[0].tolist(),
                                "translation": tvec.ravel().tolist()})
        times.append((time.perf_counter() - started) * 1e3)
        out.append({"frame": i, "markers": markers})
    opencv_track.times_ms = times
    return out


def rotation_error_deg(a, b):
    r = np.asarray(a).T @ np.asarray(b)
    return float(np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1))))


def score(truth, reports):
    s = {"markers": 0, "detected": 0, "false_positives": 0, "wrong_ids": 0,
         "frames": len(reports), "corner_sq": [], "pose_cases": 0, "worst_rotation_deg": 0.0,
         "worst_translation_rel": 0.0, "detected_keys": set(), "corner_by_key": {}}
    if len(reports) != len(truth):
        raise SystemExit(f"{len(reports)} report lines for {len(truth)} frames")
    for t, r in zip(truth, reports):
        if r["frame"] != t["frame"]:
            raise SystemExit(f"frame {r['frame']} reported in place of {t['frame']}")
        used = set()
        for j, m in enumerate(t["markers"]):
            s["markers"] += 1
            tc = np.asarray(m["corners"])
            best = None
            for k, rep in enumerate(r["markers"]):
                rms = float(np.sqrt(np.mean(np.sum((np.asarray(rep["corners"]) - tc) ** 2, 1))))
                if rms < MATCH_PX and (best is None or rms < best[1]):
                    best = (k, rms)
            if best is None:
                continue
            used.add(best[0])
            rep = r["markers"][best[0]]
            if rep["id"] != m["id"]:
                s["wrong_ids"] += 1
                continue
            s["detected"] += 1
            s["detected_keys"].add((t["frame"], j))
            s["corner_by_key"][(t["frame"], j)] = best[1] ** 2
            if m["side_px"] >= 60 and t["noise"] <= 2.0:
                s["pose_cases"] += 1
                dist = float(np.linalg.norm(m["translation"]))
                rot = rotation_error_deg(m["rotation"], rep["rotation"])
                tr = float(np.linalg.norm(np.subtract(m["translation"], rep["translation"]))) / dist
                s["worst_rotation_deg"] = max(s["worst_rotation_deg"], rot)
                s["worst_translation_rel"] = max(s["worst_translation_rel"], tr)
        s["false_positives"] += len(r["markers"]) - len(used)
    return s


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--track", default="target/release/examples/track")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--keep")
    args = ap.parse_args()
    work = args.keep or tempfile.mkdtemp(prefix="cgar-track-")
    os.makedirs(work, exist_ok=True)
    video = os.path.join(work, "video.y4m")
    frames, truth = generate(args.frames, args.seed)
    write_y4m(video, frames)
    with open(os.path.join(work, "truth.json"), "w") as f:
        json.dump(truth, f)

    t0 = time.perf_counter()
    proc = subprocess.run([args.track, "--video", video, "--dictionary", DICT_NAME, "--side",
                           str(SIDE), "--fx", str(FX), "--fy", str(FY), "--cx", str(CX),
                           "--cy", str(CY), "--timing"], capture_output=True, text=True)
    cgar_s = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"track failed: {proc.stderr}")
    cgar = [json.loads(line) for line in proc.stdout.splitlines()]
    cgar_timing = json.loads(proc.stderr.strip().splitlines()[-1])
    t0 = time.perf_counter()
    cv = opencv_track(video)
    cv_s = time.perf_counter() - t0

    sc, so = score(truth, cgar), score(truth, cv)
    both = sc["detected_keys"] & so["detected_keys"]

    def rms(s):
        return float(np.sqrt(np.mean([s["corner_by_key"][k] for k in both]))) if both else 0.0

    result = {"frames": args.frames, "markers": sc["markers"], "both_detected": len(both),
              "detect_pose_ms_median": {"cgar": cgar_timing["detect_pose_ms_median"],
                                        "opencv": float(np.median(opencv_track.times_ms))}}
    for name, s, secs in [("cgar", sc, cgar_s), ("opencv", so, cv_s)]:
        result[name] = {"detected": s["detected"],
                        "rate": s["detected"] / max(s["markers"], 1),
                        "false_positives": s["false_positives"], "wrong_ids": s["wrong_ids"],
                        "corner_rms_px_common": rms(s), "pose_cases": s["pose_cases"],
                        "worst_rotation_deg": s["worst_rotation_deg"],
                        "worst_translation_rel": s["worst_translation_rel"],
                        "wall_s": secs}
    print(json.dumps(result))
    if args.check:
        c, o = result["cgar"], result["opencv"]
        failures = []
        if c["detected"] < o["detected"]:
            failures.append(f"detections {c['detected']} < OpenCV's {o['detected']}")
        if c["false_positives"]:
            failures.append(f"{c['false_positives']} false positives")
        if c["wrong_ids"]:
            failures.append(f"{c['wrong_ids']} wrong ids")
        if c["corner_rms_px_common"] > o["corner_rms_px_common"]:
            failures.append(f"corner RMS {c['corner_rms_px_common']:.4f} > OpenCV's "
                            f"{o['corner_rms_px_common']:.4f}")
        if c["worst_rotation_deg"] > 1.0:
            failures.append(f"rotation error {c['worst_rotation_deg']:.3f}° > 1°")
        if c["worst_translation_rel"] > 0.01:
            failures.append(f"translation error {100 * c['worst_translation_rel']:.3f} % > 1 %")
        if c["pose_cases"] < 20:
            failures.append(f"only {c['pose_cases']} pose cases")
        if failures:
            print("track_compare: " + "; ".join(failures), file=sys.stderr)
            sys.exit(1)


if __name__ == "__main__":
    main()
