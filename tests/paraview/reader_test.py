"""The ParaView reader (paraview/funcvol_reader.py) in pvpython, offscreen, against funcvol's CLI:
OpenDataFile picks it for .fvol; its time steps are the file's; its image output equals
`funcvol export` (same grid, same values to float32) at every step; a time between steps equals
`funcvol eval --time` at the grid's points; Resolution sets the grid over the data's bounds; the
mesh output keeps the named mesh's points and cells, with the decoded field equal to
`funcvol eval` and an error array within e_th of the input on every point — for one step file,
and for the series' .pvd at every step's time (none between steps, none for a file whose time is
not known); field data carry the step's bound and frame kind. Run by CTest through scripts/pvpython with FUNCVOL_CLI set."""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from paraview import servermanager as sm
from paraview.simple import OpenDataFile
from vtkmodules.util import numpy_support
from vtkmodules.vtkIOXML import vtkXMLImageDataReader

CLI = os.environ["FUNCVOL_CLI"]
failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL:", what)


def run(*args):
    subprocess.run([CLI, *args], check=True, capture_output=True)


def read_vti(path):
    reader = vtkXMLImageDataReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def array(data, name):
    a = data.GetPointData().GetArray(name)
    assert a is not None, f"no point array {name}"
    return numpy_support.vtk_to_numpy(a).astype(np.float64)


def grid_points(image):
    n = image.GetNumberOfPoints()
    return np.array([image.GetPoint(i) for i in range(n)], dtype=np.float32)


def cli_eval(fvol, points, when, work):
    points.astype(np.float32).tofile(os.path.join(work, "p.f32"))
    out = os.path.join(work, "v.f32")
    run("eval", fvol, *when, "--points", os.path.join(work, "p.f32"), "-o", out, "--force")
    return np.fromfile(out, dtype=np.float32).astype(np.float64)


with tempfile.TemporaryDirectory() as work:
    data = os.path.join(work, "data")
    fvol = os.path.join(work, "tornado.fvol")
    run("gen", "tornado", "--size", "12", "--steps", "3", "--format", "vti", "-o", data)
    run("encode", os.path.join(data, "tornado.pvd"), "-o", fvol, "--error", "0.05")
    run("export", fvol, "-o", os.path.join(work, "export.pvd"))
    info = json.loads(subprocess.run([CLI, "info", fvol, "--json"], check=True,
                                     capture_output=True, text=True).stdout)

    reader = OpenDataFile(fvol)
    check(reader is not None and reader.GetXMLName() == "FuncvolReader",
          "OpenDataFile picks FuncvolReader for .fvol")
    check(list(reader.TimestepValues) == [0.0, 1.0, 2.0], "time steps are the file's")

    # Image output at each step: export's grid and values (export writes float32).
    export_files = sorted(
        os.path.join(d, f) for d, _, fs in os.walk(work) for f in fs
        if f.endswith(".vti") and not d.startswith(data))
    check(len(export_files) == 3, f"export wrote 3 .vti files ({len(export_files)})")
    name = None
    for step, path in enumerate(export_files):
        reader.UpdatePipeline(float(step))
        image = sm.Fetch(reader)
        ref = read_vti(path)
        name = image.GetPointData().GetArrayName(0)
        check(image.GetDimensions() == ref.GetDimensions(), f"step {step}: dims")
        check(np.allclose(image.GetOrigin(), ref.GetOrigin()) and
              np.allclose(image.GetSpacing(), ref.GetSpacing()), f"step {step}: geometry")
        ours = array(image, name).astype(np.float32)
        theirs = array(ref, ref.GetPointData().GetArrayName(0)).astype(np.float32)
        check(np.allclose(ours, theirs, rtol=1e-6, atol=1e-6),
              f"step {step}: values equal export's (max diff {np.max(np.abs(ours - theirs))})")
        fd = image.GetFieldData()
        check(fd.GetArray("step").GetValue(0) == step, f"step {step}: field data step")
        frame = info["frames"][step]
        check(fd.GetAbstractArray("frame_kind").GetValue(0) == frame["kind"],
              f"step {step}: frame kind as info --json")
        check(fd.GetArray("e_max").GetValue(0) == frame["e_max"], f"step {step}: e_max")
        check(fd.GetArray("e_th").GetValue(0) == info["e_th"], f"step {step}: e_th")

    # Between steps: continuous time, as `funcvol eval --time`.
    reader.UpdatePipeline(1.5)
    image = sm.Fetch(reader)
    cli = cli_eval(fvol, grid_points(image), ["--time", "1.5"], work)
    ours = array(image, name)
    check(np.allclose(ours, cli, rtol=1e-6, atol=1e-6),
          f"t = 1.5 equals eval --time (max diff {np.max(np.abs(ours - cli))})")
    check(image.GetFieldData().GetArray("step").GetValue(0) == 1, "t = 1.5 reports step 1")
    reader.UpdatePipeline(1.0)
    check(not np.allclose(array(sm.Fetch(reader), name), ours), "t = 1.5 is not step 1")

    # Resolution: a grid over the data's bounds.
    reader.Resolution = [5, 6, 7]
    reader.UpdatePipeline(2.0)
    image = sm.Fetch(reader)
    check(image.GetDimensions() == (5, 6, 7), f"Resolution gives 5×6×7 ({image.GetDimensions()})")
    b = image.GetBounds()
    check(np.allclose(b, (0, 1, 0, 1, 0, 1), atol=1e-6), f"over the data's bounds ({b})")
    cli = cli_eval(fvol, grid_points(image), ["--step", "2"], work)
    check(np.allclose(array(image, name), cli, rtol=1e-6, atol=1e-6), "5×6×7 values equal eval")

    # Mesh output: the input step 1's grid as a mesh, decoded at its points.
    mesh_file = sorted(os.path.join(d, f) for d, _, fs in os.walk(data)
                       for f in fs if f.endswith(".vti"))[1]
    reader.MeshFileName = mesh_file
    reader.UpdatePipeline(1.0)
    mesh = sm.Fetch(reader, idx=1)
    given = read_vti(mesh_file)
    check(mesh.GetNumberOfPoints() == given.GetNumberOfPoints(), "mesh: point count")
    check(mesh.GetNumberOfCells() == given.GetNumberOfCells(), "mesh: cell count")
    points = numpy_support.vtk_to_numpy(mesh.GetPoints().GetData())
    decoded = array(mesh, name)
    cli = cli_eval(fvol, points, ["--step", "1"], work)
    check(np.allclose(decoded, cli, rtol=1e-6, atol=1e-6), "mesh: decoded equals eval")
    field = given.GetPointData().GetArrayName(0)
    if field == name:
        original = array(given, field)
        check(np.array_equal(array(mesh, name + "_input"), original), "mesh: input kept")
        error = array(mesh, name + "_error")
        check(np.allclose(error, decoded - original, atol=1e-9), "mesh: error = decoded − input")
        bound = 0.05 * (original.max() - original.min())
        check(np.max(np.abs(error)) <= bound * (1 + 1e-6),
              f"mesh: |error| ≤ e_th on every point ({np.max(np.abs(error))} vs {bound})")
    else:
        check(False, f"mesh field {field} is the file's field {name}")

    # The series as the mesh (its .pvd): at a step's time that step's file, with its input and
    # error; between steps the file before, decoded at the time, without an error array.
    step_files = sorted(os.path.join(d, f) for d, _, fs in os.walk(data)
                        for f in fs if f.endswith(".vti"))
    reader.MeshFileName = os.path.join(data, "tornado.pvd")
    for t in (0, 2):
        reader.UpdatePipeline(float(t))
        mesh = sm.Fetch(reader, idx=1)
        original = array(read_vti(step_files[t]), name)
        check(np.array_equal(array(mesh, name + "_input"), original), f"pvd mesh t={t}: input")
        error = array(mesh, name + "_error")
        bound = 0.05 * (original.max() - original.min())
        check(np.max(np.abs(error)) <= bound * (1 + 1e-6), f"pvd mesh t={t}: |error| ≤ e_th")
    reader.UpdatePipeline(1.5)
    mesh = sm.Fetch(reader, idx=1)
    check(mesh.GetPointData().GetArray(name + "_error") is None, "pvd mesh t=1.5: no error array")
    points = numpy_support.vtk_to_numpy(mesh.GetPoints().GetData())
    cli = cli_eval(fvol, points, ["--time", "1.5"], work)
    check(np.allclose(array(mesh, name), cli, rtol=1e-6, atol=1e-6), "pvd mesh t=1.5: eval --time")

    # A step file without its time (VTK's writer, no TimeValue): the time it belongs to is not
    # known, so no step gets an error array from it.
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    untimed = read_vti(step_files[1])
    untimed.GetFieldData().Initialize()
    writer = vtkXMLImageDataWriter()
    writer.SetInputData(untimed)
    writer.SetFileName(os.path.join(work, "untimed.vti"))
    check(writer.Write() == 1, "untimed mesh written")
    reader.MeshFileName = os.path.join(work, "untimed.vti")
    reader.UpdatePipeline(1.0)
    mesh = sm.Fetch(reader, idx=1)
    check(mesh.GetPointData().GetArray(name + "_error") is None, "untimed mesh: no error array")
    check(mesh.GetPointData().GetArray(name) is not None, "untimed mesh: decoded field")

if failures:
    print(f"{len(failures)} checks failed")
    sys.exit(1)
print("reader_test: all checks passed")
