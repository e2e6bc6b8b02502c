# um_las: LAS 1.0-1.4 reader and writer (streaming, VTK-free). LAZ is recognised and refused.
add_library(um_las STATIC umLasReader.cxx umLasWriter.cxx)
target_include_directories(um_las PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(um_las PUBLIC um_common)

um_add_gtest(um_las_tests
  SOURCES Testing/TestLasRoundTrip.cxx Testing/TestLasBadInput.cxx
  LIBS um_las)

# Benchmark (not a test): read throughput of a LAS file, see Documentation/LASReader.md.
add_executable(um_las_bench Bench/umLasBench.cxx)
target_link_libraries(um_las_bench PRIVATE um_las)
