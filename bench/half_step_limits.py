#!/usr/bin/python3
"""What interpolating the raw tornado between steps can reach at t + ½ (issue 14's target).

    /usr/bin/python3 bench/half_step_limits.py [--size 32] [--steps 100] [-o out/half_steps]

Generates the tornado at every half step (`funcvol gen tornado --time-scale 0.5`: step k is
time k/2) and, for every t, compares the formula at t + ½ with three interpolations of the raw
steps t − 1 … t + 2 (no encoding involved):
  linear    (y(t) + y(t + 1)) / 2, what issue 14's max target (0.243) and bench_half_steps's
            "raw" row are;
  cubic     Catmull–Rom through y(t − 1), y(t), y(t + 1), y(t + 2) (weights −1, 9, 9, −1 / 16;
            the ends extrapolated linearly);
  motion    motion-compensated: a Lucas–Kanade flow v from y(t) to y(t + 1) (Gaussian window
            of σ = 2 cells), then (y(t)(x − v/2) + y(t + 1)(x + v/2)) / 2, trilinear.
Errors are |interpolated − formula| divided by the formula's maximum at t + ½ (as e_th is), as
max and RMS over every point and half step. The table also splits the points by whether the
step jumps there, |y(t + 1) − y(t)| > 0.3 of the maximum (the tornado's magnitude is
discontinuous where |r − d| = r₂: a front that moves a fraction of a cell per step), and gives
the worst point's values at t, t + ½ and t + 1. Asserts nothing; exit status 1 when a tool
failed. FUNCVOL=path overrides the binary (default build/funcvol).
"""
import argparse
import json
import os
import platform
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FV = os.environ.get("FUNCVOL", os.path.join(ROOT, "build", "funcvol"))
JUMP = 0.3  # of the maximum: a step that changes a point by more jumps there


def generate(folder, size, steps, time_scale):
    result = subprocess.run([FV, "gen", "tornado", "--size", str(size), "--steps", str(steps),
                             "--time-scale", str(time_scale), "-o", folder, "--force"],
                            capture_output=True, text=True)
    if result.returncode != 0:
        print(f"bench/half_step_limits.py: error: gen tornado: {result.stderr.strip()}",
              file=sys.stderr)
        sys.exit(1)
    with open(os.path.join(folder, "series.json")) as f:
        series = json.load(f)
    nx, ny, nz = series["grid"]["dims"]
    return [np.fromfile(os.path.join(folder, s["values"]), dtype="<f4").astype(np.float64)
            .reshape(nz, ny, nx) for s in series["steps"]]


def smooth(a, sigma):
    """Separable Gaussian filter (edges repeated), axis by axis."""
    radius = int(np.ceil(3 * sigma))
    k = np.exp(-0.5 * (np.arange(-radius, radius + 1) / sigma) ** 2)
    k /= k.sum()
    for axis in range(3):
        padded = np.pad(a, [(radius, radius) if d == axis else (0, 0) for d in range(3)],
                        mode="edge")
        a = sum(k[i] * np.take(padded, range(i, i + a.shape[axis]), axis=axis)
                for i in range(len(k)))
    return a


def trilinear(a, coords):
    """a at fractional (z, y, x) cell coordinates, clamped to the grid."""
    shape = np.array(a.shape)[:, None, None, None]
    c = np.clip(coords, 0, shape - 1)
    lo = np.minimum(np.floor(c).astype(int), shape - 2)
    f = c - lo
    out = np.zeros(a.shape)
    for dz in (0, 1):
        for dy in (0, 1):
            for dx in (0, 1):
                w = ((f[0] if dz else 1 - f[0]) * (f[1] if dy else 1 - f[1]) *
                     (f[2] if dx else 1 - f[2]))
                out += w * a[lo[0] + dz, lo[1] + dy, lo[2] + dx]
    return out


def motion_compensated(a, b, sigma=2.0):
    g = np.gradient(0.5 * (a + b))  # per cell, (z, y, x)
    it = b - a
    m = np.empty(a.shape + (3, 3))
    rhs = np.empty(a.shape + (3,))
    for i in range(3):
        rhs[..., i] = smooth(g[i] * it, sigma)
        for j in range(i, 3):
            m[..., i, j] = m[..., j, i] = smooth(g[i] * g[j], sigma)
    m += (1e-3 * np.trace(m, axis1=-2, axis2=-1) + 1e-12)[..., None, None] * np.eye(3)
    v = np.moveaxis(-np.linalg.solve(m, rhs[..., None])[..., 0], -1, 0)  # cells per step
    cells = np.indices(a.shape).astype(np.float64)
    return 0.5 * (trilinear(a, cells - 0.5 * v) + trilinear(b, cells + 0.5 * v))


class Error:
    def __init__(self):
        self.max = 0.0
        self.sum_sq = 0.0
        self.count = 0

    def add(self, e):
        if e.size:
            self.max = max(self.max, float(np.abs(e).max()))
            self.sum_sq += float((e * e).sum())
            self.count += e.size

    def rms(self):
        return np.sqrt(self.sum_sq / self.count) if self.count else 0.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--size", type=int, default=32)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("-o", "--out", default=os.path.join(ROOT, "out", "half_steps"))
    args = parser.parse_args()
    if args.steps < 2:
        parser.error("--steps must be at least 2")
    os.makedirs(args.out, exist_ok=True)
    half = generate(os.path.join(args.out, "tornado_half"), args.size, 2 * args.steps - 1, 0.5)
    y = half[0::2]
    names = ("linear", "cubic", "motion")
    errors = {(n, part): Error() for n in names for part in ("all", "jump", "smooth")}
    worst = (0.0, 0, 0)
    jumps = 0
    for t in range(args.steps - 1):
        truth = half[2 * t + 1]
        peak = truth.max()
        a, b = y[t], y[t + 1]
        before = y[t - 1] if t > 0 else 2 * a - b
        after = y[t + 2] if t + 2 < args.steps else 2 * b - a
        jump = np.abs(b - a) > JUMP * peak
        jumps += int(jump.sum())
        estimates = {"linear": 0.5 * (a + b), "cubic": (9 * (a + b) - before - after) / 16,
                     "motion": motion_compensated(a, b)}
        for n in names:
            e = (estimates[n] - truth) / peak
            errors[(n, "all")].add(e)
            errors[(n, "jump")].add(e[jump])
            errors[(n, "smooth")].add(e[~jump])
        e = np.abs(estimates["linear"] - truth) / peak
        if e.max() > worst[0]:
            worst = (float(e.max()), t, int(e.argmax()))
    points = args.size ** 3 * (args.steps - 1)
    lines = [f"tornado {args.size}^3, {args.steps} steps: {args.steps - 1} half-steps, "
             f"{points} points; {jumps} ({100 * jumps / points:.3f} %) where the step jumps "
             f"by > {JUMP} of the maximum",
             f"{'at t + 1/2, / max of the data':32} {'max':>8} {'RMS':>8} {'max, jumps':>11} "
             f"{'max, rest':>10} {'RMS, rest':>10}"]
    for n in names:
        lines.append(f"{n:32} {errors[(n, 'all')].max:8.4f} {errors[(n, 'all')].rms():8.5f} "
                     f"{errors[(n, 'jump')].max:11.4f} {errors[(n, 'smooth')].max:10.4f} "
                     f"{errors[(n, 'smooth')].rms():10.5f}")
    _, t, i = worst
    z, rem = divmod(i, args.size * args.size)
    yy, x = divmod(rem, args.size)
    lines.append(f"worst linear point: step {t} → {t + 1}, cell (x {x}, y {yy}, z {z}): "
                 f"y(t) {y[t].flat[i] / half[2 * t + 1].max():.3f}, formula at t + 1/2 "
                 f"{half[2 * t + 1].flat[i] / half[2 * t + 1].max():.3f}, y(t + 1) "
                 f"{y[t + 1].flat[i] / half[2 * t + 1].max():.3f} (of the maximum)")
    lines.append(f"machine: {platform.machine()}, {os.cpu_count()} cores, {platform.system()}")
    text = "\n".join(lines)
    print(text)
    with open(os.path.join(args.out, "half_step_limits.txt"), "w") as f:
        f.write(text + "\n")


if __name__ == "__main__":
    main()
