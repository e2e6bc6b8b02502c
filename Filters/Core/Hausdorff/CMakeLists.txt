# um_hausdorff: exact mesh-to-mesh (Hausdorff) distances through a triangle BVH.
add_library(um_hausdorff STATIC
  umTriangleBVHBuild.cxx umTriangleBVHSplit.cxx umTriangleBVHQuery.cxx umTriangleBVHInternal.h
  umHausdorff.cxx)
target_include_directories(um_hausdorff PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(um_hausdorff PUBLIC um_common)

um_add_gtest(um_hausdorff_tests
  SOURCES Testing/TestPointTriangle.cxx Testing/TestTriangleBVH.cxx Testing/TestHausdorff.cxx
  LIBS um_hausdorff)

# Benchmark (not a test): ahn3_02533 Poisson d11 vs d10 from the shared data.
add_executable(um_hausdorff_bench Bench/umHausdorffBench.cxx)
target_link_libraries(um_hausdorff_bench PRIVATE um_hausdorff um_test_ply)
target_compile_definitions(um_hausdorff_bench PRIVATE
  UM_SHARED_DIR="${URBANMESH_SHARED_DIR}")
