// Disk formats of the tiled pipeline: the scratch file of one processed tile
// piece, and a binary PLY written incrementally (vertices and faces streamed to
// two temporaries, joined under the header at the end, renamed into place: a
// failed run leaves no half-written mesh).
#pragma once

#include "umTypes.h"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace um
{
namespace tiles
{
/// A processed tile piece: global (double) positions, faces and one int32 tag
/// per vertex.
struct Piece
{
  TriangleMesh mesh;
  std::vector<std::int32_t> tag;
};

/// Writes / reads a piece (host byte order); throws um::Error on failure.
void writePiece(const std::string& path, const Piece& piece);
Piece readPiece(const std::string& path);

/// Writes a binary little-endian PLY (double x, y, z; uchar-int face lists)
/// without holding it.
class PlyStreamWriter
{
public:
  /// Opens `path`.vertices.part and `path`.faces.part; throws um::Error.
  explicit PlyStreamWriter(const std::string& path);
  ~PlyStreamWriter(); ///< removes the temporaries (and nothing else) if
                      ///< finish() was not called
  PlyStreamWriter(const PlyStreamWriter&) = delete;
  PlyStreamWriter& operator=(const PlyStreamWriter&) = delete;

  /// @return the index of the vertex
  std::int64_t addVertex(const Vec3& p);
  void addFace(std::int64_t a, std::int64_t b, std::int64_t c);
  std::int64_t vertices() const { return this->NumVertices; }
  std::int64_t faces() const { return this->NumFaces; }
  /// Writes `path` (through `path`.part and a rename); throws um::Error.
  void finish();

private:
  std::string Path;
  std::FILE* V = nullptr;
  std::FILE* F = nullptr;
  std::int64_t NumVertices = 0, NumFaces = 0;
  bool Done = false;
};

/// Writes a whole mesh as binary PLY (doubles), atomically.
void writePly(const std::string& path, const TriangleMesh& mesh);

/// Options of readPly().
struct PlyReadOptions
{
  /// false: a face of more than three corners is an error (the tiled pipeline writes triangles
  /// only); true: it is fanned from its first corner.
  bool triangulate = false;
  /// true: a vertex with a NaN or infinite coordinate is an error.
  bool requireFinite = false;
};

/// Reads a binary little-endian PLY mesh keeping double coordinates (vtkPLYReader makes float
/// points, which loses centimetres at UTM/RD magnitudes): the merged mesh and per-tile meshes
/// of the tiled pipeline (PlyStreamWriter), and any other binary little-endian layout: vertex x,
/// y, z of any PLY scalar type in any order with other properties, faces from a vertex_indices
/// (or vertex_index) list of any types; other elements and properties are skipped.
/// @throws um::Error on ascii or big-endian files, an unknown type, a vertex element without
///         x y z, a non-triangle face (unless options.triangulate), an index out of range, a
///         non-finite vertex (with options.requireFinite), more than 2^31 - 1 of an element, or a
///         truncated file
TriangleMesh readPly(const std::string& path, const PlyReadOptions& options = PlyReadOptions());
} // namespace tiles
} // namespace um
