"""Resident memory of this process for the benchmark and evaluation scripts: the one reader of
/proc/self/status (VmRSS, VmHWM) in the project's Python (the C++ one is
Filters/Core/Common/umProcessStats.h).

    import um_process_stats as ps
    ps.reset_peak()          # VmHWM := current RSS (Linux >= 4.0), False if not allowed
    before = ps.rss_kb()
    ...
    peak = ps.peak_rss_kb()  # VmHWM, else getrusage's maximum (never reset)

Scripts outside this folder put it on sys.path first (see Examples/Evaluation/evaluate.py).
"""
import resource
import sys


def status_kb(key):
    """A "Key:  1234 kB" line of /proc/self/status in KiB, -1 without such a file or line."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return int(line.split()[1])
    except OSError:
        pass
    return -1


def rss_kb():
    """Resident set now (VmRSS) in KiB, -1 when unknown."""
    return status_kb("VmRSS")


def peak_rss_kb():
    """Peak resident set (VmHWM since the start or the last reset_peak()) in KiB; without /proc
    getrusage's ru_maxrss (KiB on Linux, bytes on macOS)."""
    hwm = status_kb("VmHWM")
    if hwm >= 0:
        return hwm
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak // 1024 if sys.platform == "darwin" else peak


def reset_peak():
    """Resets VmHWM to the current RSS so that peak_rss_kb() measures what follows."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False
