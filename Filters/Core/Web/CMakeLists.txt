# um_web: glTF 2.0 (.glb, optional Draco / KHR_mesh_quantization) and 3D Tiles 1.1 tileset.json.
# nlohmann-json3-dev is required; libdraco-dev and libproj-dev are optional (without them Draco
# or the EPSG -> globe transform throw a "built without" error at run time).
find_package(nlohmann_json 3 CONFIG QUIET)
if(NOT nlohmann_json_FOUND)
  message(WARNING "UrbanMesh: nlohmann_json not found (apt install nlohmann-json3-dev): "
    "the glTF/3D Tiles module um_web is not built")
  return()
endif()
find_package(draco CONFIG QUIET)
find_package(PROJ CONFIG QUIET)
# um_web is static: its users (the VTK module, the CLI) link these too, from other directories.
foreach(t nlohmann_json::nlohmann_json draco::draco PROJ::proj)
  if(TARGET ${t})
    set_target_properties(${t} PROPERTIES IMPORTED_GLOBAL TRUE)
  endif()
endforeach()

add_library(um_web STATIC
  umGlb.cxx umGlbDraco.cxx umGlbNormals.cxx umGlbInternal.h umTileset.cxx umTilesetProj.cxx)
target_include_directories(um_web PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(um_web PUBLIC um_common PRIVATE nlohmann_json::nlohmann_json)
if(TARGET draco::draco)
  target_link_libraries(um_web PUBLIC draco::draco)
  target_compile_definitions(um_web PUBLIC UM_WEB_HAVE_DRACO)
  set(UM_WEB_HAVE_DRACO ON CACHE INTERNAL "")
  message(STATUS "UrbanMesh: glTF writer with Draco ${draco_VERSION}")
else()
  set(UM_WEB_HAVE_DRACO OFF CACHE INTERNAL "")
  message(WARNING "UrbanMesh: Draco not found (apt install libdraco-dev): .glb files are written "
    "without Draco compression; asking for it is an error")
endif()
if(TARGET PROJ::proj)
  target_link_libraries(um_web PRIVATE PROJ::proj)
  target_compile_definitions(um_web PUBLIC UM_WEB_HAVE_PROJ)
  message(STATUS "UrbanMesh: 3D Tiles globe transform through PROJ ${PROJ_VERSION}")
else()
  message(WARNING "UrbanMesh: PROJ not found (apt install libproj-dev): tilesets cannot be put "
    "on the globe (--epsg is an error)")
endif()

# The district tileset (a quadtree of a grid of tile meshes): needs the decimator and the
# Hausdorff core, so it is a library of its own (um_web stays light for the VTK module).
add_library(um_web_district STATIC
  umDistrictTileset.cxx umDistrictTilesRead.cxx umDistrictTileset.h)
target_link_libraries(um_web_district PUBLIC um_web um_decimate PRIVATE um_hausdorff um_tiles)

um_add_gtest(um_web_tests
  SOURCES Testing/TestGlb.cxx Testing/TestTileset.cxx
  LIBS um_web um_synthetic nlohmann_json::nlohmann_json)
um_add_gtest(um_web_district_tests
  SOURCES Testing/TestDistrictTileset.cxx
  LIBS um_web_district nlohmann_json::nlohmann_json)

# Tool for the tests and the benchmark: writes the glb/tileset variants of a mesh (synthetic
# building or a PLY) into a folder, and compares a folder's glbs against their source.
add_executable(um_web_files Testing/umWebFiles.cxx)
target_link_libraries(um_web_files PRIVATE um_web um_synthetic nlohmann_json::nlohmann_json)

# Independent checks (npm packages installed by the test into the build folder): gltf-validator
# on every glb, draco3dgltf decoding the Draco ones to our positions, the tileset's structure;
# and the browser check (label "browser": three.js in headless Chromium, skipped without it).
# Both skip (77) offline. The scripts are reused by the CLI's export tests.
set(UM_WEB_TESTING_DIR "${CMAKE_CURRENT_SOURCE_DIR}/Testing" CACHE INTERNAL "")
set(UM_WEB_NPM_PREFIX "${CMAKE_BINARY_DIR}/npm-web" CACHE INTERNAL "")
if(URBANMESH_CORE_TESTS)
  add_test(NAME um_web_node
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/Testing/run_web_checks.sh
      ${UM_WEB_NPM_PREFIX} ${CMAKE_CURRENT_BINARY_DIR}/web_files $<TARGET_FILE:um_web_files>)
  set_tests_properties(um_web_node PROPERTIES
    LABELS "core;interop" SKIP_RETURN_CODE 77 TIMEOUT 600)
  add_test(NAME um_web_browser
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/Testing/run_browser_check.sh
      ${UM_WEB_NPM_PREFIX} ${CMAKE_CURRENT_BINARY_DIR}/web_files_browser
      ${CMAKE_CURRENT_BINARY_DIR}/web_browser.png $<TARGET_FILE:um_web_files>)
  set_tests_properties(um_web_browser PROPERTIES
    LABELS "core;browser" SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK npm_web)
  set_tests_properties(um_web_node PROPERTIES RESOURCE_LOCK npm_web)
endif()
