"""A sequence for Chromium's fake camera, and the judge of what the web page tracked in it.

  python tools/aruco/fake_camera.py make DIR [--frames 48] [--seed 5]
      writes DIR/video.y4m (640×480, 30 fps, 4:2:0) and DIR/truth.json: frames made by
      track_compare.py's OpenCV generator (markers from cv2.aruco.generateImageMarker warped
      by known poses onto textured backgrounds, supersampled, blurred, dimmed, noised), kept
      when every marker in them is at least 60 px wide and the noise is mild (σ ≤ 2), so that
      the pose bounds apply to every logged marker; about one frame in eight has no marker.
  python tools/aruco/fake_camera.py check DIR LOG.jsonl [LOG.jsonl …]
      judges the page's `cgar-track` lines (the JSON after the prefix, one per line): the
      fake camera loops the file at its own rate and the page processes the frames it can, so
      each line is matched to the truth frame whose markers its corners fit best. Fails unless,
      in every log: at least 20 lines; every line matches a frame (corner RMS < 4 px for each
      marker); no marker is reported that the frame lacks (false positive) or with another id;
      at least 95 % of the true markers of the matched frames are found; rotation error ≤ 1°
      and translation error ≤ 1 % of the distance for every marker found.
  python tools/aruco/fake_camera.py selftest DIR
      the judge itself: the truth written as log lines passes; the same lines with one pose
      turned by 1.5°, or moved by 2 % of its distance, or one id changed, each fail.
Prints one JSON object per log.
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

MATCH_PX = 4.0
MIN_LINES = 20


def make(out, frames, seed):
    import track_compare as tc
    os.makedirs(out, exist_ok=True)
    kept, truth = [], []
    pool_frames, pool_truth = tc.generate(frames * 12, seed)
    for img, t in zip(pool_frames, pool_truth):
        if t["noise"] > 2.0 or any(m["side_px"] < 60 for m in t["markers"]):
            continue
        # about one frame in eight without a marker
        if not t["markers"] and len(kept) % 8 != 7:
            continue
        # the page's frames are numbered as it processes them: the truth keeps the file's
        t = dict(t, frame=len(kept))
        kept.append(img)
        truth.append(t)
        if len(kept) == frames:
            break
    if len(kept) < frames:
        raise SystemExit(f"only {len(kept)} usable frames of {frames * 12}")
    tc.write_y4m(os.path.join(out, "video.y4m"), kept)
    with open(os.path.join(out, "truth.json"), "w") as f:
        json.dump(truth, f)
    print(json.dumps({"frames": len(kept), "markers": sum(len(t["markers"]) for t in truth),
                      "video": os.path.join(out, "video.y4m")}))


def rotation_error_deg(a, b):
    r = np.asarray(a).T @ np.asarray(b)
    return float(np.degrees(np.arccos(np.clip((np.trace(r) - 1) / 2, -1, 1))))


def corner_rms(a, b):
    return float(np.sqrt(np.mean(np.sum((np.asarray(a) - np.asarray(b)) ** 2, axis=1))))


def judge(truth, lines):
    s = {"lines": len(lines), "unmatched_lines": 0, "true_markers": 0, "found": 0,
         "false_positives": 0, "wrong_ids": 0, "worst_corner_rms_px": 0.0,
         "worst_rotation_deg": 0.0, "worst_translation_rel": 0.0, "frames_seen": set()}
    for line in lines:
        reported = line["markers"]
        best = None
        for t in truth:
            if not t["markers"] and not reported:
                cost = 0.0
            elif not t["markers"] or not reported:
                continue
            else:
                # each reported marker against its nearest true marker of this frame
                cost = max(min(corner_rms(r["corners"], m["corners"]) for m in t["markers"])
                           for r in reported)
            if best is None or cost < best[0]:
                best = (cost, t)
        if best is None or best[0] >= MATCH_PX:
            s["unmatched_lines"] += 1
            continue
        t = best[1]
        s["frames_seen"].add(t["frame"])
        used = set()
        for m in t["markers"]:
            s["true_markers"] += 1
            near = [(corner_rms(r["corners"], m["corners"]), k) for k, r in enumerate(reported)]
            near = [x for x in near if x[0] < MATCH_PX]
            if not near:
                continue
            rms, k = min(near)
            used.add(k)
            r = reported[k]
            if r["id"] != m["id"]:
                s["wrong_ids"] += 1
                continue
            s["found"] += 1
            s["worst_corner_rms_px"] = max(s["worst_corner_rms_px"], rms)
            s["worst_rotation_deg"] = max(s["worst_rotation_deg"],
                                          rotation_error_deg(m["rotation"], r["rotation"]))
            dist = float(np.linalg.norm(m["translation"]))
            s["worst_translation_rel"] = max(
                s["worst_translation_rel"],
                float(np.linalg.norm(np.subtract(m["translation"], r["translation"]))) / dist)
        s["false_positives"] += len(reported) - len(used)
    s["frames_seen"] = len(s["frames_seen"])
    s["rate"] = s["found"] / max(s["true_markers"], 1)
    failures = []
    if s["lines"] < MIN_LINES:
        failures.append(f"{s['lines']} lines < {MIN_LINES}")
    if s["unmatched_lines"]:
        failures.append(f"{s['unmatched_lines']} lines match no frame")
    if s["false_positives"]:
        failures.append(f"{s['false_positives']} false positives")
    if s["wrong_ids"]:
        failures.append(f"{s['wrong_ids']} wrong ids")
    if s["rate"] < 0.95:
        failures.append(f"found {s['found']} of {s['true_markers']} markers")
    if s["worst_rotation_deg"] > 1.0:
        failures.append(f"rotation error {s['worst_rotation_deg']:.3f}° > 1°")
    if s["worst_translation_rel"] > 0.01:
        failures.append(f"translation error {100 * s['worst_translation_rel']:.3f} % > 1 %")
    s["failures"] = failures
    return s


def check(work, logs):
    with open(os.path.join(work, "truth.json")) as f:
        truth = json.load(f)
    failed = False
    for log in logs:
        with open(log) as f:
            lines = [json.loads(x) for x in f if x.strip()]
        s = judge(truth, lines)
        s["log"] = log
        print(json.dumps(s))
        failed |= bool(s["failures"])
    return 1 if failed else 0


def selftest(work):
    with open(os.path.join(work, "truth.json")) as f:
        truth = json.load(f)
    lines = [{"frame": t["frame"], "markers": [dict(m) for m in t["markers"]]}
             for t in truth] * 2
    if judge(truth, lines)["failures"]:
        raise SystemExit(f"the truth itself fails: {judge(truth, lines)['failures']}")
    k = next(i for i, line in enumerate(lines) if line["markers"])

    def changed(edit):
        bad = json.loads(json.dumps(lines))
        edit(bad[k]["markers"][0])
        return judge(truth, bad)["failures"]

    turn = np.array([[1, 0, 0], [0, np.cos(0.026), -np.sin(0.026)],
                     [0, np.sin(0.026), np.cos(0.026)]])  # 1.49°
    cases = {
        "turned 1.5°": lambda m: m.update(rotation=(np.asarray(m["rotation"]) @ turn).tolist()),
        "moved 2 %": lambda m: m.update(translation=(1.02 * np.asarray(m["translation"])).tolist()),
        "another id": lambda m: m.update(id=m["id"] + 1),
    }
    result = {name: changed(edit) for name, edit in cases.items()}
    print(json.dumps({"selftest": result}))
    missed = [name for name, failures in result.items() if not failures]
    if missed:
        raise SystemExit(f"the judge accepted: {missed}")
    return 0


def main(argv):
    if len(argv) >= 2 and argv[0] == "make":
        frames = int(argv[argv.index("--frames") + 1]) if "--frames" in argv else 48
        seed = int(argv[argv.index("--seed") + 1]) if "--seed" in argv else 5
        make(argv[1], frames, seed)
        return 0
    if len(argv) == 2 and argv[0] == "selftest":
        return selftest(argv[1])
    if len(argv) >= 3 and argv[0] == "check":
        return check(argv[1], argv[2:])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
