um_add_gtest(um_common_tests SOURCES Testing/TestParallel.cxx Testing/TestKdTree.cxx LIBS um_common)
