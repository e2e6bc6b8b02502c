set(classes
  vtkFeaturePreservingDecimate
  vtkFeaturePreservingLODChain
  vtkHausdorffCompare
  vtkPoissonSurface
  vtkStructureTensorFeatures
  vtkUrbanMeshLASReader
  vtkUrbanMeshTiledPipeline)
# The glb writer needs the core's um_web (nlohmann-json3-dev; Draco optional).
set(_web_libs)
if(TARGET um_web)
  list(APPEND classes vtkUrbanMeshGLTFWriter)
  set(_web_libs "$<BUILD_INTERFACE:um_web>")
else()
  message(WARNING "UrbanMesh: no um_web (nlohmann-json3-dev missing): vtkUrbanMeshGLTFWriter is not built")
endif()

vtk_module_add_module(UrbanMesh::Filters
  CLASSES ${classes}
  SOURCES vtkUrbanMeshConvert.cxx
  PRIVATE_HEADERS vtkUrbanMeshConvert.h)
# The VTK-free core is static and private: BUILD_INTERFACE keeps it out of the install export.
vtk_module_link(UrbanMesh::Filters PRIVATE "$<BUILD_INTERFACE:UrbanMeshCore>" "$<BUILD_INTERFACE:um_las>"
  ${_web_libs}
  "$<BUILD_INTERFACE:um_tiled_pipeline>")
