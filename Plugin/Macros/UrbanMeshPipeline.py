"""ParaView macro: the whole UrbanMesh pipeline on the selected source.

Add it with Macros > Import new macro... (or copy it to ~/.config/ParaView/Macros/), select a
point cloud (or a mesh) in the Pipeline Browser and run it: it adds Poisson Surface (point
clouds only), Structure Tensor Features, Feature Preserving Decimate (10% of the faces) and
Hausdorff Compare, shows the decimated mesh coloured by feature class and prints the distances.
The UrbanMesh plugin must be loaded (Tools > Manage Plugins, or PV_PLUGIN_PATH).
"""
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from paraview import simple as _simple


def build_pipeline(source=None, depth=8, target_reduction=0.9, render=True):
    """Adds the UrbanMesh filters below `source` (default: the active source); returns them."""
    # The plugin may have been loaded after this module was imported (Plugin Manager, or
    # LoadPlugin into another namespace): refresh the filter functions of this module.
    _simple._add_functions(globals())
    for name in ("PoissonSurface", "StructureTensorFeatures", "FeaturePreservingDecimate",
                 "HausdorffCompare"):
        if name not in globals():
            raise RuntimeError("UrbanMesh pipeline: load the UrbanMesh plugin first (%s missing)" % name)
    source = source or GetActiveSource()
    if source is None:
        raise RuntimeError("UrbanMesh pipeline: select a point cloud or a mesh first")
    source.UpdatePipeline()
    has_faces = source.GetDataInformation().DataInformation.GetPolygonCount() > 0
    stages = {}
    mesh = source
    if not has_faces:
        mesh = PoissonSurface(registrationName="Poisson Surface", Input=source, Depth=depth)
        stages["surface"] = mesh
    stages["features"] = StructureTensorFeatures(registrationName="Features", Input=mesh)
    stages["decimated"] = FeaturePreservingDecimate(
        registrationName="Decimated", Input=stages["features"], TargetReduction=target_reduction)
    stages["compare"] = HausdorffCompare(
        registrationName="Compare", Reference=mesh, Compared=stages["decimated"])
    stages["compare"].UpdatePipeline()
    table = sm.Fetch(stages["compare"], idx=2)
    col = lambda name: table.GetColumnByName(name).GetValue(0)
    print("UrbanMesh: %d -> %d faces (ratio %.3f), mean %.4g, RMS %.4g, Hausdorff %.4g" % (
        col("ReferenceFaces"), col("ComparedFaces"), col("CompressionRatio"),
        col("ReferenceToCompared_Mean"), col("ReferenceToCompared_RMS"), col("Hausdorff")))
    if render:
        view = GetActiveViewOrCreate("RenderView")
        display = Show(stages["decimated"], view)
        ColorBy(display, ("POINTS", "FeatureClass"))
        display.SetRepresentationType("Surface With Edges")
        Hide(source, view)
        view.ResetCamera()
        Render(view)
    return stages


if __name__ == "__main__":
    build_pipeline()
