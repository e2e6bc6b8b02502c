# Throughput of vtkUrbanMeshLASReader (benchmark, not a test):
#   pvpython vtkread.py FILE.las [CLASSES|all] [RECENTRE...]
# with PYTHONPATH=<build>/lib/python3/dist-packages. Reads FILE 4 times per Recentre value (1 and
# 0 unless given), the first a warm-up; prints the median wall rate of the other 3 and the peak
# resident memory of the process (VmHWM: run one process per CLASSES setting to compare peaks).
# Rates are file points (the header's count) per second. pvpython refuses an empty argument:
# 'all' means no class filter.
import time, sys
from urbanmesh import vtkUrbanMeshLASReader

def hwm_mib():
    for line in open('/proc/self/status'):
        if line.startswith('VmHWM:'):
            return int(line.split()[1]) / 1024.0
    return -1

classes = sys.argv[2] if len(sys.argv) > 2 and sys.argv[2] != 'all' else ''
recentres = [int(a) for a in sys.argv[3:]] or [1, 0]
print("before reading: VmHWM %.0f MiB" % hwm_mib())
for recentre in recentres:
    rates = []
    for k in range(4):
        r = vtkUrbanMeshLASReader(); r.SetFileName(sys.argv[1]); r.SetRecentre(recentre)
        r.SetClasses(classes)
        t = time.perf_counter(); r.Update(); dt = time.perf_counter() - t
        n = r.GetOutput().GetNumberOfPoints()
        if k: rates.append(r.GetHeaderPointCount() / dt / 1e6)
        del r
    rates.sort()
    print("Recentre %d Classes '%s': %d points kept of %s, wall median %.1f (best %.1f) M points/s"
          % (recentre, classes, n, sys.argv[1], rates[len(rates)//2], rates[-1]))
print("peak: VmHWM %.0f MiB" % hwm_mib())
