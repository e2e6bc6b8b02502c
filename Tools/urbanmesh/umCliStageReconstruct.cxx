// The reconstruct stage: vtkPoissonSurface's options, configuration and run.
#include "umCliStages.h"

#include "umCliIO.h"
#include "umCliStageRun.h"

#include "vtkNew.h"
#include "vtkPoissonSurface.h"
#include "vtkPolyData.h"

namespace umCli
{
namespace
{
// Indexed by vtkPoissonSurface::NormalOrientationType (UP, VIEWPOINT, PROPAGATE, AUTO).
const std::vector<std::string> orientations = { "up", "viewpoint", "propagate", "auto" };

std::string vec3(const double v[3])
{
  return fmt(v[0]) + "," + fmt(v[1]) + "," + fmt(v[2]);
}
} // namespace

void addReconstructOptions(Options& o)
{
  vtkNew<vtkPoissonSurface> d;
  o.add("depth", "N", std::to_string(d->GetDepth()), "maximum octree depth (1-12)")
    .add("samples-per-node", "X", fmt(d->GetSamplesPerNode()),
      "minimum samples per octree node (larger smooths noise)")
    .add("point-weight", "X", fmt(d->GetPointWeight()),
      "screening weight (Kazhdan-Hoppe alpha; 0: unscreened)")
    .add("scale", "X", fmt(d->GetScale()),
      "ratio of the reconstruction cube to the bounding cube of the input (1-10)")
    .add("trim", "D", fmt(d->GetTrimDistance()),
      "remove faces farther than D from every sample (input units); 0 keeps all")
    .add("orientation", "auto|up|viewpoint|propagate", orientations[d->GetNormalOrientation()],
      "orientation rule of estimated or repaired normals (auto: viewpoint when --viewpoint is "
      "given, up for airborne or closed clouds, else propagation)")
    .add("viewpoint", "X,Y,Z", vec3(d->GetViewpoint()),
      "scanner position (input coordinates) for --orientation viewpoint, and for auto when given")
    .add("neighbours", "N", std::to_string(d->GetNormalNeighbours()),
      "neighbours for PCA normals (3-256)")
    .flag("ignore-normals", "estimate normals even when the input has them")
    .flag("no-repair-normals", "keep the input normals' orientation as given");
}

void configureReconstruct(vtkPoissonSurface* f, const Options& o)
{
  f->SetDepth(o.integer("depth", 1, 12));
  f->SetSamplesPerNode(o.number("samples-per-node", 0.0, 1000.0));
  f->SetPointWeight(o.number("point-weight", 0.0, 1000.0));
  f->SetScale(o.number("scale", 1.0, 10.0));
  f->SetTrimDistance(o.number("trim", 0.0, 1e300));
  f->SetNormalOrientation(o.choice("orientation", orientations));
  const std::vector<double> vp = o.numbers("viewpoint", -1e300, 1e300);
  if (vp.size() != 3)
  {
    throw UsageError("option --viewpoint needs three numbers X,Y,Z");
  }
  f->SetViewpoint(vp[0], vp[1], vp[2]);
  f->SetUseViewpoint(o.isSet("viewpoint"));
  f->SetNormalNeighbours(o.integer("neighbours", 3, 256));
  f->SetUseInputNormals(!o.isSet("ignore-normals"));
  f->SetRepairNormals(!o.isSet("no-repair-normals"));
  f->SetNumberOfThreads(threads(o));
}

vtkSmartPointer<vtkPolyData> runReconstruct(
  vtkPolyData* cloud, const Options& o, StageRecord& record)
{
  vtkNew<vtkPoissonSurface> f;
  configureReconstruct(f, o);
  f->SetInputData(cloud);
  StageMeter meter("reconstruct");
  auto out = runStage(f, "reconstruct");
  const long long faces = countTriangles(out);
  if (faces == 0)
  {
    throw RunError(
      "reconstruct: the reconstruction has no faces (too few points, or --trim too small?)");
  }
  record = meter.stop(thousands(faces) + " faces");
  return out;
}
} // namespace umCli
