# um_tiles: the out-of-core tiled pipeline's core (tiling, streaming split, exact crop, seam zip,
# streamed PLY). VTK-free; the per-tile stages themselves are the other core modules.
add_library(um_tiles STATIC
  umTiling.cxx umTiling.h
  umTileSplit.cxx umTileSplit.h
  umTileCrop.cxx umTileCrop.h
  umTileSeam.cxx umTileSeam.h
  umTileMeshIO.cxx umTileMeshIO.h)
target_include_directories(um_tiles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(um_tiles PUBLIC um_common um_las)

um_add_gtest(um_tiles_tests
  SOURCES Testing/TestTiling.cxx Testing/TestTileCrop.cxx Testing/TestTileSeam.cxx
    Testing/TestTileMeshIO.cxx
    Testing/TestPoissonLattice.cxx
  LIBS um_tiles um_decimate um_poisson)

# The pipeline driver (Poisson, features, decimation per tile, seam pass) and its executable.
add_library(um_tiled_pipeline STATIC umTiledPipeline.cxx umTiledPipeline.h
  umTiledPipelineStages.cxx umTiledPipelineStages.h umTiledSeamPass.cxx
  umTileBytes.cxx umTileBytes.h)
target_include_directories(um_tiled_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(um_tiled_pipeline PUBLIC um_tiles um_poisson um_features um_decimate)
add_executable(um_tiles_pipeline Bench/umTilesPipeline.cxx)
target_link_libraries(um_tiles_pipeline PRIVATE um_tiled_pipeline)

um_add_gtest(um_tiled_pipeline_tests
  SOURCES Testing/TestTiledPipeline.cxx Testing/TestTiledPipelineStages.cxx
  LIBS um_tiled_pipeline um_synthetic)
