"""Time of vtkFeaturePreservingDecimate (CostFunction gh / lt / ltl, FeaturePenalty NONE, 2 threads) and
vtkQuadricDecimation to 10%, alternating per run: pvpython THIS mesh.ply RUNS vtkqd,gh,ltl,lt"""
import sys, time
import urbanmesh
from vtkmodules.vtkIOPLY import vtkPLYReader
from vtkmodules.vtkFiltersCore import vtkQuadricDecimation
path, runs = sys.argv[1], int(sys.argv[2])
methods = sys.argv[3].split(",")
r = vtkPLYReader(); r.SetFileName(path); r.Update(); mesh = r.GetOutput()
times = {m: [] for m in methods}
for i in range(runs):
    for m in methods:
        if m == "vtkqd":
            d = vtkQuadricDecimation(); d.SetTargetReduction(0.9)
        else:
            d = urbanmesh.vtkFeaturePreservingDecimate(); d.SetTargetReduction(0.9)
            d.SetFeaturePenaltyToNone(); d.SetNumberOfThreads(2)
            d.SetCostFunction({"gh": 0, "lt": 1, "ltl": 2}[m])
        d.SetInputData(mesh)
        t = time.perf_counter(); d.Update(); t = time.perf_counter() - t
        times[m].append(t)
        print("%s run %d: %.2f s faces %d" % (m, i + 1, t, d.GetOutput().GetNumberOfPolys()), flush=True)
for m in methods:
    s = sorted(times[m]); print("%s median %.2f s (%s)" % (m, s[len(s)//2], " ".join("%.2f" % x for x in times[m])))
