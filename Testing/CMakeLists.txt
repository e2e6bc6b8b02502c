# Project-level tests: the ParaView plugin in pvbatch (LoadPlugin and PV_PLUGIN_PATH), pvpython
# and the ParaView GUI under Xvfb; the macro that builds the whole pipeline.
add_subdirectory(Benchmarks)
add_subdirectory(Fuzz)
# Deterministic outputs: the data of every file `urbanmesh pipeline` writes has the md5 stored in
# Python/DeterministicPipeline.md5, in both flavours and with 1 or 2 threads.
if(Python3_EXECUTABLE)
  add_test(NAME UrbanMesh-DeterministicPipeline
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestDeterministicPipeline.py"
      --exe "$<TARGET_FILE:urbanmesh>"
      --expected "${CMAKE_CURRENT_SOURCE_DIR}/Python/DeterministicPipeline.md5"
      --workdir "${CMAKE_BINARY_DIR}/Testing/Temporary/DeterministicPipeline")
  set_tests_properties(UrbanMesh-DeterministicPipeline PROPERTIES
    LABELS "UrbanMesh;determinism" TIMEOUT 300)
endif()
# The glb writer through the Python wrapping: /usr/bin/python3 with stock VTK, pvpython with
# ParaView's VTK.
if(URBANMESH_HAVE_PYTHON AND TARGET um_web)
  if(URBANMESH_HAVE_PARAVIEW)
    find_program(URBANMESH_PVPYTHON pvpython)
    set(_gltf_python "${URBANMESH_PVPYTHON}")
  else()
    set(_gltf_python "${Python3_EXECUTABLE}")
  endif()
  if(_gltf_python)
    add_test(NAME UrbanMesh-GLTFWriter-Python
      COMMAND "${_gltf_python}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestGLTFWriter.py")
    set_tests_properties(UrbanMesh-GLTFWriter-Python PROPERTIES LABELS "UrbanMesh;web" ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR};LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  endif()
endif()
if(NOT URBANMESH_HAVE_PARAVIEW)
  add_subdirectory(PCL)
  return()
endif()
find_program(URBANMESH_PVBATCH pvbatch)
find_program(URBANMESH_PVPYTHON pvpython)
find_program(URBANMESH_PARAVIEW paraview)
set(plugin "${URBANMESH_PLUGIN_DIR}/UrbanMesh/UrbanMesh.so")
set(scan "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00717.ply")
set(out "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${out}")

if(URBANMESH_PVBATCH)
  add_test(NAME UrbanMeshPlugin-pvbatch-LoadPlugin
    COMMAND "${URBANMESH_PVBATCH}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginPipeline.py"
      --plugin "${plugin}" --input "${scan}")
  add_test(NAME UrbanMeshPlugin-pvbatch-PV_PLUGIN_PATH
    COMMAND "${URBANMESH_PVBATCH}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginPipeline.py"
      --input "${scan}")
  set_tests_properties(UrbanMeshPlugin-pvbatch-PV_PLUGIN_PATH PROPERTIES
    ENVIRONMENT "PV_PLUGIN_PATH=${URBANMESH_PLUGIN_DIR}/UrbanMesh")
  add_test(NAME UrbanMeshPlugin-pvbatch-Macro
    COMMAND "${URBANMESH_PVBATCH}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPipelineMacro.py"
      --plugin "${plugin}" --input "${scan}"
      --macro "${PROJECT_SOURCE_DIR}/Plugin/Macros/UrbanMeshPipeline.py")
endif()
# The tiled pipeline with its tiles spread over MPI ranks (vtkUrbanMeshTiledPipeline through
# Examples/Python/pvbatch_tiled_pipeline.py): the outputs of pvbatch alone and of mpirun -np 2
# and 4 pvbatch --symmetric must be the same bytes, with closed seams.
find_program(URBANMESH_MPIRUN NAMES mpirun mpiexec HINTS "${MPIEXEC_EXECUTABLE}")
if(URBANMESH_PVBATCH AND URBANMESH_MPIRUN AND URBANMESH_HAVE_PYTHON AND Python3_EXECUTABLE)
  add_test(NAME UrbanMesh-pvbatch-TiledPipelineMPI
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestTiledPipelineMPI.py"
      --pvbatch "${URBANMESH_PVBATCH}" --mpirun "${URBANMESH_MPIRUN}"
      --script "${PROJECT_SOURCE_DIR}/Examples/Python/pvbatch_tiled_pipeline.py"
      --check "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks/check_tiled_mesh.py"
      --input "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply"
      --workdir "${out}/TiledPipelineMPI" --ranks 2 4)
  set_tests_properties(UrbanMesh-pvbatch-TiledPipelineMPI PROPERTIES LABELS "mpi" TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR};LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
endif()
if(URBANMESH_PVPYTHON)
  add_test(NAME UrbanMeshPlugin-pvpython-LoadPlugin
    COMMAND "${URBANMESH_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginPipeline.py"
      --plugin "${plugin}" --input "${scan}")
endif()
if(URBANMESH_PVPYTHON)
  # The LOD chain proxy: XML defaults, nested manifold levels, growing errors, 1 vs 2 threads.
  add_test(NAME UrbanMeshPlugin-pvpython-LODChain
    COMMAND "${URBANMESH_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginLODChain.py"
      --plugin "${plugin}" --input "${scan}")
endif()
if(URBANMESH_PVPYTHON AND URBANMESH_HAVE_PYTHON)
  # Every property default a proxy really gets, against the wrapped VTK class and the docs.
  add_test(NAME UrbanMeshPlugin-pvpython-Defaults
    COMMAND "${URBANMESH_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginDefaults.py"
      --plugin "${plugin}" --docs "${PROJECT_SOURCE_DIR}/Documentation")
  set_tests_properties(UrbanMeshPlugin-pvpython-Defaults PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR};LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  # The Tiled Pipeline source with its XML defaults on a generated 2 x 2 district: the merged
  # mesh as output, on budget, seams closed, the same as the file it writes.
  add_test(NAME UrbanMeshPlugin-pvpython-TiledPipeline
    COMMAND "${URBANMESH_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginTiledPipeline.py"
      --plugin "${plugin}" --benchmarks "${CMAKE_CURRENT_SOURCE_DIR}/Benchmarks"
      --scans "${URBANMESH_SHARED_DIR}/data/city3d" --workdir "${out}/PluginTiledPipeline")
  set_tests_properties(UrbanMeshPlugin-pvpython-TiledPipeline PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR};LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  # The decimator's XML defaults give the default mode (LT lazy + Lines + free line ends).
  add_test(NAME UrbanMeshPlugin-pvpython-DecimateDefault
    COMMAND "${URBANMESH_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPluginDecimateDefault.py"
      --plugin "${plugin}" --input "${scan}")
  set_tests_properties(UrbanMeshPlugin-pvpython-DecimateDefault PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR};LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
endif()
if(URBANMESH_PVPYTHON AND URBANMESH_HAVE_PYTHON AND TARGET um_web)
  # The glb writer proxy: defaults against the class, SaveData by extension (File > Save Data).
  add_test(NAME UrbanMeshPlugin-pvpython-GLTFWriter
    COMMAND "${URBANMESH_PVPYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestGLTFWriterPlugin.py"
      --plugin "${plugin}" --out "${out}/plugin_writer.glb")
  set_tests_properties(UrbanMeshPlugin-pvpython-GLTFWriter PROPERTIES LABELS "UrbanMesh;web" ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/${URBANMESH_PYTHON_DIR};LD_LIBRARY_PATH=${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
endif()
if(URBANMESH_PARAVIEW AND URBANMESH_PVPYTHON)
  # The GUI itself: loads the plugin, applies the whole pipeline, saves a screenshot; then the
  # screenshot is checked not to be empty (many distinct colours, not only the background).
  set(shot "${out}/UrbanMeshGUI.png")
  add_test(NAME UrbanMeshPlugin-ParaViewGUI
    COMMAND "${CMAKE_COMMAND}"
      -DPARAVIEW=${URBANMESH_PARAVIEW} -DPVPYTHON=${URBANMESH_PVPYTHON}
      -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/Python/GuiPipeline.py
      -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/Python/CheckScreenshot.py
      -DPLUGIN=${plugin} -DINPUT=${scan} -DSHOT=${shot}
      -P "${CMAKE_CURRENT_SOURCE_DIR}/RunParaViewGUI.cmake")
  set_tests_properties(UrbanMeshPlugin-ParaViewGUI PROPERTIES TIMEOUT 300)
  # The Tiled Pipeline source opened from the GUI on a scan in 2 x 2 tiles, its merged mesh shown.
  add_test(NAME UrbanMeshPlugin-ParaViewGUI-TiledPipeline
    COMMAND "${CMAKE_COMMAND}"
      -DPARAVIEW=${URBANMESH_PARAVIEW} -DPVPYTHON=${URBANMESH_PVPYTHON}
      -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/Python/GuiTiledPipeline.py
      -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/Python/CheckScreenshot.py
      -DPLUGIN=${plugin} -DINPUT=${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply
      -DSHOT=${out}/UrbanMeshGUI-tiled.png
      -P "${CMAKE_CURRENT_SOURCE_DIR}/RunParaViewGUI.cmake")
  set_tests_properties(UrbanMeshPlugin-ParaViewGUI-TiledPipeline PROPERTIES TIMEOUT 300)
  # File > Open of a .las and a .laz (issue 19): made from the scan at test time by the core's
  # um_las_interop_files (f3.las, f3.laz), opened through the reader factory, shown, checked.
  if(TARGET um_las_interop_files)
    add_test(NAME UrbanMeshPlugin-ParaViewGUI-OpenLAS-setup
      COMMAND um_las_interop_files "${scan}" "${out}/gui_las")
    set_tests_properties(UrbanMeshPlugin-ParaViewGUI-OpenLAS-setup PROPERTIES
      FIXTURES_SETUP gui_las)
    add_test(NAME UrbanMeshPlugin-ParaViewGUI-OpenLAS
      COMMAND "${CMAKE_COMMAND}"
        -DPARAVIEW=${URBANMESH_PARAVIEW} -DPVPYTHON=${URBANMESH_PVPYTHON}
        -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/Python/GuiOpenLas.py
        -DCHECK=${CMAKE_CURRENT_SOURCE_DIR}/Python/CheckScreenshot.py
        -DPLUGIN=${plugin} -DINPUT=${out}/gui_las/f3.las -DSHOT=${out}/UrbanMeshGUI-las.png
        -P "${CMAKE_CURRENT_SOURCE_DIR}/RunParaViewGUI.cmake")
    set_tests_properties(UrbanMeshPlugin-ParaViewGUI-OpenLAS PROPERTIES
      TIMEOUT 300 FIXTURES_REQUIRED gui_las)
  endif()
endif()
get_property(_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS _tests)
  set_property(TEST ${t} APPEND PROPERTY LABELS "UrbanMesh;plugin")
  set_property(TEST ${t} APPEND PROPERTY ENVIRONMENT "URBANMESH_SHARED=${URBANMESH_SHARED_DIR}")
endforeach()
