"""Run by pvbatch (ParaView's Python, no display): opens an XDMF index with one reader and saves what ParaView
sees at every time step into an .npz, for dctest.py paraview to check against the HDF5 files.

  pvbatch pv_extract.py FILE.xmf XDMFReader|Xdmf3ReaderS OUT.npz
"""
import sys
import numpy as np
from paraview import simple
from paraview import servermanager
from paraview.vtk.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkFiltersCore import vtkCellCenters

fn, reader, out = sys.argv[1:4]
# The two readers spell the file property differently (5.11: XDMFReader FileNames, Xdmf3ReaderS FileName).
r = simple.XDMFReader(FileNames=[fn]) if reader == "XDMFReader" else simple.Xdmf3ReaderS(FileName=[fn])
r.UpdatePipelineInformation()
times = [float(t) for t in (r.TimestepValues or [])]
res = {"times": np.array(times)}
for k, t in enumerate(times or [0.0]):
    r.UpdatePipeline(t)
    d = servermanager.Fetch(r)
    if d.IsA("vtkCompositeDataSet"):
        it = d.NewIterator()
        it.InitTraversal()
        d = it.GetCurrentDataObject()
    res[f"{k}/class"] = np.array(d.GetClassName())
    res[f"{k}/bounds"] = np.array(d.GetBounds())
    res[f"{k}/points"] = np.array(d.GetNumberOfPoints())
    res[f"{k}/cells"] = np.array(d.GetNumberOfCells())
    pts = d.GetPoints() if hasattr(d, "GetPoints") else None  # vtkImageData has none: point by point
    res[f"{k}/xyz"] = (np.array(vtk_to_numpy(pts.GetData())) if pts is not None else
                       np.array([d.GetPoint(i) for i in range(d.GetNumberOfPoints())]).reshape(-1, 3))
    cc = vtkCellCenters()
    cc.SetInputData(d)
    cc.Update()
    cp = cc.GetOutput().GetPoints()
    res[f"{k}/centres"] = np.array(vtk_to_numpy(cp.GetData())) if cp is not None else np.zeros((0, 3))
    for kind, fd in (("point", d.GetPointData()), ("cell", d.GetCellData())):
        for i in range(fd.GetNumberOfArrays()):
            # A copy: the next update frees the reader's arrays (a view then reads garbage).
            res[f"{k}/{kind}/{fd.GetArrayName(i)}"] = np.array(vtk_to_numpy(fd.GetArray(i)))
np.savez(out, **res)
print(f"{reader}: {len(times)} time steps -> {out}")
