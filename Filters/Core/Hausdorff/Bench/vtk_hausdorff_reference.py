"""Reference timing: VTK's vtkHausdorffDistancePointSetFilter (POINT_TO_CELL) on the same meshes
as um_hausdorff_bench. Run with /usr/bin/python3 (needs `import vtk`):

    /usr/bin/python3 vtk_hausdorff_reference.py [shared-dir]

Prints user CPU and wall time of one Update() (both directions), the Hausdorff distance and the
per-direction max/mean of the "Distance" arrays, to compare with the bench's stats.
"""
import os
import resource
import sys
import time

import vtk
from vtk.util.numpy_support import vtk_to_numpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "..",
                                "Testing", "Benchmarks"))
import um_process_stats  # noqa: E402

shared = sys.argv[1] if len(sys.argv) > 1 else "/work/shared"
d = shared + "/data/meshes/"


def read(name):
    r = vtk.vtkPLYReader()
    r.SetFileName(d + name)
    r.Update()
    return r.GetOutput()


A = read("ahn3_02533_poisson_d11.ply")
B = read("ahn3_02533_poisson_d10.ply")
print("VTK", vtk.vtkVersion.GetVTKVersion())
print("A", A.GetNumberOfPoints(), A.GetNumberOfCells(), "B", B.GetNumberOfPoints(),
      B.GetNumberOfCells(), flush=True)
f = vtk.vtkHausdorffDistancePointSetFilter()
f.SetInputData(0, A)
f.SetInputData(1, B)
f.SetTargetDistanceMethod(vtk.vtkHausdorffDistancePointSetFilter.POINT_TO_CELL)
c0 = resource.getrusage(resource.RUSAGE_SELF).ru_utime
t0 = time.time()
f.Update()
print("Update: %.2f s cpu, %.2f s wall" % (resource.getrusage(resource.RUSAGE_SELF).ru_utime - c0,
                                           time.time() - t0))
print("hausdorff", f.GetHausdorffDistance(), "relative", f.GetRelativeDistance())
a = vtk_to_numpy(f.GetOutput(0).GetPointData().GetArray("Distance"))
b = vtk_to_numpy(f.GetOutput(1).GetPointData().GetArray("Distance"))
print("A->B max %.6g mean %.6g" % (a.max(), a.mean()))
print("B->A max %.6g mean %.6g" % (b.max(), b.mean()))
print("maxrss MB", um_process_stats.peak_rss_kb() / 1024)
