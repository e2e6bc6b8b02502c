add_library(um_synthetic STATIC umSyntheticBuilding.cxx)
target_link_libraries(um_synthetic PUBLIC um_common)

um_add_gtest(um_common_tests
  SOURCES Testing/TestParallel.cxx Testing/TestKdTree.cxx Testing/TestRadixSort.cxx Testing/TestScratchVector.cxx
    Testing/TestSyntheticBuilding.cxx
  LIBS um_synthetic)
