// The single-stage subcommands: reconstruct, features, decimate, compare, and the helpers
// convert and info.
#include "umCliCommands.h"

#include "umCliDiagnostics.h"
#include "umCliFormats.h"
#include "umCliIO.h"
#include "umCliOptions.h"
#include "umCliProgress.h"
#include "umCliStages.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include <cstdio>
#include <iostream>

namespace umCli
{
bool handleCommon(Options& options, int argc, char** argv, int first)
{
  // --help wins over any other problem on the line.
  for (int i = first; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h")
    {
      std::cout << options.help();
      return true;
    }
    if (a == "--")
    {
      break;
    }
  }
  options.parse(argc, argv, first);
  options.integer("threads", 0, 1024);
  Progress::instance().setQuiet(options.isSet("quiet"));
  return false;
}

void printStageTable(const StageRecord* records, int count)
{
  bool processPeak = false;
  std::printf("%-12s %9s %12s  %s\n", "stage", "time [s]", "peak [MiB]", "result");
  for (int i = 0; i < count; ++i)
  {
    const StageRecord& r = records[i];
    std::printf("%-12s %9.2f %11.0f%s  %s\n", r.name.c_str(), r.seconds, r.peakMiB,
      r.peakIsStage ? " " : "*", r.result.c_str());
    processPeak = processPeak || !r.peakIsStage;
  }
  if (processPeak)
  {
    std::printf("* peak of the process so far (getrusage): VmHWM could not be reset per stage\n");
  }
}

namespace
{
std::string outputOf(const Options& o)
{
  const std::string out = o.str("output");
  if (out.empty())
  {
    throw UsageError("urbanmesh " + o.command() + " needs an output file: -o OUT");
  }
  checkOutputPath(out);
  return out;
}

void needInputs(const Options& o, std::size_t n, const char* what)
{
  if (o.positional().size() != n)
  {
    throw UsageError("urbanmesh " + o.command() + " needs " + what + " (got " +
      std::to_string(o.positional().size()) + " arguments; see urbanmesh " + o.command() +
      " --help)");
  }
}

StageRecord timedRead(const std::string& path, vtkSmartPointer<vtkPolyData>& data)
{
  StageMeter meter("read");
  data = readPolyData(path);
  return meter.stop(thousands(data->GetNumberOfPoints()) + " points, " +
    thousands(countTriangles(data)) + " faces");
}

StageRecord timedWrite(vtkPolyData* data, const std::string& path, bool ascii)
{
  StageMeter meter("write");
  writePolyData(data, path, ascii);
  return meter.stop(path);
}
} // namespace

int commandReconstruct(int argc, char** argv, int first)
{
  Options o("reconstruct", "urbanmesh reconstruct IN -o OUT [options]",
    "Screened Poisson surface reconstruction of a point cloud (vtkPoissonSurface). Uses the\n"
    "input's normals when it has them (orientation repaired), estimates them otherwise.");
  o.add("output", "OUT", "", "output mesh (" + extensionList(Listed::WritableMesh) + ")", "o");
  addReconstructOptions(o);
  o.addCommon(true);
  if (handleCommon(o, argc, argv, first))
  {
    return 0;
  }
  checkOptions(o, true, false, false, false);
  needInputs(o, 1, "one input point cloud");
  const std::string out = outputOf(o);
  StageRecord records[3];
  vtkSmartPointer<vtkPolyData> cloud;
  records[0] = timedRead(o.positional()[0], cloud);
  if (hasSurface(cloud))
  {
    std::cout << "note: the input has faces; only its points are used\n";
  }
  auto mesh = runReconstruct(cloud, o, records[1]);
  records[2] = timedWrite(mesh, out, o.isSet("ascii"));
  printStageTable(records, 3);
  std::cout << "wrote " << out << "\n";
  return 0;
}

int commandFeatures(int argc, char** argv, int first)
{
  Options o("features", "urbanmesh features IN -o OUT [options]",
    "Marks corners, edges and boundaries (vtkStructureTensorFeatures): point arrays IsFeature,\n"
    "FeatureClass, FeatureResponse... Only " +
      extensionList(Listed::WritableAllArrays) + " keep them.");
  o.add("output", "OUT", "",
    "output (" + extensionList(Listed::WritableAllArrays) + " keep the feature arrays)", "o");
  addFeaturesOptions(o);
  o.addCommon(true);
  if (handleCommon(o, argc, argv, first))
  {
    return 0;
  }
  checkOptions(o, false, true, false, false);
  needInputs(o, 1, "one input (mesh or point cloud)");
  const std::string out = outputOf(o);
  StageRecord records[3];
  vtkSmartPointer<vtkPolyData> data;
  records[0] = timedRead(o.positional()[0], data);
  auto marked = runFeatures(data, o, records[1]);
  const std::string ext = extensionOf(out);
  if (!findFormat(ext)->writesAllArrays)
  {
    addWarning(ext + " keeps no IsFeature array; write " +
      extensionList(Listed::WritableAllArrays) + " to decimate with features");
  }
  records[2] = timedWrite(marked, out, o.isSet("ascii"));
  printStageTable(records, 3);
  std::cout << "wrote " << out << "\n";
  return 0;
}

int commandDecimate(int argc, char** argv, int first)
{
  Options o("decimate",
    "urbanmesh decimate IN -o OUT [--keep F | --reduction F | --faces N] [options]",
    "Feature-preserving edge-collapse decimation (vtkFeaturePreservingDecimate); by default\n"
    "Lindstrom-Turk cost (lazy) with feature lines: the creases between feature vertices (a\n"
    "non-zero --feature-array value, from `urbanmesh features`, written as .vtp); without that\n"
    "array, no lines. The thesis' mode: --cost gh --penalty additive.");
  o.add("output", "OUT", "", "output mesh (" + extensionList(Listed::WritableMesh) + ")", "o");
  addDecimateOptions(o);
  o.addCommon(true);
  if (handleCommon(o, argc, argv, first))
  {
    return 0;
  }
  checkOptions(o, false, false, true, false);
  needInputs(o, 1, "one input mesh");
  const std::string out = outputOf(o);
  StageRecord records[3];
  vtkSmartPointer<vtkPolyData> mesh;
  records[0] = timedRead(o.positional()[0], mesh);
  const long long before = countTriangles(mesh);
  std::string note;
  auto decimated = runDecimate(mesh, o, records[1], note);
  if (!note.empty())
  {
    std::cout << note << "\n";
  }
  records[2] = timedWrite(decimated, out, o.isSet("ascii"));
  printStageTable(records, 3);
  const long long after = countTriangles(decimated);
  std::cout << keptLine(before, after) << "\nwrote " << out << "\n";
  return 0;
}

int commandCompare(int argc, char** argv, int first)
{
  Options o("compare", "urbanmesh compare REF CMP [options] [-o OUT]",
    "Exact point-to-surface distances between a reference and a compared surface\n"
    "(vtkHausdorffCompare); prints mean, RMS and maximum, absolute and relative to the\n"
    "reference's bounding-box diagonal. -o writes the sampled surface with its Distance array.");
  o.add("output", "OUT", "", "optional: surface with point array Distance (.vtp keeps it)", "o");
  addCompareOptions(o);
  o.addCommon(true);
  if (handleCommon(o, argc, argv, first))
  {
    return 0;
  }
  checkOptions(o, false, false, false, true);
  needInputs(o, 2, "two inputs: REF CMP");
  const std::string out = o.str("output");
  if (!out.empty())
  {
    checkOutputPath(out);
  }
  StageRecord records[4];
  vtkSmartPointer<vtkPolyData> ref, cmp;
  records[0] = timedRead(o.positional()[0], ref);
  records[1] = timedRead(o.positional()[1], cmp);
  vtkSmartPointer<vtkPolyData> sampled;
  const CompareStats stats = runCompare(ref, cmp, o, records[2], &sampled);
  int n = 3;
  if (!out.empty())
  {
    records[n++] = timedWrite(sampled, out, o.isSet("ascii"));
  }
  std::cout << "reference: " << o.positional()[0] << "\ncompared:  " << o.positional()[1] << "\n"
            << formatCompare(stats) << "\n";
  printStageTable(records, n);
  if (!out.empty())
  {
    std::cout << "wrote " << out << "\n";
  }
  return 0;
}

int commandConvert(int argc, char** argv, int first)
{
  Options o("convert", "urbanmesh convert IN -o OUT",
    "Reads any supported input and writes it in the format of OUT's extension.");
  o.add("output", "OUT", "", "output (" + extensionList(Listed::Writable) + ")", "o");
  o.add("classes", "LIST", "", "LAS input: keep only these classes (6 buildings; 2,6)");
  o.add("bounds", "X0,X1,Y0,Y1,Z0,Z1", "",
    "LAS input: keep only the points in this box (file coordinates)");
  o.addCommon(true);
  if (handleCommon(o, argc, argv, first))
  {
    return 0;
  }
  needInputs(o, 1, "one input");
  setLasClasses(o, o.positional()[0]);
  const std::string out = outputOf(o);
  auto data = readPolyData(o.positional()[0]);
  writePolyData(data, out, o.isSet("ascii"));
  std::cout << "wrote " << out << ": " << thousands(data->GetNumberOfPoints()) << " points, "
            << thousands(countTriangles(data)) << " faces\n";
  return 0;
}

int commandInfo(int argc, char** argv, int first)
{
  Options o("info", "urbanmesh info IN...",
    "Prints the points, faces, bounds and point arrays of each input.");
  o.addCommon(false);
  if (handleCommon(o, argc, argv, first))
  {
    return 0;
  }
  if (o.positional().empty())
  {
    throw UsageError("urbanmesh info needs at least one input");
  }
  for (const std::string& path : o.positional())
  {
    auto data = readPolyData(path);
    double b[6];
    data->GetBounds(b);
    std::cout << path << "\n  points: " << data->GetNumberOfPoints()
              << "\n  faces: " << countTriangles(data)
              << "\n  polygons: " << data->GetNumberOfPolys() << "\n  bounds: [" << b[0] << ", "
              << b[1] << "] x [" << b[2] << ", " << b[3] << "] x [" << b[4] << ", " << b[5]
              << "]\n  normals: " << (data->GetPointData()->GetNormals() ? "yes" : "no")
              << "\n  point arrays:";
    for (int i = 0; i < data->GetPointData()->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* a = data->GetPointData()->GetArray(i);
      if (a)
      {
        std::cout << " " << (a->GetName() ? a->GetName() : "?") << "(" << a->GetNumberOfComponents()
                  << ")";
      }
    }
    std::cout << "\n";
  }
  return 0;
}
} // namespace umCli
