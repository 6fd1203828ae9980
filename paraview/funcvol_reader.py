"""funcvol_reader: a ParaView reader for funcvol's .fvol files (a Python plugin, ParaView 5.10+).

Load it with Tools → Manage Plugins → Load New… (this file), or in pvpython with
LoadPlugin("paraview/funcvol_reader.py", ns=globals()); OpenDataFile("x.fvol") then picks the
reader by the extension. `scripts/paraview` and `scripts/pvpython` start ParaView with the plugin
and the funcvol module found (and Debian 12's ParaView 5.11 repaired: paraview/site/).

The reader `FuncvolReader` gives
  - output 0: image data (vtkImageData) at `Resolution` over the data's bounds; 0 0 0 (the
    default) means the input's grid where the series came from one, else 64³;
  - output 1: the points and cells of the mesh named in `MeshFileName` (.vtu, .vtp, .vts, .vtr,
    .vti or legacy .vtk; or a .pvd series — the series the file was encoded from —, of which the
    dataset at or before the time shown is used; none: empty), with the decoded field at its
    points; where the mesh has a point array of the field's name (the data it was encoded from)
    and the time shown is the mesh's own (its .pvd timestep, its TimeValue, or the series has one
    step), that one is kept as NAME_input and NAME_error = decoded − input is added;
  - time: the steps' times for ParaView's time slider; a time between two steps is evaluated
    between them (funcvol's continuous time), not snapped to a step;
  - field data: the file's e_th and, for the step shown (the one at or before the time), its
    index, time, frame kind, e_max and e_rms (relative to the step's value range).
The decoded array is named after the file's field ("value" when the file names none).
"""
import inspect
import os

# ParaView 5.11's paraview.detail.pythonalgorithm imports inspect.getargspec, which Python 3.11
# removed; it uses only `.args`, which getfullargspec gives too.
if not hasattr(inspect, "getargspec"):
    inspect.getargspec = inspect.getfullargspec

import numpy as np
from paraview.util.vtkAlgorithm import (VTKPythonAlgorithmBase, smdomain, smhint, smproperty,
                                        smproxy)
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import (vtkDataObject, vtkImageData, vtkUnstructuredGrid)
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline

import funcvol


def pvd_entries(path):
    """[(timestep, [files…])] of a ParaView collection, in time order (the parts of a timestep
    together)."""
    import xml.etree.ElementTree as ET
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise RuntimeError(f"{path}: not a readable .pvd ({e})")
    by_time = {}
    for d in root.iter("DataSet"):
        try:
            t = float(d.get("timestep", "0"))
        except ValueError:
            raise RuntimeError(f"{path}: timestep {d.get('timestep')!r} is not a number")
        f = d.get("file")
        if not f:
            raise RuntimeError(f"{path}: a DataSet without a file")
        by_time.setdefault(t, []).append(os.path.join(os.path.dirname(path), f))
    if not by_time:
        raise RuntimeError(f"{path}: no DataSet entries")
    return sorted(by_time.items())


def read_mesh(path):
    """The dataset in a VTK file, as an unstructured grid (points and cells kept)."""
    from vtkmodules.vtkFiltersCore import vtkAppendFilter
    from vtkmodules.vtkIOLegacy import vtkDataSetReader
    from vtkmodules.vtkIOXML import vtkXMLGenericDataObjectReader
    if not os.path.isfile(path):
        raise RuntimeError(f"{path}: no such file")
    reader = vtkDataSetReader() if path.lower().endswith(".vtk") else vtkXMLGenericDataObjectReader()
    reader.SetFileName(path)
    reader.Update()
    data = reader.GetOutputDataObject(0)
    if data is None or not data.IsA("vtkDataSet") or data.GetNumberOfPoints() == 0:
        raise RuntimeError(f"{path}: not a VTK dataset with points")
    append = vtkAppendFilter()
    append.AddInputData(data)
    append.Update()
    mesh = vtkUnstructuredGrid()
    mesh.ShallowCopy(append.GetOutput())
    mesh.SetFieldData(data.GetFieldData())  # TimeValue, which the append filter drops
    return mesh


@smproxy.reader(name="FuncvolReader", label="funcvol reader", extensions="fvol",
                file_description="funcvol files")
class FuncvolReader(VTKPythonAlgorithmBase):
    def __init__(self):
        VTKPythonAlgorithmBase.__init__(self, nInputPorts=0, nOutputPorts=2,
                                        outputType="vtkImageData")
        self._file_name = None
        self._sequence = None
        self._resolution = (0, 0, 0)
        self._mesh_file_name = ""
        self._mesh = None
        self._meshes = {}  # a .pvd's mesh of the time last shown, by its timestep

    def FillOutputPortInformation(self, port, info):
        info.Set(vtkDataObject.DATA_TYPE_NAME(),
                 "vtkImageData" if port == 0 else "vtkUnstructuredGrid")
        return 1

    # --- properties -------------------------------------------------------------------------

    @smproperty.stringvector(name="FileName")
    @smdomain.filelist()
    @smhint.filechooser(extensions="fvol", file_description="funcvol files")
    def SetFileName(self, name):
        if name != self._file_name:
            self._file_name = name
            self._sequence = None
            self.Modified()

    @smproperty.intvector(name="Resolution", default_values=[0, 0, 0])
    @smdomain.xml('<Documentation>Samples per axis of the image output; 0 0 0: the input'
                  " grid, else 64 per axis.</Documentation>")
    def SetResolution(self, nx, ny, nz):
        if (nx, ny, nz) != self._resolution:
            self._resolution = (nx, ny, nz)
            self.Modified()

    @smproperty.stringvector(name="MeshFileName", default_values="")
    @smdomain.filelist()
    @smhint.filechooser(extensions="vtu vtp vts vtr vti vtk pvd", file_description="VTK files")
    def SetMeshFileName(self, name):
        name = name or ""
        if name != self._mesh_file_name:
            self._mesh_file_name = name
            self._mesh = None
            self._meshes = {}
            self.Modified()

    def _mesh_at(self, t):
        """The mesh for time t and its own time (None where unknown): a .pvd's dataset at or
        before t (the first before the first), else the one file and its TimeValue."""
        path = self._mesh_file_name
        if path.lower().endswith(".pvd"):
            entries = pvd_entries(path)
            at = [e for e in entries if e[0] <= t + 1e-9 * max(1.0, abs(t))]
            own_time, files = at[-1] if at else entries[0]
            if own_time not in self._meshes:
                if len(files) == 1:
                    mesh = read_mesh(files[0])
                else:  # the parts of one time: appended, as one mesh
                    from vtkmodules.vtkFiltersCore import vtkAppendFilter
                    append = vtkAppendFilter()
                    for f in files:
                        append.AddInputData(read_mesh(f))
                    append.Update()
                    mesh = vtkUnstructuredGrid()
                    mesh.ShallowCopy(append.GetOutput())
                self._meshes = {own_time: mesh}  # one kept: steps are read one at a time
            return self._meshes[own_time], own_time
        if self._mesh is None:
            self._mesh = read_mesh(path)
        time = self._mesh.GetFieldData().GetArray("TimeValue")
        return self._mesh, (time.GetValue(0) if time is not None else None)

    @smproperty.doublevector(name="TimestepValues", information_only="1",
                             si_class="vtkSITimeStepsProperty")
    def GetTimestepValues(self):
        seq = self._open()
        return seq.times.tolist() if seq is not None else None

    # --- pipeline ---------------------------------------------------------------------------

    def _open(self):
        if self._sequence is None and self._file_name:
            self._sequence = funcvol.open(self._file_name)
        return self._sequence

    def _grid(self, seq):
        dims = tuple(int(n) for n in self._resolution)
        if any(n < 0 for n in dims) or (any(n > 0 for n in dims) and not all(n > 0 for n in dims)):
            raise RuntimeError(f"Resolution {dims}: give three positive numbers, or 0 0 0")
        return seq.grid(dims if all(n > 0 for n in dims) else None)

    def RequestInformation(self, request, inInfoVec, outInfoVec):
        seq = self._open()
        if seq is None:
            return 0
        executive = self.GetExecutive()
        times = seq.times
        grid = self._grid(seq)
        for port in range(2):
            info = outInfoVec.GetInformationObject(port)
            info.Remove(executive.TIME_STEPS())
            info.Remove(executive.TIME_RANGE())
            for t in times:
                info.Append(executive.TIME_STEPS(), float(t))
            info.Append(executive.TIME_RANGE(), float(times[0]))
            info.Append(executive.TIME_RANGE(), float(times[-1]))
        nx, ny, nz = grid["dims"]
        outInfoVec.GetInformationObject(0).Set(vtkStreamingDemandDrivenPipeline.WHOLE_EXTENT(),
                                               0, nx - 1, 0, ny - 1, 0, nz - 1)
        return 1

    def _time(self, seq, info):
        """The requested time clamped to the series, and the step at or before it."""
        times = seq.times
        executive = self.GetExecutive()
        t = info.Get(executive.UPDATE_TIME_STEP()) if info.Has(executive.UPDATE_TIME_STEP()) \
            else float(times[0])
        t = min(max(float(t), float(times[0])), float(times[-1]))
        step = int(np.searchsorted(times, t, side="right") - 1)
        return t, max(step, 0)

    def _values(self, seq, t, step, evaluate):
        """f at the step when t is the step's time (exactly the step's decoding), else at t."""
        return evaluate(step=step) if t == float(seq.times[step]) else evaluate(time=t)

    def _field_data(self, data, seq, t, step):
        frame = seq.frames[step]
        fd = data.GetFieldData()
        def add(name, value):
            array = numpy_support.numpy_to_vtk(np.array([value], dtype=np.float64), deep=1)
            array.SetName(name)
            fd.AddArray(array)
        add("e_th", seq.info["e_th"])
        add("step", step)
        add("step_time", frame["time"])
        add("time", t)
        add("e_max", frame["e_max"])
        add("e_rms", frame["e_rms"])
        from vtkmodules.vtkCommonCore import vtkStringArray
        kind = vtkStringArray()
        kind.SetName("frame_kind")
        kind.InsertNextValue(str(frame["kind"]))
        fd.AddArray(kind)

    def RequestData(self, request, inInfoVec, outInfoVec):
        seq = self._open()
        name = seq.info["field"] or "value"
        info0 = outInfoVec.GetInformationObject(0)
        t, step = self._time(seq, info0)

        image = vtkImageData.GetData(outInfoVec, 0)
        grid = self._grid(seq)
        nx, ny, nz = grid["dims"]
        image.SetExtent(0, nx - 1, 0, ny - 1, 0, nz - 1)
        image.SetOrigin(*grid["origin"])
        image.SetSpacing(*grid["spacing"])
        values = self._values(seq, t, step, lambda **when: seq.eval_grid(
            dims=grid["dims"], origin=grid["origin"], spacing=grid["spacing"], **when))
        array = numpy_support.numpy_to_vtk(values.ravel(), deep=1)
        array.SetName(name)
        image.GetPointData().AddArray(array)
        image.GetPointData().SetActiveScalars(name)
        self._field_data(image, seq, t, step)
        image.GetInformation().Set(vtkDataObject.DATA_TIME_STEP(), t)

        out_mesh = vtkUnstructuredGrid.GetData(outInfoVec, 1)
        if self._mesh_file_name:
            mesh, mesh_time = self._mesh_at(t)
            out_mesh.ShallowCopy(mesh)
            points = numpy_support.vtk_to_numpy(out_mesh.GetPoints().GetData()).astype(np.float64)
            decoded = self._values(seq, t, step, lambda **when: seq.eval(points, **when))
            pd = dsa.WrapDataObject(out_mesh).PointData
            given = mesh.GetPointData().GetArray(name)
            # The mesh's own values are of one time: its .pvd timestep or TimeValue, or the only
            # step there is.
            if mesh_time is None and len(seq) == 1:
                mesh_time = float(seq.times[0])
            if (given is not None and given.GetNumberOfComponents() == 1 and
                    mesh_time is not None and abs(mesh_time - t) <= 1e-9 * max(1.0, abs(t))):
                out_mesh.GetPointData().RemoveArray(name)
                original = numpy_support.vtk_to_numpy(given).astype(np.float64)
                pd.append(original, name + "_input")
                pd.append(decoded - original, name + "_error")
            pd.append(decoded, name)
            out_mesh.GetPointData().SetActiveScalars(name)
            self._field_data(out_mesh, seq, t, step)
            out_mesh.GetInformation().Set(vtkDataObject.DATA_TIME_STEP(), t)
        return 1
