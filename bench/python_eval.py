#!/usr/bin/python3
"""The Python module's evaluation against the CLI's, on the same points (issue 15's target:
seq.eval within 1.2× of the CLI's own evaluation time).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_eval.py [--size 32] [--points 1000000]
                                                                  [--repeats 3] [-o out/python_eval]

Generates the tornado (size³ × 10 steps), encodes it (e_th 0.05), draws N uniform random points
in the unit cube and evaluates step 5 at them three ways: `funcvol eval --step 5` (a whole
process: reads the file and the points, evaluates, writes the values), funcvol.open + seq.eval
(the same in Python, points already in memory), and seq.eval alone on an open file. Prints the
best of --repeats wall times of each and the ratio Python / CLI; checks that the values agree to
float32 (the CLI writes float32). Asserts nothing about time. FUNCVOL=path overrides the binary.
"""
import argparse
import os
import platform
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FV = os.environ.get("FUNCVOL", os.path.join(ROOT, "build", "funcvol"))
sys.path.insert(0, os.path.join(ROOT, "build", "python"))
import funcvol  # noqa: E402


def machine():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def best(repeats, fn):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=32)
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "out", "python_eval"))
    a = ap.parse_args()
    os.makedirs(a.output, exist_ok=True)
    data, fvol = os.path.join(a.output, "tornado"), os.path.join(a.output, "tornado.fvol")
    subprocess.run([FV, "gen", "tornado", "--size", str(a.size), "--steps", "10", "-o", data,
                    "--force"], check=True, capture_output=True)
    subprocess.run([FV, "encode", data, "-o", fvol, "--force"], check=True, capture_output=True)
    rng = np.random.default_rng(7)
    # The points as the .f32 file gives them to the CLI: both evaluate at the same positions.
    points = rng.uniform(0, 1, size=(a.points, 3)).astype(np.float32).astype(np.float64)
    pfile, vfile = os.path.join(a.output, "p.f32"), os.path.join(a.output, "v.f32")
    points.astype(np.float32).tofile(pfile)

    cli_s, _ = best(a.repeats, lambda: subprocess.run(
        [FV, "eval", fvol, "--step", "5", "--points", pfile, "-o", vfile, "--force"],
        check=True, capture_output=True))
    cli = np.fromfile(vfile, dtype=np.float32)
    whole_s, _ = best(a.repeats, lambda: funcvol.open(fvol).eval(points, step=5))
    seq = funcvol.open(fvol)
    eval_s, ours = best(a.repeats, lambda: seq.eval(points, step=5))
    agree = np.array_equal(ours.astype(np.float32), cli)

    print(f"machine: {machine()}, {os.cpu_count()} cores; "
          f"tornado {a.size}³, {seq.info['functions']} functions in 10 steps; step 5 at "
          f"{a.points:,} points; best of {a.repeats}")
    print(f"  funcvol eval (process: read, eval, write) {cli_s:8.3f} s")
    print(f"  funcvol.open + seq.eval                   {whole_s:8.3f} s   "
          f"{whole_s / cli_s:.2f}× the CLI")
    print(f"  seq.eval (file open)                      {eval_s:8.3f} s   "
          f"{eval_s / cli_s:.2f}× the CLI")
    print(f"  values equal the CLI's to float32: {'yes' if agree else 'NO'}")
    print(f"target seq.eval ≤ 1.2× the CLI: {'met' if whole_s <= 1.2 * cli_s else 'NOT met'} "
          f"({whole_s / cli_s:.2f}×, open included)")
    return 0 if agree else 1


if __name__ == "__main__":
    sys.exit(main())
