# Throughput of vtkUrbanMeshLASReader (benchmark, not a test): pvpython vtkread.py FILE.las
# with PYTHONPATH=<build>/lib/python3/dist-packages. Median of 3 warm reads per Recentre value.
import time, sys
from urbanmesh import vtkUrbanMeshLASReader
for recentre in (1, 0):
    rates = []
    for k in range(4):
        r = vtkUrbanMeshLASReader(); r.SetFileName(sys.argv[1]); r.SetRecentre(recentre)
        t = time.perf_counter(); r.Update(); dt = time.perf_counter() - t
        n = r.GetOutput().GetNumberOfPoints()
        if k: rates.append(n / dt / 1e6)
        del r
    rates.sort()
    print("Recentre", recentre, n, "points, wall median %.1f M points/s" % rates[len(rates)//2])
