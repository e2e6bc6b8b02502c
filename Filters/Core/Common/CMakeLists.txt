add_library(um_synthetic STATIC umSyntheticBuilding.cxx)
target_link_libraries(um_synthetic PUBLIC um_common)

# The PLY reader of the benchmarks and test helpers (not used by the filters or the CLI).
add_library(um_test_ply STATIC Testing/umTestPly.cxx)
target_include_directories(um_test_ply PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Testing)
target_link_libraries(um_test_ply PUBLIC um_common)

um_add_gtest(um_common_tests
  SOURCES Testing/TestParallel.cxx Testing/TestKdTree.cxx Testing/TestRadixSort.cxx Testing/TestScratchVector.cxx
    Testing/TestSyntheticBuilding.cxx Testing/TestTestPly.cxx Testing/TestProcessStats.cxx
  LIBS um_synthetic um_test_ply)
