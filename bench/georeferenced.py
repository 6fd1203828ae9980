#!/usr/bin/python3
"""Georeferenced coordinates (issue 16's target): the tornado's points shifted by an offset in x
and y, written as float64 polydata by VTK's own writer, encoded and verified; functions and
bytes against the unshifted copy. Target: an offset of 10⁶ needs the same functions (±5 %).

    /usr/bin/python3 bench/georeferenced.py [--size 32] [--steps 4] [-o out/georeferenced]

Needs python3-vtk9 (Debian). Prints one row per offset. FUNCVOL=path overrides the binary.
"""
import argparse
import os
import subprocess
import sys

import numpy as np
import vtk
from vtk.util import numpy_support

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FV = os.environ.get("FUNCVOL", os.path.join(ROOT, "build", "funcvol"))


def shifted_series(source_vtis, offset, out):
    os.makedirs(out, exist_ok=True)
    entries = []
    for i, f in enumerate(source_vtis):
        r = vtk.vtkXMLImageDataReader()
        r.SetFileName(f)
        r.Update()
        image = r.GetOutput()
        pts = np.array([image.GetPoint(k) for k in range(image.GetNumberOfPoints())])
        pts[:, 0] += offset
        pts[:, 1] += offset
        poly = vtk.vtkPolyData()
        points = vtk.vtkPoints()
        points.SetDataTypeToDouble()
        points.SetData(numpy_support.numpy_to_vtk(pts, deep=1))
        poly.SetPoints(points)
        poly.GetPointData().AddArray(image.GetPointData().GetArray(0))
        w = vtk.vtkXMLPolyDataWriter()
        name = os.path.join(out, f"s_{i:04d}.vtp")
        w.SetFileName(name)
        w.SetInputData(poly)
        w.Write()
        entries.append(f'<DataSet timestep="{i}" file="{os.path.basename(name)}"/>')
    pvd = os.path.join(out, "s.pvd")
    with open(pvd, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1"><Collection>\n'
                + "\n".join(entries) + "\n</Collection></VTKFile>\n")
    return pvd


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", type=int, default=32)
    ap.add_argument("--steps", type=int, default=4)
    ap.add_argument("-o", "--output", default=os.path.join(ROOT, "out", "georeferenced"))
    a = ap.parse_args()
    os.makedirs(a.output, exist_ok=True)
    grid = os.path.join(a.output, "grid")
    subprocess.run([FV, "gen", "tornado", "--size", str(a.size), "--steps", str(a.steps),
                    "--format", "vti", "-o", grid, "--force"], check=True, capture_output=True)
    vtis = sorted(os.path.join(grid, "tornado", f) for f in os.listdir(os.path.join(grid, "tornado"))
                  if f.endswith(".vti"))
    print(f"tornado {a.size}³ × {a.steps} steps as float64 polydata, e_th 0.05, shifted by "
          f"(offset, offset, 0)")
    print(f"{'offset':>10} {'functions':>10} {'vs 0':>7} {'bytes':>8} {'verify':>7}")
    base = None
    for offset in (0.0, 1e3, 1e6, 1e7):
        pvd = shifted_series(vtis, offset, os.path.join(a.output, f"off_{offset:g}"))
        fvol = os.path.join(a.output, f"off_{offset:g}.fvol")
        r = subprocess.run([FV, "encode", pvd, "-o", fvol, "--force"], capture_output=True,
                           text=True)
        fields = dict(kv.split("=") for kv in r.stdout.split() if "=" in kv)
        functions = int(fields["functions"])
        base = base or functions
        v = subprocess.run([FV, "verify", fvol, pvd], capture_output=True, text=True)
        print(f"{offset:>10g} {functions:>10} {functions / base - 1:>+7.1%} {fields['bytes']:>8} "
              f"{'ok' if v.returncode == 0 else 'FAILED':>7}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
