# Benchmarks: executables and scripts, not tests (see README.md here).
# The CGAL peer of bench_decimate.py; built only when CGAL (libcgal-dev, header-only) is found.
# The Garland-Heckbert policies need Eigen (libeigen3-dev).
find_package(CGAL QUIET)
find_package(Eigen3 3.3 QUIET NO_MODULE)
if(CGAL_FOUND AND TARGET Eigen3::Eigen)
  add_executable(cgal_decimate cgal_decimate.cpp)
  target_link_libraries(cgal_decimate PRIVATE CGAL::CGAL Eigen3::Eigen um_common)
  if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
    target_compile_definitions(cgal_decimate PRIVATE NDEBUG)
  endif()
  message(STATUS "UrbanMesh benchmarks: cgal_decimate (CGAL ${CGAL_VERSION})")
else()
  message(STATUS "UrbanMesh benchmarks: CGAL or Eigen3 not found, cgal_decimate not built")
endif()
