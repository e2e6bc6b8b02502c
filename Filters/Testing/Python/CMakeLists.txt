# Python tests of the wrapped module: pvpython in the ParaView flavour (ParaView's vtkmodules),
# Debian's /usr/bin/python3 with stock vtkmodules otherwise.
if(URBANMESH_HAVE_PARAVIEW)
  find_program(URBANMESH_PVPYTHON pvpython)
  set(_python "${URBANMESH_PVPYTHON}")
else()
  set(_python "${Python3_EXECUTABLE}")
endif()
if(NOT _python)
  message(WARNING "No Python interpreter for the wrapped module: its tests are not added.")
  return()
endif()
set(URBANMESH_PYTHON_ENV
  "PYTHONPATH=${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR}"
  "LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}"
  "URBANMESH_SHARED=${URBANMESH_SHARED_DIR}")
set(URBANMESH_PYTHON_ENV "${URBANMESH_PYTHON_ENV}" PARENT_SCOPE)
foreach(name TestWrappedFilters)
  add_test(NAME UrbanMeshFiltersPython-${name}
    COMMAND "${_python}" "${CMAKE_CURRENT_SOURCE_DIR}/${name}.py")
  set_tests_properties(UrbanMeshFiltersPython-${name} PROPERTIES
    LABELS "UrbanMesh;python" ENVIRONMENT "${URBANMESH_PYTHON_ENV}")
endforeach()
# The LAS reader: wrapped, and (ParaView flavour) OpenDataFile through the plugin's ReaderFactory.
set(_las_args "")
if(URBANMESH_HAVE_PARAVIEW)
  set(_las_args --plugin
    "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-5.11/plugins/UrbanMesh/UrbanMesh.so")
  if(TARGET um_las_interop_files AND EXISTS "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply")
    list(APPEND _las_args --interop $<TARGET_FILE:um_las_interop_files>
      --scan "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply")
  endif()
endif()
add_test(NAME UrbanMeshFiltersPython-TestLASReader
  COMMAND "${_python}" "${CMAKE_CURRENT_SOURCE_DIR}/TestLASReader.py" ${_las_args})
set_tests_properties(UrbanMeshFiltersPython-TestLASReader PROPERTIES
  LABELS "UrbanMesh;python" ENVIRONMENT "${URBANMESH_PYTHON_ENV}")
