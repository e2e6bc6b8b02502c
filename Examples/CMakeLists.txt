# Examples, each run by a test on a small shared scan.
add_subdirectory(Evaluation)
add_executable(UrbanMeshPipelineExample Cxx/UrbanMeshPipelineExample.cxx)
target_link_libraries(UrbanMeshPipelineExample PRIVATE UrbanMesh::Filters VTK::IOPLY VTK::CommonCore)
vtk_module_autoinit(TARGETS UrbanMeshPipelineExample MODULES UrbanMesh::Filters VTK::IOPLY)

if(BUILD_TESTING)
  set(scan "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00717.ply")
  set(out "${CMAKE_BINARY_DIR}/Testing/Temporary")
  add_test(NAME UrbanMeshExample-Cxx
    COMMAND UrbanMeshPipelineExample "${scan}" "${out}/example_cxx.ply")
  set(example_tests UrbanMeshExample-Cxx)
  if(URBANMESH_HAVE_PARAVIEW)
    find_program(URBANMESH_PVBATCH pvbatch)
    if(URBANMESH_PVBATCH)
      add_test(NAME UrbanMeshExample-pvpython
        COMMAND "${URBANMESH_PVBATCH}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/pvpython_pipeline.py"
          "${scan}" "${out}/example_pvpython.ply")
      set_tests_properties(UrbanMeshExample-pvpython PROPERTIES
        ENVIRONMENT "PV_PLUGIN_PATH=${URBANMESH_PLUGIN_DIR}/UrbanMesh")
      list(APPEND example_tests UrbanMeshExample-pvpython)
      set(_mesh "${URBANMESH_SHARED_DIR}/data/meshes/ahn3_02533_poisson_d10.ply")
      if(TARGET um_web AND EXISTS "${_mesh}")
        add_test(NAME UrbanMeshExample-pvpython-glb
          COMMAND "${URBANMESH_PVBATCH}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/pvpython_gltf_export.py"
            "${_mesh}" "${out}/example_pvpython.glb")
        set_tests_properties(UrbanMeshExample-pvpython-glb PROPERTIES
          ENVIRONMENT "PV_PLUGIN_PATH=${URBANMESH_PLUGIN_DIR}/UrbanMesh")
        list(APPEND example_tests UrbanMeshExample-pvpython-glb)
      endif()
    endif()
  elseif(URBANMESH_HAVE_PYTHON)
    add_test(NAME UrbanMeshExample-vtkmodules
      COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/vtk_pipeline.py"
        "${scan}" "${out}/example_vtkmodules.ply")
    set_tests_properties(UrbanMeshExample-vtkmodules PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR};LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
    list(APPEND example_tests UrbanMeshExample-vtkmodules)
  endif()
  set_tests_properties(${example_tests} PROPERTIES LABELS "UrbanMesh;example")
endif()
