add_library(um_features STATIC
  umStructureTensorFeatures.cxx umStructureTensorFeatures.h
  umFeatureLines.cxx umFeatureLines.h umFeatureLinesInternal.h
  umFeatureLinesCrease.cxx umFeatureLinesThinning.cxx umFeatureLinesGraph.cxx
  umFeatureLinesCleanup.cxx umFeatureLinesChains.cxx)
target_include_directories(um_features PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(um_features PUBLIC um_common)

um_add_gtest(um_features_tests
  SOURCES Testing/TestStructureTensorFeatures.cxx
  LIBS um_features um_synthetic)

um_add_gtest(um_feature_lines_tests
  SOURCES Testing/TestFeatureLines.cxx
  LIBS um_features um_synthetic)
if(TARGET um_feature_lines_tests)
  target_include_directories(um_feature_lines_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/Testing)
endif()

# Benchmark (not a test): time, peak RSS and class counts on the shared seed-scale data.
add_executable(um_features_bench Bench/umFeaturesBench.cxx)
target_include_directories(um_features_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/Testing)
target_link_libraries(um_features_bench PRIVATE um_features um_test_ply)
target_compile_definitions(um_features_bench PRIVATE
  UM_SHARED_DIR="${URBANMESH_SHARED_DIR}")
