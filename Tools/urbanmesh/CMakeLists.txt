# urbanmesh command-line tool. Everything but main() is a static library, so that the format
# table can be unit-tested (Testing/umCliFormatsTest.cxx).
add_library(urbanmesh_cli STATIC
  umCliAtomicWrite.cxx
  umCliAtomicWrite.h
  umCliCommands.cxx
  umCliCommands.h
  umCliDiagnostics.cxx
  umCliDiagnostics.h
  umCliDistrict.cxx
  umCliExport.cxx
  umCliExport.h
  umCliExportLevels.cxx
  umCliFormats.cxx
  umCliGlb.cxx
  umCliFormats.h
  umCliIO.cxx
  umCliIO.h
  umCliLas.cxx
  umCliLod.cxx
  umCliOff.cxx
  umCliOptions.cxx
  umCliOptions.h
  umCliPipeline.cxx
  umCliPly.cxx
  umCliPlyCheck.cxx
  umCliPlyCheck.h
  umCliProgress.cxx
  umCliProgress.h
  umCliStageCompare.cxx
  umCliStageDecimate.cxx
  umCliStageFeatures.cxx
  umCliStageReconstruct.cxx
  umCliStageRun.h
  umCliStages.cxx
  umCliStages.h
  umCliTextFormats.cxx
  umCliTextTokens.cxx
  umCliTextTokens.h
  umCliTiles.cxx
  umCliTiles.h
  umCliVtkFormats.cxx
  umCliVtkRun.h)
target_include_directories(urbanmesh_cli PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(urbanmesh_cli PUBLIC
  UrbanMesh::Filters
  um_synthetic
  um_las
  um_web
  um_web_district
  um_decimate
  um_hausdorff
  nlohmann_json::nlohmann_json
  VTK::FiltersCore
  um_tiled_pipeline
  VTK::CommonCore
  VTK::CommonDataModel
  VTK::CommonExecutionModel
  VTK::CommonMisc
  VTK::IOCore
  VTK::IOPLY
  VTK::IOXML
  VTK::IOGeometry
  VTK::IOLegacy)
add_executable(urbanmesh urbanmesh.cxx)
target_link_libraries(urbanmesh PRIVATE urbanmesh_cli)
vtk_module_autoinit(TARGETS urbanmesh
  MODULES UrbanMesh::Filters VTK::CommonCore VTK::IOPLY VTK::IOXML VTK::IOGeometry VTK::IOLegacy)
install(TARGETS urbanmesh RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")

if(NOT BUILD_TESTING)
  return()
endif()

# Command-line tests (label "cli"): every run writes under cli-tests/ of this build directory.
set(_cli_dir "${CMAKE_CURRENT_BINARY_DIR}/cli-tests")
file(MAKE_DIRECTORY "${_cli_dir}")
set(_check "${CMAKE_CURRENT_SOURCE_DIR}/Testing/umCliCheck.cmake")

# umcli_test(NAME <name> [EXPECT ok|error] [FILES f...] [ABSENT f...] [MATCH regex...] [NOMATCH regex]
#            [SETUP fixture] [REQUIRES fixture...] ARGS args...)
# Runs urbanmesh through Testing/umCliCheck.cmake, which checks the exit code (0, or non-zero
# with exactly one "urbanmesh: error:" line on stderr), that FILES exist and are not empty, that
# ABSENT files (and temporaries) do not exist and that the output matches every MATCH.
function(umcli_test)
  cmake_parse_arguments(t "" "NAME;EXPECT;SETUP" "FILES;ABSENT;MATCH;REQUIRES;ARGS" ${ARGN})
  if(NOT t_EXPECT)
    set(t_EXPECT ok)
  endif()
  add_test(NAME cli.${t_NAME}
    COMMAND ${CMAKE_COMMAND}
      "-DEXE=$<TARGET_FILE:urbanmesh>" "-DEXPECT=${t_EXPECT}" "-DARGS=${t_ARGS}"
      "-DFILES=${t_FILES}" "-DABSENT=${t_ABSENT}" "-DMATCH=${t_MATCH}"
      -P "${_check}"
    WORKING_DIRECTORY "${_cli_dir}")
  set_tests_properties(cli.${t_NAME} PROPERTIES LABELS cli TIMEOUT 60)
  if(t_SETUP)
    set_tests_properties(cli.${t_NAME} PROPERTIES FIXTURES_SETUP "${t_SETUP}")
  endif()
  if(t_REQUIRES)
    set_tests_properties(cli.${t_NAME} PROPERTIES FIXTURES_REQUIRED "${t_REQUIRES}")
  endif()
endfunction()

# --help of the tool and of every subcommand.
umcli_test(NAME help EXPECT ok ARGS --help MATCH "Commands:" "pipeline")
foreach(cmd pipeline reconstruct features decimate lod compare convert info)
  umcli_test(NAME help.${cmd} EXPECT ok ARGS ${cmd} --help MATCH "Usage: urbanmesh ${cmd}" "--threads N")
endforeach()
umcli_test(NAME help.short EXPECT ok ARGS decimate -h MATCH "--penalty")
umcli_test(NAME help.defaults EXPECT ok ARGS decimate --help
  MATCH "default: lines" "default: lt-lazy" "--lock-line-ends +lines: line ends never move")
umcli_test(NAME help.budget EXPECT ok ARGS decimate --help
  MATCH "--keep F +fraction of the faces to KEEP" "--reduction F +fraction of the faces to REMOVE")

# The default pipeline (synthetic building, small depth) writes its result and intermediates.
umcli_test(NAME pipeline.default SETUP cli_default
  ARGS pipeline --depth 6 --threads 2
  FILES urbanmesh-output/building_decimated.ply urbanmesh-output/building_scan.ply
        urbanmesh-output/building_reconstructed.ply urbanmesh-output/building_features.vtp
        urbanmesh-output/building_distances.vtp
  MATCH "faces before" "kept [0-9.]+% of the faces \\([0-9,]+ -> [0-9,]+\\)" "compression ratio"
        "Hausdorff distance" "reconstruct" "peak"
        "urbanmesh-output/building_decimated.ply")

# Single stages on the pipeline's generated files.
# No IsFeature: the default Lines mode runs without lines (the plain cost); with
# another feature array named and missing, the penalty falls back to none.
umcli_test(NAME decimate.nofeatures REQUIRES cli_default
  ARGS decimate urbanmesh-output/building_reconstructed.ply -o dec_nofeat.ply --keep 0.2
  FILES dec_nofeat.ply MATCH "no feature lines" "penalty lines")
umcli_test(NAME decimate.nofeatures.named REQUIRES cli_default
  ARGS decimate urbanmesh-output/building_reconstructed.ply -o dec_nofeat_named.ply --keep 0.2
       --feature-array Marks
  FILES dec_nofeat_named.ply MATCH "feature penalty none")
umcli_test(NAME decimate.features REQUIRES cli_default
  ARGS decimate urbanmesh-output/building_features.vtp -o dec_feat.obj --faces 500 --penalty lock
  FILES dec_feat.obj MATCH "penalty lock")
umcli_test(NAME decimate.virtualpairs REQUIRES cli_default
  ARGS decimate urbanmesh-output/building_reconstructed.ply -o dec_vp.ply --reduction 0.8
       --virtual-pairs 0.05 --allow-non-manifold --no-preserve-topology
  FILES dec_vp.ply MATCH "virtual pairs merged" "virtual pairs: feature penalty none \\(")
# Levels of detail from one run: one file a level (extension from the prefix or --format), the
# table of faces and distances; bad levels fail before any work.
umcli_test(NAME lod REQUIRES cli_default
  ARGS lod urbanmesh-output/building_features.vtp lod_out --levels 0.2,0.05 --threads 2
  FILES lod_out_keep0.2.ply lod_out_keep0.05.ply
  MATCH "keep +faces +mean +RMS +max +Hausdorff" "0.05 +[0-9,]+ +[0-9.e-]+ " "lod_out_keep0.05.ply")
umcli_test(NAME lod.vtp REQUIRES cli_default
  ARGS lod urbanmesh-output/building_reconstructed.ply lod_vtp.vtp --levels 0.1 --no-errors
  FILES lod_vtp_keep0.1.vtp MATCH "no 'IsFeature' point array: no feature lines" "0.1 +[0-9,]+ +- +- +- +- +lod_vtp_keep0.1.vtp")
umcli_test(NAME error.lod.twice REQUIRES cli_default EXPECT error
  ARGS lod urbanmesh-output/building_reconstructed.ply lod_twice --levels 0.1,0.1
  ABSENT lod_twice_keep0.1.ply MATCH "0.1 is given twice")
umcli_test(NAME error.lod.format REQUIRES cli_default EXPECT error
  ARGS lod urbanmesh-output/building_reconstructed.ply lod_fmt --format xyz
  ABSENT lod_fmt_keep0.1.xyz MATCH "not a mesh format")
umcli_test(NAME error.lod.range REQUIRES cli_default EXPECT error
  ARGS lod urbanmesh-output/building_reconstructed.ply lod_range --levels 0.1,1.5
  ABSENT lod_range_keep0.1.ply)
umcli_test(NAME features REQUIRES cli_default SETUP cli_features
  ARGS features urbanmesh-output/building_reconstructed.ply -o feat.vtp --scales 1,2 --threads 1
  FILES feat.vtp MATCH "feature points")
umcli_test(NAME compare REQUIRES cli_default
  ARGS compare urbanmesh-output/building_reconstructed.ply urbanmesh-output/building_decimated.ply
       --face-samples 2000 -o cmp_dist.vtp
  FILES cmp_dist.vtp MATCH "Hausdorff distance" "% of diagonal" "reference -> compared")
umcli_test(NAME reconstruct.xyz REQUIRES cli_default SETUP cli_xyz
  ARGS convert urbanmesh-output/building_scan.ply -o scan.xyz FILES scan.xyz)
umcli_test(NAME reconstruct REQUIRES cli_xyz
  ARGS reconstruct scan.xyz -o rec.vtp --depth 5 --orientation propagate --ascii
  FILES rec.vtp MATCH "faces")
umcli_test(NAME pipeline.mesh REQUIRES cli_default
  ARGS pipeline urbanmesh-output/building_reconstructed.ply -o mesh_in/out_decimated.vtp --faces 800 --no-intermediate
  FILES mesh_in/out_decimated.vtp MATCH "reconstruct: skipped")

# Decimation budgets (issue 20): --keep is the fraction kept, --reduction VTK's fraction removed,
# --target the deprecated alias of --reduction (warns); the share of faces is measured with info.
set(_budget "${CMAKE_CURRENT_SOURCE_DIR}/Testing/umCliBudget.cmake")
set(_rec urbanmesh-output/building_reconstructed.ply)
# umcli_budget(<name> <command> <kept per mille> [WARN regex] FLAGS ...)
function(umcli_budget name command permille)
  cmake_parse_arguments(b "" "WARN" "FLAGS" ${ARGN})
  add_test(NAME cli.budget.${name}
    COMMAND ${CMAKE_COMMAND} "-DEXE=$<TARGET_FILE:urbanmesh>" -DCMD=${command}
      -DIN=${_rec} -DOUT=budget_${name}.ply "-DFLAGS=${b_FLAGS}" -DKEPT_PERMILLE=${permille}
      -DTOLERANCE_PERMILLE=5 "-DWARN=${b_WARN}" -P "${_budget}"
    WORKING_DIRECTORY "${_cli_dir}")
  set_tests_properties(cli.budget.${name} PROPERTIES LABELS cli TIMEOUT 120
    FIXTURES_REQUIRED cli_default)
endfunction()
umcli_budget(keep decimate 50 FLAGS --keep 0.05)
umcli_budget(keep_half decimate 500 FLAGS --keep 0.5)
umcli_budget(reduction decimate 50 FLAGS --reduction 0.95)
umcli_budget(target_warns decimate 950 FLAGS --target 0.05
  WARN "urbanmesh: warning: --target .*--keep 0.95.*--reduction 0.05")
umcli_budget(pipeline_keep pipeline 200 FLAGS --keep 0.2)
umcli_budget(pipeline_target pipeline 200 FLAGS --target 0.8
  WARN "urbanmesh: warning: --target .*--keep 0.2.*--reduction 0.8")
# Two budgets at once: one error line, exit 2, no output written.
foreach(pair "keep;0.1;faces;500" "keep;0.1;reduction;0.9" "target;0.9;faces;500"
    "reduction;0.9;target;0.9")
  list(GET pair 0 f1)
  list(GET pair 1 v1)
  list(GET pair 2 f2)
  list(GET pair 3 v2)
  umcli_test(NAME error.budget.${f1}_${f2} REQUIRES cli_default EXPECT error
    ARGS decimate ${_rec} -o conflict_${f1}_${f2}.ply --${f1} ${v1} --${f2} ${v2}
    ABSENT conflict_${f1}_${f2}.ply MATCH "give only one of --keep, --reduction, --faces")
endforeach()
umcli_test(NAME error.budget.pipeline REQUIRES cli_default EXPECT error
  ARGS pipeline ${_rec} -o conflict_pipe/out.ply --keep 0.1 --reduction 0.9
  ABSENT conflict_pipe/out.ply MATCH "give only one of")
# A percentage given to a fraction flag is refused with a hint.
umcli_test(NAME error.budget.percent REQUIRES cli_default EXPECT error
  ARGS decimate ${_rec} -o percent.ply --keep 5 ABSENT percent.ply
  MATCH "--keep: 5 is out of range.*a fraction.*0.05 means 5%")

# Readers round-trip: text files written by the check script, read back and rewritten.
set(_rt "${CMAKE_CURRENT_SOURCE_DIR}/Testing/umCliRoundTrip.cmake")
add_test(NAME cli.roundtrip
  COMMAND ${CMAKE_COMMAND} "-DEXE=$<TARGET_FILE:urbanmesh>" -P "${_rt}"
  WORKING_DIRECTORY "${_cli_dir}")
set_tests_properties(cli.roundtrip PROPERTIES LABELS cli TIMEOUT 60)

# Errors: non-zero exit, one line on stderr, no output left behind.
umcli_test(NAME error.nocommand EXPECT error ARGS "" MATCH "no command|unknown command")
umcli_test(NAME error.command EXPECT error ARGS frobnicate MATCH "unknown command 'frobnicate'")
umcli_test(NAME error.option EXPECT error ARGS decimate in.ply -o x.ply --bogus MATCH "unknown option '--bogus'")
umcli_test(NAME error.value EXPECT error ARGS reconstruct in.xyz -o x.ply --depth MATCH "needs a value")
umcli_test(NAME error.number EXPECT error ARGS reconstruct in.xyz -o x.ply --depth 7x MATCH "not an integer")
umcli_test(NAME error.range EXPECT error ARGS decimate in.ply -o x.ply --reduction 1.5 MATCH "out of range")
umcli_test(NAME error.choice EXPECT error ARGS compare a.ply b.ply --direction sideways MATCH "not one of")
umcli_test(NAME error.missing EXPECT error ARGS decimate does-not-exist.ply -o x.ply
  ABSENT x.ply MATCH "does not exist")
umcli_test(NAME error.noutput EXPECT error ARGS decimate in.ply MATCH "needs an output")
umcli_test(NAME error.inext EXPECT error ARGS info thing.stl MATCH "does not exist|unsupported")
umcli_test(NAME error.outext REQUIRES cli_default EXPECT error
  ARGS decimate urbanmesh-output/building_reconstructed.ply -o out.stl MATCH "unsupported output extension")
umcli_test(NAME error.cloud REQUIRES cli_default EXPECT error
  ARGS decimate urbanmesh-output/building_scan.ply -o cloud_dec.ply
  ABSENT cloud_dec.ply MATCH "no faces")
umcli_test(NAME error.penalty REQUIRES cli_default EXPECT error
  ARGS decimate urbanmesh-output/building_reconstructed.ply -o pen.ply --penalty additive
  ABSENT pen.ply MATCH "IsFeature")
umcli_test(NAME error.virtualpairs.lines REQUIRES cli_default EXPECT error
  ARGS decimate urbanmesh-output/building_reconstructed.ply -o vpl.ply --virtual-pairs 0.05
       --allow-non-manifold --no-preserve-topology --penalty lines
  ABSENT vpl.ply MATCH "does not combine with --penalty lines")
umcli_test(NAME error.virtualpairs REQUIRES cli_default EXPECT error
  ARGS decimate urbanmesh-output/building_reconstructed.ply -o vp.ply --virtual-pairs 0.05
       --allow-non-manifold
  ABSENT vp.ply MATCH "needs --allow-non-manifold and --no-preserve-topology")
umcli_test(NAME error.outdir REQUIRES cli_default EXPECT error
  ARGS decimate urbanmesh-output/building_reconstructed.ply -o no/such/dir/x.ply MATCH "does not exist")
add_test(NAME cli.badfiles.setup
  COMMAND ${CMAKE_COMMAND} -DMODE=badfiles -P "${_rt}"
  WORKING_DIRECTORY "${_cli_dir}")
set_tests_properties(cli.badfiles.setup PROPERTIES LABELS cli FIXTURES_SETUP cli_badfiles)
foreach(bad empty.ply empty.xyz nan.xyz nopoints.off garbage.ply badcols.txt badoff.off
    nanmesh.off truncated.ply huge.ply)
  string(REPLACE "." "_" _n "${bad}")
  umcli_test(NAME error.bad.${_n} REQUIRES cli_badfiles EXPECT error
    ARGS reconstruct bad/${bad} -o bad_${_n}.ply --depth 5 ABSENT bad_${_n}.ply MATCH ".")
endforeach()
umcli_test(NAME read.nanpoints REQUIRES cli_badfiles
  ARGS info bad/nanpart.txt MATCH "points: 2\n" "warning: dropped 1 points with NaN")

# LAS input (issue 19): files made from a shared scan by the core's um_las_interop_files (classes
# 1, 2 and 6; f3.laz: f3.las compressed; marked.laz carries laszip's compression bit without
# LASzip's VLR). --classes on convert and pipeline, from LAS and LAZ, to LAS and LAZ.
if(TARGET um_las_interop_files AND EXISTS "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00717.ply")
  add_test(NAME cli.las.setup
    COMMAND $<TARGET_FILE:um_las_interop_files> "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00717.ply" lasdata
    WORKING_DIRECTORY "${_cli_dir}")
  set_tests_properties(cli.las.setup PROPERTIES LABELS cli FIXTURES_SETUP cli_las)
  umcli_test(NAME las.info REQUIRES cli_las ARGS info lasdata/f3.las
    MATCH "points: [1-9]" "Classification\\(1\\)" "GpsTime\\(1\\)" "RGB\\(3\\)")
  # pipeline --tiles from a LAS scan: the tiles take the scan's 16-bit RGB (nearest point).
  umcli_test(NAME pipeline.tiles.las REQUIRES cli_las SETUP cli_tiles_las
    ARGS pipeline lasdata/f3.las -o tiles_las/f3_decimated.ply --no-intermediate
         --tiles tiles_las/tiles --tiles-draco --threads 2
    FILES tiles_las/tiles/tileset.json tiles_las/tiles/lod0.glb MATCH "\\(Draco\\), colours")
  if(UM_WEB_TESTING_DIR)
    add_test(NAME cli.pipeline.tiles.las.node
      COMMAND bash ${UM_WEB_TESTING_DIR}/run_web_checks.sh ${UM_WEB_NPM_PREFIX} ${_cli_dir}/tiles_las/tiles)
    set_tests_properties(cli.pipeline.tiles.las.node PROPERTIES LABELS "cli;interop"
      SKIP_RETURN_CODE 77 TIMEOUT 600 FIXTURES_REQUIRED cli_tiles_las RESOURCE_LOCK npm_web)
  endif()
  umcli_test(NAME las.convert_classes REQUIRES cli_las SETUP cli_las_b6
    ARGS convert lasdata/f3.las -o las_b6.las --classes 6 FILES las_b6.las
    MATCH "wrote las_b6.las: [1-9][0-9,]* points")
  # Only class 6 was kept: asking las_b6.las for classes 1 and 2 finds none.
  umcli_test(NAME las.only_classes_kept REQUIRES cli_las_b6 EXPECT error
    ARGS convert las_b6.las -o las_none.las --classes 1,2 ABSENT las_none.las
    MATCH "none of the [0-9]+ points of 'las_b6.las' is of class 1,2")
  umcli_test(NAME las.pipeline REQUIRES cli_las
    ARGS pipeline lasdata/f3.las --classes 6 --depth 6 --threads 2 -o las_pipe/b_decimated.ply
      --no-intermediate
    FILES las_pipe/b_decimated.ply MATCH "input: lasdata/f3.las" "Hausdorff distance")
  umcli_test(NAME las.laz REQUIRES cli_las EXPECT error
    ARGS convert lasdata/marked.laz -o laz_out.ply ABSENT laz_out.ply
    MATCH "marked.laz.*no LASzip VLR")
  umcli_test(NAME las.laz_info REQUIRES cli_las ARGS info lasdata/f3.laz
    MATCH "points: [1-9]" "Classification\\(1\\)" "GpsTime\\(1\\)" "RGB\\(3\\)")
  umcli_test(NAME las.laz_write REQUIRES cli_las SETUP cli_laz_b6
    ARGS convert lasdata/f3.laz -o laz_b6.laz --classes 6 FILES laz_b6.laz
    MATCH "wrote laz_b6.laz: [1-9][0-9,]* points")
  umcli_test(NAME las.laz_only_classes_kept REQUIRES cli_laz_b6 EXPECT error
    ARGS convert laz_b6.laz -o laz_none.las --classes 1,2 ABSENT laz_none.las
    MATCH "none of the [0-9]+ points of 'laz_b6.laz' is of class 1,2")
  # --bounds crops while reading: the west part of f3.las (x to -2330) has points, and none of
  # them lies east of -2329 (the whole file does: x reaches -2312).
  umcli_test(NAME las.bounds REQUIRES cli_las SETUP cli_las_west
    ARGS convert lasdata/f3.las -o las_west.las --bounds -3000,-2330,-3000,0,-100,100
    FILES las_west.las MATCH "wrote las_west.las: [1-9][0-9,]* points")
  umcli_test(NAME las.bounds_kept REQUIRES cli_las_west EXPECT error
    ARGS convert las_west.las -o las_east.las --bounds -2329,0,-3000,0,-100,100 ABSENT las_east.las
    MATCH "none of the [0-9]+ points of 'las_west.las' lies inside --bounds")
  umcli_test(NAME las.bounds_bad REQUIRES cli_las EXPECT error
    ARGS convert lasdata/f3.las -o las_bad.las --bounds 1,2,3 ABSENT las_bad.las
    MATCH "--bounds needs six numbers")
  # The CRS of the LAS (EPSG:28992 GeoTIFF keys) goes with the mesh into a VTP and from there
  # becomes the export's --epsg default; --epsg 0 overrides it.
  umcli_test(NAME las.pipeline_vtp_crs REQUIRES cli_las SETUP cli_las_vtp
    ARGS pipeline lasdata/f3.las --classes 6 --depth 6 --threads 2 -o las_crs/b.vtp
      --no-intermediate FILES las_crs/b.vtp MATCH "input: lasdata/f3.las")
  umcli_test(NAME las.export_epsg_from_crs REQUIRES cli_las_vtp
    ARGS export las_crs/b.vtp las_crs_export --lod 0.3 FILES las_crs_export/tileset.json
    MATCH "CRS: EPSG:28992 from the input" "EPSG:28992, on the globe")
  umcli_test(NAME las.export_epsg_zero REQUIRES cli_las_vtp
    ARGS export las_crs/b.vtp las_crs_export0 --lod 0.3 --epsg 0
    FILES las_crs_export0/tileset.json MATCH "no CRS")
  umcli_test(NAME las.classes_not_las REQUIRES cli_default EXPECT error
    ARGS convert urbanmesh-output/building_scan.ply -o las_x.ply --classes 6 ABSENT las_x.ply
    MATCH "--classes selects LiDAR classes of a .las input")
endif()

# Web export (issue 18): levels of the pipeline's reconstructed building as Draco glbs and a
# tileset on the globe; then the node checks (gltf-validator, draco3dgltf, tileset schema) and
# the browser check (label "browser", skipped without chromium) on its folder.
umcli_test(NAME help.export EXPECT ok ARGS export --help
  MATCH "Usage: urbanmesh export" "--threads N" "--lod F,F,...")
umcli_test(NAME export.draco REQUIRES cli_default SETUP cli_export
  ARGS export urbanmesh-output/building_reconstructed.ply export_out --lod 0.3,0.1 --draco
       --epsg 28992 --shift 85000,446000,0 --verify --ply --threads 2 --normals on
  FILES export_out/tileset.json export_out/lod0.glb export_out/lod1.glb export_out/lod1.ply
  MATCH "lod0 +0.1 " "lod1 +0.3 " "decoded \\[m\\] +decoded xyz \\[m\\]" "EPSG:28992, on the globe"
        "\\(Draco\\), normals")
# The PLY of a level (--ply) holds what its glb holds, so that their sizes compare like for like.
umcli_test(NAME export.ply.normals REQUIRES cli_export ARGS info export_out/lod1.ply
  MATCH "normals: yes")
umcli_test(NAME export.plain REQUIRES cli_default
  ARGS export urbanmesh-output/building_reconstructed.ply export_plain --lod 1,0.2
  FILES export_plain/tileset.json export_plain/lod0.glb export_plain/lod1.glb MATCH "no CRS")
umcli_test(NAME export.normals REQUIRES cli_default
  ARGS export urbanmesh-output/building_reconstructed.ply export_normals --lod 0.2 --draco
       --normals on --verify FILES export_normals/tileset.json export_normals/lod0.glb
  MATCH "Draco\\), normals")
# A coloured tetrahedron with normals (as a LAS-RGB or coloured PLY mesh reads): both reach the glb.
file(WRITE "${_cli_dir}/rgb_tetra.ply" "ply\nformat ascii 1.0\nelement vertex 4\n"
  "property float x\nproperty float y\nproperty float z\n"
  "property float nx\nproperty float ny\nproperty float nz\n"
  "property uchar red\nproperty uchar green\nproperty uchar blue\n"
  "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
  "0 0 0 -1 -1 -1 255 0 0\n1 0 0 1 0 0 0 255 0\n0 1 0 0 1 0 0 0 255\n0 0 1 0 0 1 255 255 0\n"
  "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
umcli_test(NAME export.colors SETUP cli_export_colors
  ARGS export rgb_tetra.ply export_colors --lod 1 --draco --verify
  FILES export_colors/tileset.json export_colors/lod0.glb MATCH "\\(Draco\\), normals, colours")
umcli_test(NAME export.colors.ply
  ARGS export rgb_tetra.ply export_colors_ply --lod 1 --ply FILES export_colors_ply/lod0.ply
  SETUP cli_export_colors_ply)
umcli_test(NAME export.colors.ply.arrays REQUIRES cli_export_colors_ply
  ARGS info export_colors_ply/lod0.ply MATCH "point arrays: RGB\\(3\\) Normals\\(3\\)")
umcli_test(NAME export.colors.off
  ARGS export rgb_tetra.ply export_nocolors --lod 1 --normals off --no-colors --ply
  FILES export_nocolors/lod0.glb MATCH "and 1 glb files[^,]" SETUP cli_export_nocolors)
umcli_test(NAME export.colors.off.ply REQUIRES cli_export_nocolors
  ARGS info export_nocolors/lod0.ply MATCH "normals: no")
umcli_test(NAME error.export.normals REQUIRES cli_default EXPECT error
  ARGS export urbanmesh-output/building_reconstructed.ply export_badnormals --normals maybe
  ABSENT export_badnormals/tileset.json MATCH "must be auto, on or off")
# pipeline --tiles: the decimated mesh and a coarser level of it, through export's writer.
umcli_test(NAME pipeline.tiles SETUP cli_tiles
  ARGS pipeline -o tiles_run/building_decimated.ply --no-intermediate --tiles tiles_run/tiles
       --tiles-lod 1,0.3 --tiles-draco --tiles-verify --threads 2
  FILES tiles_run/building_decimated.ply tiles_run/tiles/tileset.json tiles_run/tiles/lod0.glb
        tiles_run/tiles/lod1.glb
  MATCH "== 3D Tiles" "lod0 +0.3 " "lod1 +1 " "tiles lod" "tileset.json \\(3D Tiles\\)")
umcli_test(NAME error.pipeline.tiles EXPECT error
  ARGS pipeline -o tiles_bad/b_decimated.ply --tiles tiles_bad/tiles --tiles-lod 0.5,0.5
  ABSENT tiles_bad/b_decimated.ply tiles_bad/tiles/tileset.json MATCH "--tiles-lod lists a fraction twice")
umcli_test(NAME convert.glb REQUIRES cli_default
  ARGS convert urbanmesh-output/building_reconstructed.ply -o converted.glb FILES converted.glb)
umcli_test(NAME error.export.args EXPECT error ARGS export only_one.ply
  MATCH "needs an input mesh and an output folder")
umcli_test(NAME error.export.lod REQUIRES cli_default EXPECT error
  ARGS export urbanmesh-output/building_reconstructed.ply export_dup --lod 0.1,0.1 MATCH "twice")
umcli_test(NAME error.export.cloud REQUIRES cli_default EXPECT error
  ARGS export urbanmesh-output/building_scan.ply export_cloud ABSENT export_cloud/tileset.json
  MATCH "no faces")
umcli_test(NAME error.export.epsg REQUIRES cli_default EXPECT error
  ARGS export urbanmesh-output/building_reconstructed.ply export_badcrs --epsg 999999
  ABSENT export_badcrs/tileset.json export_badcrs/lod0.glb MATCH "EPSG:999999")
if(UM_WEB_TESTING_DIR)
  add_test(NAME cli.export.node
    COMMAND bash ${UM_WEB_TESTING_DIR}/run_web_checks.sh ${UM_WEB_NPM_PREFIX} ${_cli_dir}/export_out)
  set_tests_properties(cli.export.node PROPERTIES LABELS "cli;interop" SKIP_RETURN_CODE 77
    TIMEOUT 600 FIXTURES_REQUIRED cli_export RESOURCE_LOCK npm_web)
  add_test(NAME cli.pipeline.tiles.node
    COMMAND bash ${UM_WEB_TESTING_DIR}/run_web_checks.sh ${UM_WEB_NPM_PREFIX} ${_cli_dir}/tiles_run/tiles)
  set_tests_properties(cli.pipeline.tiles.node PROPERTIES LABELS "cli;interop" SKIP_RETURN_CODE 77
    TIMEOUT 600 FIXTURES_REQUIRED cli_tiles RESOURCE_LOCK npm_web)
  add_test(NAME cli.export.colors.node
    COMMAND bash ${UM_WEB_TESTING_DIR}/run_web_checks.sh ${UM_WEB_NPM_PREFIX} ${_cli_dir}/export_colors)
  set_tests_properties(cli.export.colors.node PROPERTIES LABELS "cli;interop" SKIP_RETURN_CODE 77
    TIMEOUT 600 FIXTURES_REQUIRED cli_export_colors RESOURCE_LOCK npm_web)
  add_test(NAME cli.export.browser
    COMMAND bash ${UM_WEB_TESTING_DIR}/run_browser_check.sh ${UM_WEB_NPM_PREFIX}
      ${_cli_dir}/export_out ${_cli_dir}/export_browser.png)
  set_tests_properties(cli.export.browser PROPERTIES LABELS "cli;browser" SKIP_RETURN_CODE 77
    TIMEOUT 600 FIXTURES_REQUIRED cli_export RESOURCE_LOCK npm_web)
endif()

# Tiled pipeline (issue 17): 2 x 2 tiles of a shared scan; the merged mesh is checked by numpy.
if(EXISTS "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply")
  add_test(NAME cli.tiles.pipeline
    COMMAND ${CMAKE_COMMAND} "-DEXE=$<TARGET_FILE:urbanmesh>"
      "-DIN=${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply"
      "-DCHECK=${PROJECT_SOURCE_DIR}/Testing/Benchmarks/check_tiled_mesh.py" -DPYTHON=/usr/bin/python3
      -P "${CMAKE_CURRENT_SOURCE_DIR}/Testing/umCliTiles.cmake"
    WORKING_DIRECTORY "${_cli_dir}")
  set_tests_properties(cli.tiles.pipeline PROPERTIES LABELS cli TIMEOUT 300
    FIXTURES_SETUP cli_tiles_grid)
  # The district tileset (issue 18, item 3) of those 2 x 2 per-tile meshes, and the same from the
  # tiled pipeline itself; then the node checks and the browser check walking the tileset.
  umcli_test(NAME export.district REQUIRES cli_tiles_grid SETUP cli_district
    ARGS export --district tiles_out/scan_tiles district_out --draco --threads 2
    FILES district_out/tileset.json district_out/t1_0_0.glb district_out/t0_0_0.glb
      district_out/t0_1_1.glb
    MATCH "district: 4 tiles, 2 levels" "1 +0,0 +4 " "\\(Draco\\)")
  umcli_test(NAME pipeline.tiles.district SETUP cli_district_pipeline
    ARGS pipeline "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply" --tile-size 24
      --tile-margin 3 --depth 8 --keep 0.2 --trim 1 --threads 2 -o district_run/scan_decimated.ply
      --tiles district_run/web --tiles-draco --tiles-epsg 28992 --tiles-normals on
    FILES district_run/web/tileset.json district_run/web/t1_0_0.glb
    MATCH "== 3D Tiles, district" "district: 4 tiles, 2 levels" "EPSG:28992, on the globe"
      "\\(Draco\\), normals")
  umcli_test(NAME error.export.district.lod REQUIRES cli_tiles_grid EXPECT error
    ARGS export --district tiles_out/scan_tiles district_lod --lod 0.5
    ABSENT district_lod/tileset.json MATCH "--lod does not apply to a district")
  umcli_test(NAME export.district.free REQUIRES cli_tiles_grid
    ARGS export --district tiles_out/scan_tiles district_free --free-seams --threads 2
    FILES district_free/tileset.json district_free/t1_0_0.glb MATCH "0 seam vertices locked")
  umcli_test(NAME error.export.free_seams REQUIRES cli_tiles_grid EXPECT error
    ARGS export tiles_out/scan_tiles/tile_0_0.ply district_nofree --free-seams
    ABSENT district_nofree/tileset.json MATCH "--free-seams applies to a district tileset only")
  umcli_test(NAME error.export.district.folder EXPECT error
    ARGS export --district no-such-tiles district_none
    ABSENT district_none/tileset.json MATCH "'no-such-tiles' is not a folder")
  umcli_test(NAME error.pipeline.tiles.district EXPECT error
    ARGS pipeline "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply" --tile-size 24
      -o district_bad/scan_decimated.ply --tiles district_bad/web --tiles-lod 0.5
    ABSENT district_bad/web/tileset.json MATCH "--tiles-lod does not apply to a district")
  if(UM_WEB_TESTING_DIR)
    foreach(d district_out district_run/web)
      string(REPLACE "/" "_" _n "${d}")
      set(_fixture cli_district)
      if(d STREQUAL "district_run/web")
        set(_fixture cli_district_pipeline)
      endif()
      add_test(NAME cli.${_n}.node
        COMMAND bash ${UM_WEB_TESTING_DIR}/run_web_checks.sh ${UM_WEB_NPM_PREFIX} ${_cli_dir}/${d})
      set_tests_properties(cli.${_n}.node PROPERTIES LABELS "cli;interop" SKIP_RETURN_CODE 77
        TIMEOUT 600 FIXTURES_REQUIRED ${_fixture} RESOURCE_LOCK npm_web)
    endforeach()
    add_test(NAME cli.export.district.browser
      COMMAND bash ${UM_WEB_TESTING_DIR}/run_browser_check.sh ${UM_WEB_NPM_PREFIX}
        ${_cli_dir}/district_out ${_cli_dir}/district_browser.png --tileset)
    set_tests_properties(cli.export.district.browser PROPERTIES LABELS "cli;browser"
      SKIP_RETURN_CODE 77 TIMEOUT 600 FIXTURES_REQUIRED cli_district RESOURCE_LOCK npm_web)
  endif()
  # Tiles far smaller than the spacing: every tile has a handful of points; one error, no output.
  umcli_test(NAME tiles.tiny EXPECT error
    ARGS pipeline "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply" --tile-size 0.5
      --tile-margin 0.05 --depth 8 --merged -o tiles_tiny/out.ply
    ABSENT tiles_tiny/out.ply MATCH "no tile could be reconstructed")
  umcli_test(NAME tiles.band EXPECT error
    ARGS pipeline "${URBANMESH_SHARED_DIR}/data/city3d/ahn3_00303.ply" --tile-size 2 --depth 3
      --merged -o tiles_band/out.ply
    ABSENT tiles_band/out.ply MATCH "seam band .* does not fit")
  umcli_test(NAME tiles.missing EXPECT error
    ARGS pipeline no-such-scan.ply --tile-size 20 --merged -o tiles_missing/out.ply
    ABSENT tiles_missing/out.ply MATCH "does not exist")
endif()

# The format table against the readers, writers, help and errors (GoogleTest, label "cli").
if(URBANMESH_CORE_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(umCliFormatsTest Testing/umCliFormatsTest.cxx)
  target_link_libraries(umCliFormatsTest PRIVATE urbanmesh_cli GTest::gtest GTest::gtest_main)
  target_compile_definitions(umCliFormatsTest PRIVATE "URBANMESH_EXE=\"$<TARGET_FILE:urbanmesh>\""
    "URBANMESH_CLI_README=\"${CMAKE_CURRENT_SOURCE_DIR}/README.md\"")
  add_dependencies(umCliFormatsTest urbanmesh)
  vtk_module_autoinit(TARGETS umCliFormatsTest
    MODULES UrbanMesh::Filters VTK::CommonCore VTK::IOPLY VTK::IOXML VTK::IOGeometry VTK::IOLegacy)
  gtest_discover_tests(umCliFormatsTest DISCOVERY_MODE PRE_TEST TEST_PREFIX "cli."
    WORKING_DIRECTORY "${_cli_dir}" PROPERTIES LABELS cli)
  # The PLY walk and the VTP guard on hand-made good and bad files.
  add_executable(umCliPlyCheckTest Testing/umCliPlyCheckTest.cxx)
  target_link_libraries(umCliPlyCheckTest PRIVATE urbanmesh_cli GTest::gtest GTest::gtest_main)
  vtk_module_autoinit(TARGETS umCliPlyCheckTest
    MODULES UrbanMesh::Filters VTK::CommonCore VTK::IOPLY VTK::IOXML VTK::IOGeometry VTK::IOLegacy)
  gtest_discover_tests(umCliPlyCheckTest DISCOVERY_MODE PRE_TEST TEST_PREFIX "cli."
    WORKING_DIRECTORY "${_cli_dir}" PROPERTIES LABELS cli)
endif()
