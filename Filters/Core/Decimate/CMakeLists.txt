add_library(um_decimate STATIC
  umDecimate.cxx umDecimateSetup.cxx umDecimateBoundary.cxx umDecimateVirtual.cxx
  umDecimateInitialCosts.cxx umDecimateLegality.cxx umDecimateLines.cxx umDecimateLineApex.cxx
  umDecimateLindstromTurk.cxx umDecimateCollapse.cxx umDecimateCompact.cxx umDecimateHandleCut.cxx
  umDecimateChain.cxx umDecimateChain.h
  umDecimateTopology.cxx umDecimateTopology.h umDecimateFeatureEdges.cxx umDecimateFeatureEdges.h
  umDecimateFit.cxx umDecimateFit.h
  umDecimate.h umDecimator.h umDecimateRecords.h umDecimateQuadric.h umDecimateCost.h)
target_include_directories(um_decimate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# um_hausdorff (its triangle BVH) for the final fit; it depends on um_common only.
target_link_libraries(um_decimate PUBLIC um_common um_hausdorff)

um_add_gtest(um_decimate_tests SOURCES Testing/TestDecimate.cxx Testing/TestDecimateTopology.cxx
  Testing/TestDecimateLockedBorder.cxx
  Testing/TestDecimateHandleCut.cxx
  LIBS um_decimate)
um_add_gtest(um_decimate_lines_tests SOURCES Testing/TestDecimateLines.cxx
  Testing/TestDecimateLineApex.cxx LIBS um_decimate)
um_add_gtest(um_decimate_lt_tests SOURCES Testing/TestDecimateLindstromTurk.cxx LIBS um_decimate)
um_add_gtest(um_decimate_fit_tests SOURCES Testing/TestDecimateFit.cxx LIBS um_decimate)
um_add_gtest(um_decimate_chain_tests SOURCES Testing/TestDecimateChain.cxx
  LIBS um_decimate um_synthetic)
um_add_gtest(um_decimate_feature_edges_tests SOURCES Testing/TestDecimateFeatureEdges.cxx
  Testing/TestDecimateLinesRelease.cxx LIBS um_decimate)

# Benchmark (not a test): um_decimate_bench [mesh.ply] [fraction ...]
add_executable(um_decimate_bench Testing/DecimateBench.cxx)
target_link_libraries(um_decimate_bench PRIVATE um_decimate)
target_compile_definitions(um_decimate_bench PRIVATE
  URBANMESH_SHARED_DEFAULT="${URBANMESH_SHARED_DIR}")

# Benchmark (not a test): um_decimate_chain_bench [mesh.ply] [--levels F,F,...] [--repeat N]
# (Testing/Benchmarks/bench_lod_chain.sh runs it on the d11 and d10 meshes).
if(TARGET um_hausdorff)
  add_executable(um_decimate_chain_bench Testing/DecimateChainBench.cxx)
  target_link_libraries(um_decimate_chain_bench PRIVATE um_decimate um_hausdorff)
  target_compile_definitions(um_decimate_chain_bench PRIVATE
    URBANMESH_SHARED_DEFAULT="${URBANMESH_SHARED_DIR}")
endif()
# umtest::readPly (Testing/umDecimateTestUtil.h) is the shared bench/test PLY reader.
foreach(target um_decimate_tests um_decimate_lines_tests um_decimate_lt_tests um_decimate_fit_tests
    um_decimate_chain_tests
    um_decimate_feature_edges_tests
    um_decimate_bench um_decimate_chain_bench)
  if(TARGET ${target})
    target_link_libraries(${target} PRIVATE um_test_ply)
  endif()
endforeach()
