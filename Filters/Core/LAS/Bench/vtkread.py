# Throughput of vtkUrbanMeshLASReader (benchmark, not a test):
#   pvpython vtkread.py FILE.las [CLASSES|all] [RECENTRE...]
# with PYTHONPATH=<build>/lib/python3/dist-packages. Reads FILE 4 times per Recentre value (1 and
# 0 unless given), the first a warm-up; prints the median wall rate of the other 3 and the peak
# resident memory of the process (VmHWM: run one process per CLASSES setting to compare peaks).
# Rates are file points (the header's count) per second of wall-clock and of CPU time (user +
# system of the process: the 2-core VM is shared, CPU rates compare work). pvpython refuses an empty argument:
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
    rates, cpu = [], []
    for k in range(4):
        r = vtkUrbanMeshLASReader(); r.SetFileName(sys.argv[1]); r.SetRecentre(recentre)
        r.SetClasses(classes)
        t, c = time.perf_counter(), time.process_time()
        r.Update()
        dt, dc = time.perf_counter() - t, time.process_time() - c
        n = r.GetOutput().GetNumberOfPoints()
        if k:
            rates.append(r.GetHeaderPointCount() / dt / 1e6)
            cpu.append(r.GetHeaderPointCount() / dc / 1e6)
        del r
    rates.sort(); cpu.sort()
    print("Recentre %d Classes '%s': %d points kept of %s, wall median %.1f (best %.1f), "
          "CPU median %.1f M points/s"
          % (recentre, classes, n, sys.argv[1], rates[len(rates)//2], rates[-1], cpu[len(cpu)//2]))
print("peak: VmHWM %.0f MiB" % hwm_mib())
