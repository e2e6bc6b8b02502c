# um_las: LAS 1.0-1.4 and LAZ (formats 0-3) reader and writer (streaming, VTK-free).
add_library(um_las STATIC umLasReader.cxx umLasWriter.cxx umLaz.cxx umLazItems.cxx umLaz14Decoder.cxx umLaz14Encoder.cxx)
target_include_directories(um_las PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(um_las PUBLIC um_common)

um_add_gtest(um_las_tests
  SOURCES Testing/TestLasRoundTrip.cxx Testing/TestLasBadInput.cxx Testing/TestLaz.cxx
  LIBS um_las)

# Benchmark (not a test): read throughput of a LAS file, see Documentation/LASReader.md.
add_executable(um_las_bench Bench/umLasBench.cxx)
target_link_libraries(um_las_bench PRIVATE um_las)

# Independent check: @loaders.gl/las (npm, installed by the test into the build folder) must read
# the LAS 1.2 files we write from a shared scan to our points and classes. Skips (77) offline.
if(URBANMESH_CORE_TESTS)
  add_executable(um_las_interop_files Testing/umLasInteropFiles.cxx)
  target_link_libraries(um_las_interop_files PRIVATE um_las)
  add_test(NAME um_las_loaders_gl
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/Testing/run_loaders_gl_check.sh
      $<TARGET_FILE:um_las_interop_files>
      ${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply
      ${CMAKE_BINARY_DIR}/npm-las
      ${CMAKE_CURRENT_BINARY_DIR}/loaders_gl)
  set_tests_properties(um_las_loaders_gl PROPERTIES
    LABELS "core;interop" SKIP_RETURN_CODE 77 TIMEOUT 600)

  # Independent check of LAZ: laz-perf (npm, WASM, decodes only; installed by the test into the
  # build folder) must decode every LAZ file we write, from the shared scans and a synthetic
  # cloud, to exactly the records of the same cloud written as LAS. Skips (77) offline.
  add_executable(um_laz_interop_files Testing/umLazInteropFiles.cxx)
  target_link_libraries(um_laz_interop_files PRIVATE um_las)
  add_test(NAME um_laz_perf
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/Testing/run_laz_perf_check.sh
      $<TARGET_FILE:um_laz_interop_files>
      ${CMAKE_BINARY_DIR}/npm-laz
      ${CMAKE_CURRENT_BINARY_DIR}/laz_perf
      ${URBANMESH_SHARED_DIR}/data/city3d)
  set_tests_properties(um_laz_perf PROPERTIES
    LABELS "core;interop" SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
