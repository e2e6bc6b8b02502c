# um_measures: feature-aware comparison measures (crease recall, feature-vertex error, normal
# deviation) on top of the Hausdorff core's BVH.
add_library(um_measures STATIC umMeshTopology.cxx umCreaseAngle.cxx umFeatureMeasures.cxx)
target_include_directories(um_measures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(um_measures PUBLIC um_hausdorff)

um_add_gtest(um_measures_tests
  SOURCES Testing/TestMeshTopology.cxx Testing/TestCreaseAngle.cxx Testing/TestFeatureMeasures.cxx
  LIBS um_measures)
