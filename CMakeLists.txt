# UrbanMesh: feature-preserving decimation of urban meshes, as a VTK module and ParaView plugin.
#
# Two flavours (see ../shared/PLATFORM.md for why):
#   ParaView : against ParaView 5.11's SDK and its bundled VTK; builds the VTK module, its Python
#              wrapping, the plugin UrbanMesh.so, the urbanmesh tool and all tests.
#   VTK      : against Debian's stock VTK 9.1 (libvtk9-dev), with PCL as a reference where found.
# URBANMESH_FLAVOR=Auto (default) picks ParaView when its SDK is found, stock VTK otherwise.
cmake_minimum_required(VERSION 3.16)
project(UrbanMesh VERSION 0.1.0 LANGUAGES C CXX)

set(URBANMESH_FLAVOR "Auto" CACHE STRING "Auto, ParaView or VTK")
set_property(CACHE URBANMESH_FLAVOR PROPERTY STRINGS Auto ParaView VTK)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # Release on purpose: VTK's test driver enables FP exceptions that Mesa trips in Debug builds.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(BUILD_SHARED_LIBS ON)
include(GNUInstallDirs)
include(CTest)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

get_filename_component(_default_shared "${CMAKE_SOURCE_DIR}/../shared" ABSOLUTE)
set(URBANMESH_SHARED_DIR "${_default_shared}" CACHE PATH "The project's shared/ folder (data, seed)")

# VTK modules every flavour needs; test-only ones are optional so a missing one skips its tests.
set(URBANMESH_VTK_COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMisc FiltersCore FiltersGeneral
  FiltersModeling FiltersSources FiltersPoints IOCore IOPLY IOXML IOGeometry IOLegacy ParallelCore)
set(URBANMESH_VTK_OPTIONAL_COMPONENTS
  TestingCore TestingRendering RenderingCore RenderingOpenGL2 InteractionStyle
  RenderingFreeType WrappingPythonCore Python)

# Debian's Python, not a pyenv shim on PATH: it is the one vtkmodules and paraview live in.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter")
endif()
find_package(Python3 COMPONENTS Interpreter Development)

set(URBANMESH_HAVE_PARAVIEW OFF)
if(NOT URBANMESH_FLAVOR STREQUAL "VTK")
  # ParaView's VTK links MPI::MPI_C and Python3::Module in its targets' interfaces: find them
  # first, then only the ParaView component the plugin needs (asking for more makes every third
  # party library of ParaView required: HDF5, GDAL, double-conversion...).
  find_package(MPI QUIET COMPONENTS C)
  find_package(ParaView 5.11 QUIET COMPONENTS VTKExtensionsCore)
  if(ParaView_FOUND)
    set(URBANMESH_HAVE_PARAVIEW ON)
  elseif(URBANMESH_FLAVOR STREQUAL "ParaView")
    message(FATAL_ERROR "URBANMESH_FLAVOR=ParaView but ParaView's SDK was not found: "
      "install paraview-dev python3-paraview and the Qt5 dev packages (see README).")
  endif()
endif()

if(URBANMESH_HAVE_PARAVIEW)
  set(URBANMESH_FLAVOR_USED "ParaView")
  # ParaView's bundled VTK, used as a VTK SDK for the module, its wrapping and its tests.
  find_package(VTK REQUIRED COMPONENTS ${URBANMESH_VTK_COMPONENTS}
    OPTIONAL_COMPONENTS ${URBANMESH_VTK_OPTIONAL_COMPONENTS}
    PATHS "${ParaView_DIR}/vtk" NO_DEFAULT_PATH)
else()
  set(URBANMESH_FLAVOR_USED "VTK")
  # Debian's VTK 9.1 exports VTK::GUISupportQt, whose interface names Qt5::OpenGL: find it first
  # (PCL's config asks VTK for it too).
  find_package(Qt5 QUIET COMPONENTS Core Gui Widgets OpenGL)
  find_package(VTK 9.1 REQUIRED COMPONENTS ${URBANMESH_VTK_COMPONENTS}
    OPTIONAL_COMPONENTS ${URBANMESH_VTK_OPTIONAL_COMPONENTS})
endif()
message(STATUS "UrbanMesh flavour: ${URBANMESH_FLAVOR_USED} (VTK ${VTK_VERSION})")

# The robustness suite (Testing/Fuzz) runs in a separate build with our own code instrumented by
# ASan and UBSan; VTK, ParaView and the system libraries are used as installed, uninstrumented.
option(URBANMESH_SANITIZE "Instrument UrbanMesh's code with -fsanitize=address,undefined" OFF)
if(URBANMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer -D_GLIBCXX_ASSERTIONS)
  add_link_options(-fsanitize=address,undefined)
endif()
set(URBANMESH_FUZZ_SCALE "1" CACHE STRING
  "Multiplies the case budget of the fuzz tests (Testing/Fuzz); 1 is the CI budget")

# The VTK-free algorithms and their GoogleTest suites.
set(URBANMESH_CORE_TESTS ${BUILD_TESTING})
add_subdirectory(Filters/Core)

# Known before vtk_module_build, which adds the module's tests: Filters/Testing adds its Python
# tests only when URBANMESH_HAVE_PYTHON is on (set below it was too late, they never ran).
if(TARGET VTK::WrappingPythonCore AND TARGET Python3::Module)
  set(URBANMESH_HAVE_PYTHON ON)
  set(URBANMESH_PYTHON_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
endif()
# The VTK module UrbanMesh::Filters.
vtk_module_scan(
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
  REQUEST_MODULES UrbanMesh::Filters
  PROVIDES_MODULES urbanmesh_modules
  ENABLE_TESTS "${BUILD_TESTING}")
vtk_module_build(
  MODULES ${urbanmesh_modules}
  INSTALL_EXPORT UrbanMesh
  ARCHIVE_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/urbanmesh"
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/urbanmesh"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  TEST_DIRECTORY_NAME "Testing"
  TEST_INPUT_DATA_DIRECTORY "${URBANMESH_SHARED_DIR}")

# Python wrapping: `from urbanmesh import vtkFeaturePreservingDecimate` with the build's
# python folder on PYTHONPATH (pvpython for ParaView, /usr/bin/python3 for stock VTK).
set(URBANMESH_HAVE_PYTHON OFF)
if(TARGET VTK::WrappingPythonCore)
  if(TARGET Python3::Module)
    set(URBANMESH_HAVE_PYTHON ON)
    set(URBANMESH_PYTHON_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
    vtk_module_wrap_python(
      MODULES ${urbanmesh_modules}
      TARGET UrbanMesh::Python
      PYTHON_PACKAGE urbanmesh
      MODULE_DESTINATION "${URBANMESH_PYTHON_DIR}"
      LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
      INSTALL_EXPORT UrbanMeshPython
      CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/urbanmesh"
      BUILD_STATIC OFF)
    file(WRITE "${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR}/urbanmesh/__init__.py"
      "\"\"\"UrbanMesh VTK filters (Python wrapping of UrbanMesh::Filters).\"\"\"\n"
      "from .UrbanMeshFilters import *  # noqa: F401,F403\n")
    install(FILES "${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR}/urbanmesh/__init__.py"
      DESTINATION "${URBANMESH_PYTHON_DIR}/urbanmesh")
  endif()
endif()

if(URBANMESH_HAVE_PARAVIEW)
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS urbanmesh_plugins
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON)
  paraview_plugin_build(
    PLUGINS ${urbanmesh_plugins}
    LIBRARY_SUBDIRECTORY "paraview-5.11/plugins"
    AUTOLOAD UrbanMesh
    ADD_INSTALL_RPATHS ON)
  set(URBANMESH_PLUGIN_DIR "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-5.11/plugins")
endif()

add_subdirectory(Tools/urbanmesh)
if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()
add_subdirectory(Examples)
