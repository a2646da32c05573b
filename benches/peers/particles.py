"""One explicit Euler step of 1,000,000 particles under gravity and a wind force, float32 —
the work of cgar's `particles_1M/explicit_euler_step` (positions, velocities and masses: 28
bytes a particle) — in NumPy (in place) and Taichi; `memcpy` copies the same bytes (the
bandwidth limit, beside cgar's `particles_1M/memcpy_same_bytes_28MB`).

usage: python particles.py numpy|taichi|memcpy [--threads T]
"""
import argparse

import numpy as np

from timing import median_time, report

N = 1_000_000
DT = 1e-6
GRAVITY = np.array([0.0, -9.81, 0.0], dtype=np.float32)
WIND = np.array([0.3, 0.0, 0.1], dtype=np.float32)  # N, on every particle


def state():
    f = np.arange(N, dtype=np.float32)
    x = np.stack([np.sin(f), np.cos(f), np.zeros(N, np.float32)], axis=1)
    v = np.tile(np.array([0.0, 1.0, 0.0], np.float32), (N, 1))
    m = np.ones(N, np.float32)
    return x, v, m


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("impl", choices=["numpy", "taichi", "memcpy"])
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    x, v, m = state()
    if args.impl == "numpy":
        inv_m = (1.0 / m)[:, None]
        tmp = np.empty_like(v)

        def step():
            # the lecture's explicit Euler: x with the old v, then v
            np.multiply(v, np.float32(DT), out=tmp)
            np.add(x, tmp, out=x)
            np.multiply(WIND, inv_m, out=tmp)
            np.add(tmp, GRAVITY, out=tmp)
            np.multiply(tmp, np.float32(DT), out=tmp)
            np.add(v, tmp, out=v)

        t, samples = median_time(step)
        report("particles_1M/explicit_euler_step", "numpy-inplace", t, "one step", samples=samples)
    elif args.impl == "memcpy":
        dx, dv, dm = np.empty_like(x), np.empty_like(v), np.empty_like(m)

        def copy():
            np.copyto(dx, x)
            np.copyto(dv, v)
            np.copyto(dm, m)

        t, samples = median_time(copy)
        report("particles_1M/memcpy_same_bytes_28MB", "numpy-copyto", t, "28 MB copied",
               samples=samples)
    else:
        import taichi as ti

        ti.init(arch=ti.cpu, cpu_max_num_threads=args.threads, default_fp=ti.f32)
        tx = ti.Vector.field(3, ti.f32, shape=N)
        tv = ti.Vector.field(3, ti.f32, shape=N)
        tm = ti.field(ti.f32, shape=N)
        tx.from_numpy(x)
        tv.from_numpy(v)
        tm.from_numpy(m)
        g = ti.Vector(list(GRAVITY))
        w = ti.Vector(list(WIND))

        @ti.kernel
        def step():
            for i in tx:
                tx[i] += DT * tv[i]
                tv[i] += DT * (g + w / tm[i])

        def run():
            step()
            ti.sync()

        t, samples = median_time(run)
        report("particles_1M/explicit_euler_step", f"taichi-cpu-{args.threads}t", t, "one step",
               samples=samples)


if __name__ == "__main__":
    main()
