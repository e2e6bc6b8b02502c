# UrbanMesh core: the algorithms in plain C++17 + Eigen, free of VTK, each a static library with
# its own GoogleTest suite. Buildable alone (cmake -S Filters/Core) or from the top level.
cmake_minimum_required(VERSION 3.16)
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  project(UrbanMeshCore C CXX)
  enable_testing()
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
  endif()
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
option(URBANMESH_CORE_TESTS "Build the GoogleTest suites of the core" ON)
if(URBANMESH_CORE_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_library(um_common INTERFACE)
target_include_directories(um_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/Common)
target_link_libraries(um_common INTERFACE Eigen3::Eigen Threads::Threads)

# um_add_gtest(<name> SOURCES ... LIBS ...): one GoogleTest executable, its tests listed in ctest.
function(um_add_gtest name)
  if(NOT URBANMESH_CORE_TESTS)
    return()
  endif()
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS core ENVIRONMENT "URBANMESH_SHARED=${URBANMESH_SHARED_DIR}")
endfunction()

if(NOT URBANMESH_SHARED_DIR)
  get_filename_component(URBANMESH_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../../../shared" ABSOLUTE)
endif()

add_subdirectory(Common)
foreach(component Hausdorff Measures Decimate Features Poisson LAS Web Tiles)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()

# One target that brings every core library.
add_library(UrbanMeshCore INTERFACE)
foreach(lib um_hausdorff um_measures um_decimate um_features um_poisson)
  if(TARGET ${lib})
    target_link_libraries(UrbanMeshCore INTERFACE ${lib})
  endif()
endforeach()
target_link_libraries(UrbanMeshCore INTERFACE um_common)
