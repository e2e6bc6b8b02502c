"""Time of vtkFeaturePreservingDecimate with its defaults (LINDSTROM_TURK_LAZY, FeaturePenalty
LINES: feature edges derived in the filter from the dihedral angle and IsFeature) against
vtkQuadricDecimation (defaults), both to TargetReduction 0.9, alternating in one process:

    PYTHONPATH=build-paraview/lib/python3/dist-packages LD_LIBRARY_PATH=build-paraview/lib \\
      nice pvpython Testing/Benchmarks/results/2026-12-20_lt_speed.py MESH.ply [RUNS] [METHODS]

METHODS (comma list, default vtkqd,ltl,ltl-nomask): vtkqd; ltl the filter's defaults on the mesh
with IsFeature from vtkStructureTensorFeatures (its defaults; run once, not timed); ltl-nomask
the same filter on the bare mesh (no IsFeature: LINES has no lines, the plain LT lazy cost).
Prints each run, the medians, the ratio vtkqd / ours, and the load average before and after."""
import os
import sys
import time

import urbanmesh
from vtkmodules.vtkFiltersCore import vtkQuadricDecimation
from vtkmodules.vtkIOPLY import vtkPLYReader

path = sys.argv[1]
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5
methods = (sys.argv[3] if len(sys.argv) > 3 else "vtkqd,ltl,ltl-nomask").split(",")
print("load average before: %.2f %.2f %.2f" % os.getloadavg(), flush=True)
r = vtkPLYReader()
r.SetFileName(path)
r.Update()
bare = r.GetOutput()
featured = None
if "ltl" in methods:
    t = time.perf_counter()
    s = urbanmesh.vtkStructureTensorFeatures()
    s.SetInputData(bare)
    s.Update()
    featured = s.GetOutput()
    arr = featured.GetPointData().GetArray("IsFeature")
    n = sum(1 for i in range(arr.GetNumberOfTuples()) if arr.GetTuple1(i) != 0)
    print("IsFeature: %d of %d points (vtkStructureTensorFeatures %.2f s, not timed below)" % (
        n, featured.GetNumberOfPoints(), time.perf_counter() - t), flush=True)
times = {m: [] for m in methods}
for i in range(runs):
    for m in methods:
        if m == "vtkqd":
            d = vtkQuadricDecimation()
            d.SetInputData(bare)
        else:
            d = urbanmesh.vtkFeaturePreservingDecimate()
            d.SetInputData(featured if m == "ltl" else bare)
        d.SetTargetReduction(0.9)
        t = time.perf_counter()
        d.Update()
        t = time.perf_counter() - t
        times[m].append(t)
        extra = ""
        if m != "vtkqd":
            extra = ", feature edges %d" % d.GetNumberOfFeatureEdges()
        print("%s run %d: %.3f s, faces %d%s" % (m, i + 1, t, d.GetOutput().GetNumberOfPolys(),
                                                extra), flush=True)
med = {}
for m in methods:
    s = sorted(times[m])
    med[m] = s[len(s) // 2]
    print("%s median %.3f s (%s)" % (m, med[m], " ".join("%.3f" % x for x in times[m])))
if "vtkqd" in med:
    for m in methods:
        if m != "vtkqd":
            print("vtkqd / %s: %.2fx" % (m, med["vtkqd"] / med[m]))
print("load average after: %.2f %.2f %.2f" % os.getloadavg())
