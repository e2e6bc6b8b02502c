# VTK C++ tests of the filters; data are made in code or read from the shared folder (-D).
vtk_add_test_cxx(UrbanMeshFiltersCxxTests tests
  NO_DATA NO_VALID NO_OUTPUT
  TestHausdorffCompare.cxx
  TestFeaturePreservingDecimate.cxx
  TestFeaturePreservingLODChain.cxx
  TestStructureTensorFeatures.cxx
  TestPoissonSurface.cxx
  TestLASReader.cxx
  TestDefaults.cxx)
vtk_test_cxx_executable(UrbanMeshFiltersCxxTests tests DISABLE_FLOATING_POINT_EXCEPTIONS)
target_link_libraries(UrbanMeshFiltersCxxTests PRIVATE um_synthetic um_las UrbanMeshCore
  um_tiled_pipeline)

# Regression image tests against baselines committed in Testing/Data/Baseline. They are added by
# hand (not vtk_add_test_cxx) so that a missing baseline fails instead of passing silently.
if(TARGET VTK::TestingRendering AND TARGET VTK::RenderingOpenGL2 AND TARGET VTK::InteractionStyle)
  add_executable(TestFilterImages TestFilterImages.cxx)
  target_link_libraries(TestFilterImages PRIVATE
    UrbanMesh::Filters um_synthetic VTK::TestingRendering VTK::RenderingOpenGL2
    VTK::InteractionStyle VTK::RenderingCore VTK::FiltersCore VTK::IOPLY)
  vtk_module_autoinit(TARGETS TestFilterImages MODULES VTK::RenderingOpenGL2 VTK::InteractionStyle)
  foreach(stage poisson features decimate compare pipeline)
    add_test(NAME UrbanMeshFilters-Image-${stage}
      COMMAND TestFilterImages ${stage}
        -D "${URBANMESH_SHARED_DIR}"
        -T "${CMAKE_BINARY_DIR}/Testing/Temporary"
        -V "${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/TestFilterImages-${stage}.png")
    set_tests_properties(UrbanMeshFilters-Image-${stage} PROPERTIES LABELS "UrbanMesh;rendering")
  endforeach()
endif()
