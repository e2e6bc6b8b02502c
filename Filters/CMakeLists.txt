set(classes
  vtkFeaturePreservingDecimate
  vtkHausdorffCompare
  vtkPoissonSurface
  vtkStructureTensorFeatures
  vtkUrbanMeshLASReader
  vtkUrbanMeshTiledPipeline)

vtk_module_add_module(UrbanMesh::Filters
  CLASSES ${classes}
  SOURCES vtkUrbanMeshConvert.cxx
  PRIVATE_HEADERS vtkUrbanMeshConvert.h)
# The VTK-free core is static and private: BUILD_INTERFACE keeps it out of the install export.
vtk_module_link(UrbanMesh::Filters PRIVATE "$<BUILD_INTERFACE:UrbanMeshCore>" "$<BUILD_INTERFACE:um_las>"
  "$<BUILD_INTERFACE:um_tiled_pipeline>")
