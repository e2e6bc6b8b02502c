# Screened Poisson surface reconstruction and normal estimation (VTK-free core).
add_library(um_poisson STATIC
  umNormalEstimation.cxx umNormalEstimation.h umNormalEstimationInternal.h
  umNormalNeighbours.cxx umNormalPCA.cxx umNormalVotes.cxx umNormalRules.cxx
  umNormalPatches.cxx umNormalPropagation.cxx
  umScreenedPoisson.cxx umScreenedPoisson.h
  umPoissonOctree.cxx umPoissonStencils.cxx umPoissonSolve.cxx umPoissonExtract.cxx
  umPoissonTrim.cxx
  umPoissonInternal.h umPoissonIndex.h)
target_include_directories(um_poisson PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(um_poisson PUBLIC um_common)

um_add_gtest(um_poisson_tests
  SOURCES Testing/TestNormalEstimation.cxx Testing/TestScreenedPoisson.cxx
  LIBS um_poisson)

add_executable(um_poisson_bench Bench/umPoissonBench.cxx)
target_link_libraries(um_poisson_bench PRIVATE um_poisson um_test_ply)
