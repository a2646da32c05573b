"""Mass-spring cloth, the model of cgar's `cloth_symplectic/N` bench, in NumPy and in Taichi.

N x N particles 0.1 m apart in the x-z plane, 0.1 kg each; structural, shear and bend springs
(k = 1000 N/m each) with damping k_d = 10 N s/m along each spring; gravity 9.81 m/s^2 down
-y; the two corners of row 0 pinned; symplectic Euler, dt = 1 ms, float32.

usage: python cloth.py numpy|taichi N [--threads T] [--validate]
"""
import argparse

import numpy as np

from timing import median_time, report

SPACING, MASS, K, KD, DT = 0.1, 0.1, 1000.0, 10.0, 1e-3
GRAVITY = np.array([0.0, -9.81, 0.0], dtype=np.float32)
# (row step, column step, rest length): each undirected spring once
FAMILIES = [(0, 1, 1.0), (1, 0, 1.0), (1, 1, 2 ** 0.5), (1, -1, 2 ** 0.5), (0, 2, 2.0), (2, 0, 2.0)]


def initial(n):
    rows, cols = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    x = np.zeros((n, n, 3), dtype=np.float32)
    x[..., 0] = cols * SPACING
    x[..., 2] = rows * SPACING
    free = np.ones((n, n, 1), dtype=np.float32)
    free[0, 0] = free[0, n - 1] = 0.0
    return x, np.zeros_like(x), free


def spring_count(n):
    return sum((n - abs(dr)) * (n - abs(dc)) for dr, dc, _ in FAMILIES)


class NumpyCloth:
    """Vectorised by spring family: each family is a pair of array slices."""

    def __init__(self, n, dtype=np.float32):
        self.x, self.v, self.free = (a.astype(dtype) for a in initial(n))
        self.n, self.dtype = n, dtype
        self.g = GRAVITY.astype(dtype)

    def _slices(self, dr, dc):
        n = self.n
        c0, c1 = (0, n - dc) if dc >= 0 else (-dc, n)
        a = (slice(0, n - dr), slice(c0, c1))
        b = (slice(dr, n), slice(c0 + dc, c1 + dc))
        return a, b

    def step(self):
        x, v = self.x, self.v
        f = np.broadcast_to(self.g * MASS, x.shape).astype(self.dtype)
        for dr, dc, rest in FAMILIES:
            a, b = self._slices(dr, dc)
            d = x[b] - x[a]
            length = np.sqrt((d * d).sum(-1, keepdims=True))
            u = d / np.maximum(length, 1e-12)
            dv = ((v[b] - v[a]) * u).sum(-1, keepdims=True)
            fs = (K * (length - rest * SPACING) + KD * dv) * u
            f[a] += fs
            f[b] -= fs
        v += DT / MASS * f * self.free
        x += DT * v


def taichi_cloth(n, threads):
    import taichi as ti

    ti.init(arch=ti.cpu, cpu_max_num_threads=threads, default_fp=ti.f32, offline_cache=True)
    x = ti.Vector.field(3, ti.f32, shape=(n, n))
    v = ti.Vector.field(3, ti.f32, shape=(n, n))
    v_new = ti.Vector.field(3, ti.f32, shape=(n, n))
    free = ti.field(ti.f32, shape=(n, n))
    offsets = []
    for dr, dc, rest in FAMILIES:
        offsets += [(dr, dc, rest * SPACING), (-dr, -dc, rest * SPACING)]
    off = ti.Vector.field(3, ti.f32, shape=len(offsets))
    for i, o in enumerate(offsets):
        off[i] = o
    x0, _, fr = initial(n)
    x.from_numpy(x0)
    free.from_numpy(fr[..., 0])

    @ti.kernel
    def step():
        # gather: each particle sums the forces of its (up to) 12 springs from the old
        # velocities (into v_new: neighbours still read v), then all move
        for i, j in x:
            f = ti.Vector([0.0, -9.81 * MASS, 0.0])
            for k in ti.static(range(len(offsets))):
                i2 = i + ti.cast(off[k][0], ti.i32)
                j2 = j + ti.cast(off[k][1], ti.i32)
                if 0 <= i2 < n and 0 <= j2 < n:
                    d = x[i2, j2] - x[i, j]
                    length = d.norm(1e-12)
                    u = d / length
                    f += (K * (length - off[k][2]) + KD * (v[i2, j2] - v[i, j]).dot(u)) * u
            v_new[i, j] = v[i, j] + DT / MASS * f * free[i, j]
        for i, j in x:
            v[i, j] = v_new[i, j]
            x[i, j] += DT * v_new[i, j]

    def run():
        step()
        ti.sync()

    return run, lambda: x.to_numpy()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("impl", choices=["numpy", "taichi"])
    ap.add_argument("n", type=int)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--validate", action="store_true",
                    help="2000 steps against a float64 NumPy run: the largest position difference")
    args = ap.parse_args()
    n = args.n
    if args.impl == "numpy":
        cloth = NumpyCloth(n)
        step, positions = cloth.step, lambda: cloth.x
        peer = "numpy"
    else:
        step, positions = taichi_cloth(n, args.threads)
        peer = f"taichi-cpu-{args.threads}t"
    # settle into a hanging, moving state first, as the criterion bench does
    for _ in range(200):
        step()
    extra = {"springs": spring_count(n)}
    if args.validate:
        ref = NumpyCloth(n, np.float64)
        for _ in range(1800):
            step()
        for _ in range(2000):
            ref.step()
        extra["max_diff_m_vs_f64"] = float(np.abs(positions() - ref.x).max())
    t, samples = median_time(step)
    report(f"cloth_symplectic/{n}", peer, t, "one step", samples=samples, **extra)


if __name__ == "__main__":
    main()
