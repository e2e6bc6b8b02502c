# Stock flavour only: PCL's pcl::Poisson is the reference for the core's screened Poisson.
# (libpcl_surface links VTK 9.1: never in the ParaView flavour.)
find_package(PCL 1.13 QUIET COMPONENTS common io surface)
if(NOT PCL_FOUND)
  message(STATUS "PCL not found: the comparison with pcl::Poisson is not built.")
  return()
endif()
add_executable(um_pcl_poisson_compare PoissonAgainstPcl.cxx)
target_include_directories(um_pcl_poisson_compare PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(um_pcl_poisson_compare PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(um_pcl_poisson_compare PRIVATE ${PCL_LIBRARIES} um_poisson um_hausdorff)
add_test(NAME UrbanMeshPCL-PoissonAgreesWithPcl
  COMMAND um_pcl_poisson_compare --check
    "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00717.ply" --depth 8)
set_tests_properties(UrbanMeshPCL-PoissonAgreesWithPcl PROPERTIES LABELS "UrbanMesh;pcl" TIMEOUT 600)

# Peer comparison of the feature detector with PCL's HarrisKeypoint3D (a benchmark, not a test).
find_package(PCL 1.13 QUIET COMPONENTS common io keypoints)
if(PCL_KEYPOINTS_FOUND OR TARGET pcl_keypoints)
  add_executable(um_pcl_harris_compare HarrisAgainstFeatures.cxx)
  target_include_directories(um_pcl_harris_compare PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(um_pcl_harris_compare PRIVATE ${PCL_DEFINITIONS})
  target_link_libraries(um_pcl_harris_compare PRIVATE ${PCL_LIBRARIES} um_features)
endif()
