// Resident memory and CPU time of this process, for benchmarks and diagnostics: the one reader
// of /proc/self/status (VmRSS, VmHWM) in the project's C++.
#pragma once

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/resource.h>
#define UM_HAVE_GETRUSAGE 1
#endif

namespace um
{
/// A "Key:  1234 kB" line of /proc/self/status in KiB, or -1 where there is no such file or line
/// (not Linux, or a kernel without it).
inline long procStatusKiB(const char* key)
{
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::size_t n = std::strlen(key);
  while (std::getline(status, line))
  {
    if (line.compare(0, n, key) == 0 && line.size() > n && line[n] == ':')
    {
      return std::atol(line.c_str() + n + 1);
    }
  }
  return -1;
}

/// Resident set of the process now (VmRSS) in KiB, -1 when unknown.
inline long residentKiB()
{
  return procStatusKiB("VmRSS");
}

/// Peak resident set of the process (VmHWM, since the start or the last resetPeakResident()) in
/// KiB; without /proc the getrusage maximum (never reset; KiB on Linux, bytes on macOS); -1 when
/// unknown.
inline long peakResidentKiB()
{
  const long hwm = procStatusKiB("VmHWM");
  if (hwm >= 0)
  {
    return hwm;
  }
#ifdef UM_HAVE_GETRUSAGE
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0)
  {
#if defined(__APPLE__)
    return static_cast<long>(usage.ru_maxrss / 1024);
#else
    return static_cast<long>(usage.ru_maxrss);
#endif
  }
#endif
  return -1;
}

/// Resets VmHWM to the current resident set (writes 5 to /proc/self/clear_refs, Linux >= 4.0), so
/// that peakResidentKiB() then measures what follows. False when the kernel does not allow it.
inline bool resetPeakResident()
{
  std::ofstream clear("/proc/self/clear_refs");
  if (!clear)
  {
    return false;
  }
  clear << "5";
  clear.flush();
  return static_cast<bool>(clear);
}

/// User + system CPU seconds of the process so far (all threads), 0 when unknown.
inline double cpuSeconds()
{
#ifdef UM_HAVE_GETRUSAGE
  rusage u{};
  if (getrusage(RUSAGE_SELF, &u) == 0)
  {
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
      1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  }
#endif
  return 0.0;
}
} // namespace um
