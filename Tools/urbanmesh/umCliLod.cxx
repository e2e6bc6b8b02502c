// `urbanmesh lod`: levels of detail from one decimation run (vtkFeaturePreservingLODChain), one
// file a level, with each level's faces and distances to the input.
#include "umCliCommands.h"

#include "umCliDiagnostics.h"
#include "umCliFormats.h"
#include "umCliIO.h"
#include "umCliOptions.h"
#include "umCliProgress.h"
#include "umCliStageRun.h"
#include "umCliStages.h"

#include "vtkDataArray.h"
#include "vtkFeaturePreservingLODChain.h"
#include "vtkFieldData.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPolyData.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <set>

namespace umCli
{
namespace
{
double fieldValue(vtkPolyData* level, const char* name)
{
  vtkDataArray* a = level->GetFieldData()->GetArray(name);
  return a && a->GetNumberOfTuples() > 0 ? a->GetTuple1(0) : std::nan("");
}

// A distance for the table; "-" when it was not measured (--no-errors).
std::string distance(double d)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", d);
  return std::isnan(d) ? "-" : buf;
}

// "%g" of a keep fraction, for file names and the table.
std::string shortNumber(double x)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}
} // namespace

int commandLod(int argc, char** argv, int first)
{
  Options o("lod", "urbanmesh lod IN OUT_PREFIX [--levels F,F,...] [options]",
    "Levels of detail from ONE feature-preserving decimation run (vtkFeaturePreservingLODChain):\n"
    "each level is the state of the same collapse sequence when it reaches its share of the\n"
    "faces, so a coarser level always simplifies the finer ones and the chain costs about one\n"
    "decimation to the smallest level. Writes OUT_PREFIX_keepF.EXT per level (EXT: OUT_PREFIX's\n"
    "own extension when it is a mesh format, else --format) and prints each level's faces and\n"
    "its distances to the input (input vertices to the level: mean, RMS, max; Hausdorff: both\n"
    "ways). The decimation options are those of `urbanmesh decimate`.");
  o.add("levels", "F,F,...", "0.1,0.03,0.01",
     "fractions of the faces to KEEP, each in (0,1], any order (files and table follow it)")
    .add("format", "EXT", "ply",
      "output format when OUT_PREFIX has no mesh extension (" +
        extensionList(Listed::WritableMesh) + ")")
    .flag("no-errors", "skip the distances to the input (faster)");
  addDecimateOptions(o, false);
  o.addCommon(true);
  if (handleCommon(o, argc, argv, first))
  {
    return 0;
  }
  checkOptions(o, false, false, true, false);
  if (o.positional().size() != 2)
  {
    throw UsageError("urbanmesh lod needs two arguments: IN OUT_PREFIX (got " +
      std::to_string(o.positional().size()) + "; see urbanmesh lod --help)");
  }
  const std::vector<double> levels = o.numbers("levels", 1e-6, 1.0);
  if (levels.empty())
  {
    throw UsageError("--levels: give at least one fraction");
  }
  // The output names, all checked before any work.
  std::string prefix = o.positional()[1];
  std::string ext = extensionOf(prefix);
  const Format* format = findFormat(ext);
  if (format && format->write && format->writesFaces)
  {
    prefix = prefix.substr(0, prefix.size() - ext.size());
  }
  else
  {
    ext = o.str("format");
    if (!ext.empty() && ext[0] != '.')
    {
      ext = "." + ext;
    }
    format = findFormat(ext);
    if (!format || !format->write || !format->writesFaces)
    {
      throw UsageError("--format " + o.str("format") + ": not a mesh format this tool writes (" +
        extensionList(Listed::WritableMesh) + ")");
    }
  }
  std::vector<std::string> outputs;
  std::set<std::string> seen;
  for (const double f : levels)
  {
    const std::string path = prefix + "_keep" + shortNumber(f) + ext;
    if (!seen.insert(path).second)
    {
      throw UsageError("--levels: " + shortNumber(f) + " is given twice");
    }
    checkOutputPath(path);
    outputs.push_back(path);
  }

  StageRecord records[3];
  vtkSmartPointer<vtkPolyData> mesh;
  {
    StageMeter meter("read");
    mesh = readPolyData(o.positional()[0]);
    records[0] = meter.stop(thousands(mesh->GetNumberOfPoints()) + " points, " +
      thousands(countTriangles(mesh)) + " faces");
  }
  const long long before = countTriangles(mesh);
  vtkNew<vtkFeaturePreservingLODChain> chain;
  std::string note;
  prepareDecimate(chain, mesh, o, note);
  if (!note.empty())
  {
    std::cout << note << "\n";
  }
  chain->SetNumberOfLevels(static_cast<int>(levels.size()));
  for (std::size_t i = 0; i < levels.size(); ++i)
  {
    chain->SetLevel(static_cast<int>(i), levels[i]);
  }
  chain->SetComputeErrors(!o.isSet("no-errors"));
  {
    StageMeter meter("lod");
    updateStage(chain, "lod");
    records[1] = meter.stop(std::to_string(levels.size()) + " levels");
  }
  vtkMultiBlockDataSet* blocks = chain->GetOutput();
  if (!blocks || blocks->GetNumberOfBlocks() != levels.size())
  {
    throw RunError("lod: no output");
  }
  {
    StageMeter meter("write");
    for (std::size_t i = 0; i < levels.size(); ++i)
    {
      writePolyData(vtkPolyData::SafeDownCast(blocks->GetBlock(static_cast<unsigned int>(i))),
        outputs[i], o.isSet("ascii"));
    }
    records[2] = meter.stop(std::to_string(levels.size()) + " files");
  }
  double b[6];
  mesh->GetBounds(b);
  const double diagonal = std::sqrt(
    (b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) + (b[5] - b[4]) * (b[5] - b[4]));
  std::printf("%-8s %12s %12s %12s %12s %12s  %s\n", "keep", "faces", "mean", "RMS", "max",
    "Hausdorff", "file");
  for (std::size_t i = 0; i < levels.size(); ++i)
  {
    vtkPolyData* level = vtkPolyData::SafeDownCast(blocks->GetBlock(static_cast<unsigned int>(i)));
    std::printf("%-8s %12s %12s %12s %12s %12s  %s\n", shortNumber(levels[i]).c_str(),
      thousands(countTriangles(level)).c_str(),
      distance(fieldValue(level, "InputToLevelMean")).c_str(),
      distance(fieldValue(level, "InputToLevelRMS")).c_str(),
      distance(fieldValue(level, "InputToLevelMax")).c_str(),
      distance(fieldValue(level, "Hausdorff")).c_str(), outputs[i].c_str());
    if (fieldValue(level, "TargetNotReached") == 1)
    {
      addWarning("level " + shortNumber(levels[i]) + ": face target not reached (" +
        thousands(countTriangles(level)) + " faces)");
    }
  }
  std::printf("distances in input units (input vertices to the level; Hausdorff: both ways); "
              "bounding-box diagonal %.6g; %s faces in the input\n",
    diagonal, thousands(before).c_str());
  printStageTable(records, 3);
  return 0;
}
} // namespace umCli
