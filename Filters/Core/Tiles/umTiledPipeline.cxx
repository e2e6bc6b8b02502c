#include "umTiledPipeline.h"

#include "umTiledPipelineStages.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <string>

namespace um
{
namespace tiles
{
namespace
{
using Clock = std::chrono::steady_clock;

} // namespace

namespace
{
double statusMiB(const char* field)
{
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string name(field);
  while (std::getline(f, line))
  {
    if (line.rfind(name, 0) == 0)
    {
      std::istringstream s(line.substr(name.size()));
      double kb = 0;
      s >> kb;
      return kb / 1024.0;
    }
  }
  return 0;
}
} // namespace

double peakResidentMiB()
{
  return statusMiB("VmHWM:");
}

double residentMiB()
{
  return statusMiB("VmRSS:");
}

double cpuSeconds()
{
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

TiledPipelineReport runTiledPipeline(const std::string& input, const TiledPipelineOptions& o)
{
  // The stages of umTiledPipelineStages.h in one process, tile after tile.
  auto log = [&](const std::string& s)
  {
    if (o.log)
      o.log(s);
  };
  checkTiledOptions(o);
  TiledPipelineReport r;
  auto t0 = Clock::now();
  double c0 = cpuSeconds();
  r.split = splitIntoTiles(input, o.scratchDir, o.tiling);
  r.secondsSplit = secondsSince(t0);
  r.cpuSplit = cpuSeconds() - c0;
  const Tiling& t = r.split.tiling;
  {
    std::ostringstream s;
    s << "split: " << r.split.points << " points into " << t.nx << " x " << t.ny << " tiles of "
      << t.size << " m (margin " << t.margin << " m, origin " << std::fixed << t.originX << ", "
      << t.originY << "), " << r.split.passes << " read(s) of the input";
    log(s.str());
  }
  const TiledPlan plan = planTiles(r.split, o, log);
  r.cellSize = plan.cellSize;
  r.bandWidth = plan.bandWidth;
  r.weldTolerance = plan.weldTolerance;
  r.latticeAligned = plan.latticeAligned;

  // Each tile's result goes to disk (its seam part included): the seam pass reads them back
  // window by window, so no band of the scene stays in memory.
  TileTotals totals;
  std::vector<std::string> runFiles(t.count());
  t0 = Clock::now();
  c0 = cpuSeconds();
  for (int k = 0; k < t.count(); ++k)
  {
    const int i = k % t.nx, j = k / t.nx;
    const std::int64_t n = r.split.pointsInTile[k];
    r.largestTilePoints = std::max(r.largestTilePoints, n);
    const TileRun run = runTile(plan, k, o);
    r.secondsPoisson += run.secondsPoisson;
    r.secondsFeatures += run.secondsFeatures;
    r.secondsDecimate += run.secondsDecimate;
    if (run.status == TileRun::SkippedFewPoints)
    {
      if (n > 0 && totals.tilesSkipped < 10)
        log("tile (" + std::to_string(i) + "," + std::to_string(j) + "): skipped, " +
          std::to_string(n) + " points (fewer than " + std::to_string(o.minTilePoints) +
          " with the margin)");
      ++totals.tilesSkipped;
      continue;
    }
    if (run.status == TileRun::SkippedNoFaces)
    {
      log("tile (" + std::to_string(i) + "," + std::to_string(j) + "): no faces inside the core");
      ++totals.tilesSkipped;
      continue;
    }
    totals.croppedFaces += run.croppedFaces;
    totals.tileFaces += run.tileFaces;
    totals.interiorFaces += run.interiorFaces;
    ++totals.tilesRun;
    runFiles[k] = o.scratchDir + "/tile_" + std::to_string(i) + "_" + std::to_string(j) + ".run";
    writeTileRun(runFiles[k], run);
    log(describeTileRun(plan, k, run));
  }
  r.secondsTiles = secondsSince(t0);
  r.cpuTiles = cpuSeconds() - c0;
  r.peakTilesMiB = peakResidentMiB();
  if (totals.tilesSkipped >= 10)
    log(std::to_string(totals.tilesSkipped) + " tiles skipped in all (empty or too few points)");
  if (o.afterTiles)
    o.afterTiles();
  c0 = cpuSeconds();
  finishTiledPipeline(plan, runFiles, totals, o, r);
  r.cpuSeams = cpuSeconds() - c0;
  return r;
}
} // namespace tiles
} // namespace um
