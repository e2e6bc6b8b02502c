// LAS read throughput (a benchmark, not a test).
//   um_las_bench replicate <in.las> <out.las> <points>   tiles the cloud with x/y offsets
//   um_las_bench read <file.las> [repeats] [class,class...]
//   um_las_bench stream <file.las> [repeats] [class,class...]   streamLas(), nothing stored
// "read" reads the file `repeats` times (default 5; the first warms the page cache) and prints
// the median and best M points/s of the warm runs.
#include "umLas.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

int main(int argc, char** argv)
{
  using namespace um::las;
  try
  {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "replicate" && argc == 5)
    {
      const LasFile in = readLas(argv[2]);
      const std::size_t want = std::strtoull(argv[4], nullptr, 10);
      const std::size_t n = in.points.size();
      if (n == 0)
      {
        std::fprintf(stderr, "um_las_bench: '%s' has no points\n", argv[2]);
        return 1;
      }
      const double dx = in.header.max[0] - in.header.min[0] + 1.0;
      const double dy = in.header.max[1] - in.header.min[1] + 1.0;
      const std::size_t side = std::size_t(std::ceil(std::sqrt(double(want) / double(n))));
      PointCloud out;
      auto grow = [want](auto& v, const auto& src, std::size_t per)
      {
        if (!src.empty())
        {
          v.reserve(want * per);
        }
      };
      grow(out.xyz, in.points.xyz, 3);
      grow(out.classification, in.points.classification, 1);
      grow(out.intensity, in.points.intensity, 1);
      grow(out.returnNumber, in.points.returnNumber, 1);
      grow(out.numberOfReturns, in.points.numberOfReturns, 1);
      grow(out.gpsTime, in.points.gpsTime, 1);
      grow(out.rgb, in.points.rgb, 3);
      for (std::size_t k = 0; out.size() < want; ++k)
      {
        const double ox = dx * double(k % side), oy = dy * double(k / side);
        for (std::size_t i = 0; i < n && out.size() < want; ++i)
        {
          out.xyz.push_back(in.points.xyz[3 * i] + ox);
          out.xyz.push_back(in.points.xyz[3 * i + 1] + oy);
          out.xyz.push_back(in.points.xyz[3 * i + 2]);
          out.classification.push_back(in.points.classification[i]);
          out.intensity.push_back(in.points.intensity[i]);
          out.returnNumber.push_back(in.points.returnNumber[i]);
          out.numberOfReturns.push_back(in.points.numberOfReturns[i]);
          if (!in.points.gpsTime.empty())
          {
            out.gpsTime.push_back(in.points.gpsTime[i]);
          }
          for (std::size_t c = 0; c < 3 && !in.points.rgb.empty(); ++c)
          {
            out.rgb.push_back(in.points.rgb[3 * i + c]);
          }
        }
      }
      WriteOptions wo;
      wo.pointFormat = in.header.pointFormat;
      wo.scale = in.header.scale;
      wo.crs = in.header.crs;
      writeLas(argv[3], out, wo);
      std::printf("%s: %zu points, format %d\n", argv[3], out.size(), wo.pointFormat);
      return 0;
    }
    if ((mode == "read" || mode == "stream") && argc >= 3)
    {
      const int repeats = argc > 3 ? std::max(2, std::atoi(argv[3])) : 5;
      ReadOptions ro;
      if (argc > 4)
      {
        std::stringstream list(argv[4]);
        std::string item;
        while (std::getline(list, item, ','))
        {
          ro.classes.push_back(std::atoi(item.c_str()));
        }
      }
      std::vector<double> rates, cpuRates;
      std::size_t points = 0, kept = 0;
      int format = 0;
      for (int r = 0; r < repeats; ++r)
      {
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        std::size_t streamed = 0;
        Header hd;
        if (mode == "stream")
        {
          hd = streamLas(argv[2], ro, [&streamed](const PointCloud& c) { streamed += c.size(); });
        }
        else
        {
          const LasFile f = readLas(argv[2], ro);
          hd = f.header;
          streamed = f.points.size();
        }
        const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
        const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        points = hd.pointCount;
        kept = streamed;
        format = hd.pointFormat;
        if (r > 0)
        {
          rates.push_back(double(points) / s / 1e6);
          cpuRates.push_back(double(points) / cpu / 1e6);
        }
      }
      std::sort(rates.begin(), rates.end());
      std::sort(cpuRates.begin(), cpuRates.end());
      // Wall time is what a user waits; CPU time (user + system of this process) is what the
      // reader costs when the machine is shared.
      std::printf("%s: %zu points (format %d), %zu kept; warm read, %zu runs: wall median %.1f "
                  "(best %.1f), CPU median %.1f M points/s\n",
        argv[2], points, format, kept, rates.size(), rates[rates.size() / 2], rates.back(),
        cpuRates[cpuRates.size() / 2]);
      return 0;
    }
    std::fprintf(stderr,
      "usage: um_las_bench replicate <in.las> <out.las> <points>\n"
      "       um_las_bench read|stream <file.las> [repeats] [classes]\n");
    return 2;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "um_las_bench: %s\n", e.what());
    return 1;
  }
}
