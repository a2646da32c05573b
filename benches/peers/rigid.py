"""2D rigid bodies in pymunk (Chipmunk2D), the work of cgar's
`rigid_container_1000/settled_step`: 1000 boxes of 0.5 m and 1 kg (friction 0.6, no bounce)
dropped from a loose 25 x 40 grid into a container 20 m wide (floor and two 60 m walls,
static), gravity 9.81 m/s^2, dt = 1/60 s, 10 solver iterations, no sleeping. After 600 steps
the pile rests; the median time of steps 600-899 is reported.

usage: python rigid.py [--threads 1|2]
"""
import argparse
import random
import statistics
import time

import pymunk

from timing import report


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    space = pymunk.Space(threaded=args.threads > 1)
    if args.threads > 1:
        space.threads = args.threads
    space.iterations = 10
    space.gravity = (0.0, -9.81)
    w, h = 20.0, 60.0
    # walls as thick as cgar's (0.2 m boxes just outside the 20 m interior)
    for a, b in [((-w / 2 - 0.1, -0.1), (w / 2 + 0.1, -0.1)),
                 ((-w / 2 - 0.1, 0.0), (-w / 2 - 0.1, h)),
                 ((w / 2 + 0.1, 0.0), (w / 2 + 0.1, h))]:
        seg = pymunk.Segment(space.static_body, a, b, 0.1)
        seg.friction = 0.6
        space.add(seg)
    rng = random.Random(0)
    bodies = []
    for r in range(40):
        for c in range(25):
            body = pymunk.Body(1.0, pymunk.moment_for_box(1.0, (0.5, 0.5)))
            body.position = (-w / 2 + 1.0 + c * 0.72 + rng.uniform(-0.05, 0.05), 2.0 + r * 0.72)
            body.angle = rng.uniform(-0.3, 0.3)
            shape = pymunk.Poly.create_box(body, (0.5, 0.5))
            shape.friction, shape.elasticity = 0.6, 0.0
            space.add(body, shape)
            bodies.append(body)
    dt = 1.0 / 60.0
    for _ in range(600):
        space.step(dt)
    times = []
    for _ in range(300):
        t0 = time.perf_counter()
        space.step(dt)
        times.append(time.perf_counter() - t0)
    inside = sum(1 for b in bodies if -w / 2 < b.position.x < w / 2 and 0 < b.position.y < h)
    fastest = max(b.velocity.length for b in bodies)
    report("rigid_container_1000/settled_step", f"pymunk-{pymunk.version}-{args.threads}t",
           statistics.median(times), "one step", boxes_inside=inside, max_speed_m_s=fastest)


if __name__ == "__main__":
    main()
