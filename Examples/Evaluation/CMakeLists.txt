# The evaluation program (evaluate.py, issue 7): a reduced run is a test. It needs pvpython
# (ParaView flavour) for vtkmodules next to the wrapped filters, matplotlib and, for the
# renders, xvfb-run; the CGAL peers are used when Testing/Benchmarks built cgal_decimate.
# Added from Examples/CMakeLists.txt with add_subdirectory(Evaluation).
if(BUILD_TESTING AND URBANMESH_HAVE_PARAVIEW AND URBANMESH_HAVE_PYTHON)
  find_program(URBANMESH_PVPYTHON pvpython)
  if(URBANMESH_PVPYTHON)
    add_test(NAME UrbanMeshEvaluation-quick
      COMMAND "${URBANMESH_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/evaluate.py"
        --quick --check --threads 2 --build-dir "${CMAKE_BINARY_DIR}"
        --out "${CMAKE_BINARY_DIR}/Testing/Temporary/evaluation"
        "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00717.ply")
    set_tests_properties(UrbanMeshEvaluation-quick PROPERTIES
      ENVIRONMENT
        "PYTHONPATH=${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR};LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}"
      LABELS "UrbanMesh;example;evaluation"
      TIMEOUT 180)
  endif()
endif()
