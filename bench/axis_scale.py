#!/usr/bin/python3
"""Axes in different units (issue 16): an ocean-atlas-like step — longitude and latitude in
degrees on a 1.5° grid, depth in metres on irregular levels, a temperature with fronts and
eddies over the horizontal and a thermocline in depth — written as float64 polydata by VTK's own
writer, then encoded as is (the encoder warns, and its guard stops a fit that needs more than one
function per 10 points) and with the --axis-scale the warning names. Prints one row per run:
functions, bytes, seconds, exit status, verify.

    /usr/bin/python3 bench/axis_scale.py [--nx 120] [--ny 60] [-o out/axis_scale]

Needs python3-vtk9 (Debian). FUNCVOL=path overrides the binary.
"""
import argparse
import json
import os
import re
import subprocess
import time

import numpy as np
import vtk
from vtk.util import numpy_support

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FV = os.environ.get("FUNCVOL", os.path.join(ROOT, "build", "funcvol"))
LEVELS = [0, 10, 20, 30, 50, 75, 100, 125, 150, 200, 250, 300, 400, 500, 700, 1000, 1500, 2000,
          3000, 4000, 5000]


def atlas(nx, ny, path):
    lon = np.arange(nx) * 1.5
    lat = -45 + np.arange(ny) * 1.5
    z, y, x = np.meshgrid(np.array(LEVELS, float), lat, lon, indexing="ij")
    # Basin-scale gradient, 40 eddies (σ 2–4°, each with its own depth decay) and a thermocline
    # 40 m thick whose depth varies by ±150 m across the basin.
    rng = np.random.default_rng(7)
    surface = 20 * np.cos(np.radians(y)) + 3 * np.sin(2 * np.pi * x / 40) * np.cos(2 * np.pi * y / 30)
    for _ in range(40):
        cx, cy = rng.uniform(0, lon[-1]), rng.uniform(lat[0], lat[-1])
        s, a, d = rng.uniform(2, 4), rng.uniform(-2, 2), rng.uniform(100, 800)
        surface = surface + a * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * s * s) - z / d)
    thermocline = 300 + 150 * np.sin(2 * np.pi * x / 60) * np.cos(2 * np.pi * y / 45)
    temperature = 2 + (surface - 2) * 0.5 * (1 - np.tanh((z - thermocline) / 40))
    pts = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    poly = vtk.vtkPolyData()
    points = vtk.vtkPoints()
    points.SetDataTypeToDouble()
    points.SetData(numpy_support.numpy_to_vtk(pts, deep=1))
    poly.SetPoints(points)
    t = numpy_support.numpy_to_vtk(temperature.ravel().astype(np.float32), deep=1)
    t.SetName("temperature")
    poly.GetPointData().AddArray(t)
    w = vtk.vtkXMLPolyDataWriter()
    w.SetInputData(poly)
    w.SetFileName(path)
    assert w.Write() == 1
    return len(pts)


def run(args, timeout=None):
    t0 = time.time()
    try:
        r = subprocess.run([FV] + args, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        r = subprocess.CompletedProcess(args, 124, "", f"stopped after {timeout} s")
    return r, time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=120)
    ap.add_argument("--ny", type=int, default=60)
    ap.add_argument("-o", default=os.path.join(ROOT, "out", "axis_scale"))
    ap.add_argument("--timeout", type=float, default=600, help="seconds per encode")
    a = ap.parse_args()
    os.makedirs(a.o, exist_ok=True)
    vtp = os.path.join(a.o, "atlas.vtp")
    n = atlas(a.nx, a.ny, vtp)
    print(f"atlas step: {a.nx}×{a.ny} points 1.5° apart × {len(LEVELS)} levels (0–5000 m), "
          f"{n} points; e_th 0.05")
    print(f"{'run':<28} {'exit':>4} {'functions':>9} {'bytes':>9} {'seconds':>8}  verify / message")
    suggested = None
    for name, extra in [("as is", []), ("as is, no guard", ["--min-points-per-function", "0"]),
                        ("--axis-scale (suggested)", None)]:
        if extra is None:
            if not suggested:
                continue
            extra = ["--axis-scale", suggested]
            name = f"--axis-scale {suggested}"
        out = os.path.join(a.o, re.sub(r"[^a-z0-9]+", "_", name) + ".fvol")
        r, seconds = run(["encode", vtp, "-o", out, "-f"] + extra, a.timeout)
        m = re.search(r"--axis-scale ([0-9.e,+-]+)", r.stderr)
        if m and not suggested:
            suggested = m.group(1)
        if r.returncode == 0:
            info = json.loads(run(["info", "--json", out])[0].stdout)
            v, _ = run(["verify", out, vtp])
            tail = "verify ok" if v.returncode == 0 else "verify FAILED"
            print(f"{name:<28} {0:>4} {info['functions']:>9} {info['bytes']:>9} {seconds:>8.1f}  {tail}")
        else:
            msg = r.stderr.strip().splitlines()[-1][:90]
            print(f"{name:<28} {r.returncode:>4} {'-':>9} {'-':>9} {seconds:>8.1f}  {msg}")
        if name == "as is":
            warn = [l for l in r.stderr.splitlines() if "warning" in l]
            print("  " + (warn[0].strip()[:160] if warn else "(no warning)"))


if __name__ == "__main__":
    main()
