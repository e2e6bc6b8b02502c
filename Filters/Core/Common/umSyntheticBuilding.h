// A synthetic building scan made in code: the project's default input and a test fixture whose
// sharp edges and corners are known.
#pragma once

#include "umTypes.h"

#include <cstdint>
#include <vector>

namespace um
{
/// Shape of the synthetic building (metres).
struct BuildingShape
{
  double width = 12.0;     ///< along x
  double depth = 8.0;      ///< along y
  double wallHeight = 6.0; ///< eaves height
  double roofHeight = 3.0; ///< ridge above the eaves (gable roof, ridge along x)
  int windowColumns = 4;   ///< windows per long wall and storey
  int windowRows = 2;      ///< storeys of windows
  double windowWidth = 1.2;
  double windowHeight = 1.4;
  double recess = 0.25; ///< depth of the window recess into the wall
  bool floor = false;   ///< close the building with a floor face at z = 0
};

/// The building's surface as a triangle mesh (walls with recessed windows on both long walls, two
/// gable walls, a two-sided pitched roof, a floor only if shape.floor). Outward-facing triangles.
TriangleMesh makeSyntheticBuilding(const BuildingShape& shape = BuildingShape());

/// A scan of a surface: points and unit normals.
struct PointCloud
{
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
};

/// Area-uniform samples of `mesh`, about one per spacing^2, with Gaussian noise of standard
/// deviation `noise` along the normal; deterministic for a seed.
/// @param mesh    the surface to sample (its triangles' orientation gives the normals)
/// @param spacing mean distance between samples
/// @param noise   standard deviation of the normal noise (0: exact)
/// @param seed    random seed
PointCloud sampleSurface(
  const TriangleMesh& mesh, double spacing, double noise, std::uint64_t seed);

/// The window openings as [start, end] intervals: along x (the columns, the same on both long
/// walls; `windowColumns` windows evenly spread over the width) and along z (the rows).
std::vector<std::array<double, 2>> windowColumnSpans(const BuildingShape& shape);
std::vector<std::array<double, 2>> windowRowSpans(const BuildingShape& shape);

/// The sharp edges of the building made by makeSyntheticBuilding, as segments (pairs of points):
/// the ground truth of feature tests.
std::vector<std::array<Vec3, 2>> syntheticBuildingEdges(
  const BuildingShape& shape = BuildingShape());
} // namespace um
