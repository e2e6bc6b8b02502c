# Benchmarks: executables and scripts, not tests (see README.md here).
# The CGAL peer of bench_decimate.py; built only when CGAL (libcgal-dev, header-only) is found.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(cgal_decimate cgal_decimate.cpp)
  target_link_libraries(cgal_decimate PRIVATE CGAL::CGAL)
  if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
    target_compile_definitions(cgal_decimate PRIVATE NDEBUG)
  endif()
  message(STATUS "UrbanMesh benchmarks: cgal_decimate (CGAL ${CGAL_VERSION})")
else()
  message(STATUS "UrbanMesh benchmarks: CGAL not found, cgal_decimate not built")
endif()
