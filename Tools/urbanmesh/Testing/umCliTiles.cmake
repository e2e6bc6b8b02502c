# cli.tiles.*: `urbanmesh pipeline --tile-size` on a shared scan cut into 2 x 2 tiles, then the
# merged mesh checked by Testing/Benchmarks/check_tiled_mesh.py (numpy, independent of the C++):
# no boundary edge along a seam, no duplicate vertex, the global face budget within 1%.
# -DEXE=urbanmesh -DIN=scan.ply -DCHECK=check_tiled_mesh.py -DPYTHON=/usr/bin/python3
set(out tiles_out/scan_decimated.ply)
file(REMOVE_RECURSE tiles_out)
execute_process(COMMAND "${EXE}" pipeline "${IN}" --tile-size 24 --tile-margin 3 --depth 8
    --keep 0.2 --trim 1 --threads 2 --merged -o ${out}
  RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE err)
message("${log}${err}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "urbanmesh pipeline --tile-size failed (${rc})")
endif()
if(NOT log MATCHES "tiling: origin ([-0-9.]+) ([-0-9.]+) size ([0-9.]+) margin [0-9.]+ nx ([0-9]+) ny ([0-9]+)")
  message(FATAL_ERROR "no tiling line in the output")
endif()
set(ox ${CMAKE_MATCH_1})
set(oy ${CMAKE_MATCH_2})
set(size ${CMAKE_MATCH_3})
set(nx ${CMAKE_MATCH_4})
set(ny ${CMAKE_MATCH_5})
if(NOT nx EQUAL 2 OR NOT ny EQUAL 2)
  message(FATAL_ERROR "expected 2 x 2 tiles, got ${nx} x ${ny}")
endif()
if(NOT log MATCHES "\\(target ([0-9,]+)\\)")
  message(FATAL_ERROR "no target line in the output")
endif()
string(REPLACE "," "" target "${CMAKE_MATCH_1}")
foreach(t 0_0 1_0 0_1 1_1)
  if(NOT EXISTS tiles_out/scan_tiles/tile_${t}.ply)
    message(FATAL_ERROR "per-tile mesh tile_${t}.ply missing")
  endif()
endforeach()
execute_process(COMMAND "${PYTHON}" "${CHECK}" ${out} --origin ${ox} ${oy} --size ${size}
    --nx ${nx} --ny ${ny} --max-seam-boundary 0 --max-duplicates 0 --expect-faces ${target}
    --budget-tol 0.01
  RESULT_VARIABLE rc OUTPUT_VARIABLE clog ERROR_VARIABLE cerr)
message("${clog}${cerr}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the merged mesh failed the seam check")
endif()
