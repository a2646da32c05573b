"""Position-only inverse kinematics with ikpy on the chains of cgar's `ik/<solver>/<n>` bench:
n links of length 1/n m along local +x, hinge axes z, y, x in turn (3D), every joint starting
at 0; targets are the forward kinematics of random angles in [-1, 1] rad. One line per n: the
median and mean time of one solve over the targets (criterion's `ik/*/n` cycles through its 64
targets, so its median is close to a mean over them) and the largest position error reached.

usage: python ik.py [--links 2 6 20] [--targets 64]
"""
import argparse
import time
import warnings

import numpy as np

from timing import report

AXES = ([0, 0, 1], [0, 1, 0], [1, 0, 0])


def chain(n):
    from ikpy.chain import Chain
    from ikpy.link import OriginLink, URDFLink

    length = 1.0 / n
    links = [OriginLink()]
    for i in range(n):
        links.append(URDFLink(
            name=f"joint{i}",
            origin_translation=[0.0 if i == 0 else length, 0.0, 0.0],
            origin_orientation=[0.0, 0.0, 0.0],
            rotation=AXES[i % 3],
        ))
    links.append(URDFLink(name="tip", origin_translation=[length, 0.0, 0.0],
                          origin_orientation=[0.0, 0.0, 0.0], joint_type="fixed"))
    mask = [False] + [True] * n + [False]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return Chain(links, active_links_mask=mask)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--links", type=int, nargs="+", default=[2, 6, 20])
    ap.add_argument("--targets", type=int, default=64)
    args = ap.parse_args()
    rng = np.random.default_rng(7)
    for n in args.links:
        c = chain(n)
        zero = np.zeros(n + 2)
        targets = []
        for _ in range(args.targets):
            q = zero.copy()
            q[1:-1] = rng.uniform(-1.0, 1.0, n)
            targets.append(c.forward_kinematics(q)[:3, 3])
        # the geometry agrees with cgar's chain: all joints at 0 put the tip at (1, 0, 0)
        assert np.allclose(c.forward_kinematics(zero)[:3, 3], [1.0, 0.0, 0.0])
        times, errors = [], []
        for t in targets:
            t0 = time.perf_counter()
            q = c.inverse_kinematics(t, initial_position=zero)
            times.append(time.perf_counter() - t0)
            errors.append(float(np.linalg.norm(c.forward_kinematics(q)[:3, 3] - t)))
        report(f"ik/*/{n}", "ikpy", float(np.median(times)), "one solve (median over targets)",
               mean_s=float(np.mean(times)), max_error_m=max(errors), targets=len(targets))


if __name__ == "__main__":
    main()
