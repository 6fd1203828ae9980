"""Partitioned VTK files written by VTK's own writers — a .pvtu of three pieces, a .vtm of two
blocks, and a directory holding .pvtu steps beside their pieces — are read by `funcvol encode`
as one step each, never as several: the point count is what VTK's own readers give, and
`verify` meets e_th on every point. Run by CTest with FUNCVOL_CLI (Debian's python3-vtk9)."""
import json
import os
import subprocess

import numpy as np
import pytest

vtk = pytest.importorskip("vtkmodules.all", reason="python3-vtk9 (scripts/install-deps)")
from vtkmodules.util import numpy_support  # noqa: E402

CLI = os.environ.get("FUNCVOL_CLI", "funcvol")


def cloud(n=12, t=0):
    """An n³ lattice as an unstructured grid of vertices with a smooth field "density"."""
    axis = np.linspace(0, 1, n)
    z, y, x = np.meshgrid(axis, axis, axis, indexing="ij")
    pts = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    grid = vtk.vtkUnstructuredGrid()
    points = vtk.vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(pts, deep=1))
    grid.SetPoints(points)
    for i in range(len(pts)):
        grid.InsertNextCell(vtk.VTK_VERTEX, 1, [i])
    r2 = (pts[:, 0] - 0.4 - 0.1 * t) ** 2 + (pts[:, 1] - 0.5) ** 2 + (pts[:, 2] - 0.5) ** 2
    density = numpy_support.numpy_to_vtk(1 + 2 * np.exp(-r2 / 0.05), deep=1)
    density.SetName("density")
    grid.GetPointData().AddArray(density)
    return grid


def write_pvtu(grid, path, pieces=3):
    extract = vtk.vtkExtractUnstructuredGridPiece()
    extract.SetInputData(grid)
    writer = vtk.vtkXMLPUnstructuredGridWriter()
    writer.SetInputConnection(extract.GetOutputPort())
    writer.SetFileName(str(path))
    writer.SetNumberOfPieces(pieces)
    writer.SetStartPiece(0)
    writer.SetEndPiece(pieces - 1)
    assert writer.Write() == 1


def vtk_point_count(path):
    reader = vtk.vtkXMLGenericDataObjectReader()
    reader.SetFileName(str(path))
    reader.Update()
    data = reader.GetOutputDataObject(0)
    return data.GetNumberOfPoints()  # a composite dataset counts the points of its blocks


def encode(src, out):
    r = subprocess.run([CLI, "encode", str(src), "-o", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return json.loads(subprocess.run([CLI, "info", str(out), "--json"], check=True,
                                     capture_output=True, text=True).stdout)


def test_a_pvtu_of_three_pieces_is_one_step(tmp_path):
    write_pvtu(cloud(), tmp_path / "s.pvtu")
    pieces = sorted(p.name for p in tmp_path.rglob("*.vtu"))
    assert len(pieces) == 3, pieces
    info = encode(tmp_path / "s.pvtu", tmp_path / "s.fvol")
    assert info["steps"] == 1
    # As VTK's own reader of the .pvtu counts them (pieces may repeat the points they share).
    assert info["points_per_step"] == vtk_point_count(tmp_path / "s.pvtu") >= 12 ** 3
    assert info["field"] == "density"
    r = subprocess.run([CLI, "verify", str(tmp_path / "s.fvol"), str(tmp_path / "s.pvtu")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_a_multiblock_file_is_one_step(tmp_path):
    mb = vtk.vtkMultiBlockDataSet()
    whole = cloud()
    # Two blocks: the lower and the upper half of the points.
    for b, keep in enumerate((lambda z: z < 0.5, lambda z: z >= 0.5)):
        ids = [i for i in range(whole.GetNumberOfPoints()) if keep(whole.GetPoint(i)[2])]
        sel = vtk.vtkIdTypeArray()
        for i in ids:
            sel.InsertNextValue(i)
        node = vtk.vtkSelectionNode()
        node.SetFieldType(vtk.vtkSelectionNode.POINT)
        node.SetContentType(vtk.vtkSelectionNode.INDICES)
        node.SetSelectionList(sel)
        selection = vtk.vtkSelection()
        selection.AddNode(node)
        extract = vtk.vtkExtractSelection()
        extract.SetInputData(0, whole)
        extract.SetInputData(1, selection)
        extract.Update()
        mb.SetBlock(b, extract.GetOutput())
    writer = vtk.vtkXMLMultiBlockDataWriter()
    writer.SetInputData(mb)
    writer.SetFileName(str(tmp_path / "m.vtm"))
    assert writer.Write() == 1
    info = encode(tmp_path / "m.vtm", tmp_path / "m.fvol")
    assert info["steps"] == 1
    assert info["points_per_step"] == vtk_point_count(tmp_path / "m.vtm") == 12 ** 3


def test_a_directory_of_pvtu_steps_beside_their_pieces(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    for t in range(3):
        write_pvtu(cloud(t=t), run / f"out_{t}.pvtu", pieces=2)
    assert len(list(run.glob("*.vtu"))) == 6  # the pieces sit beside the .pvtu files
    info = encode(run, tmp_path / "d.fvol")
    assert info["steps"] == 3  # not 3 + 6
    assert info["points_per_step"] == vtk_point_count(run / "out_0.pvtu")
    glob_info = encode(str(run / "out_*.pvtu"), tmp_path / "g.fvol")
    assert glob_info["steps"] == 3
