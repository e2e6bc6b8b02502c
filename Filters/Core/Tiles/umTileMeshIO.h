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

/// Reads a mesh in the layout PlyStreamWriter writes (binary little-endian,
/// double x y z only, uchar-int triangle lists), so that a merged district keeps
/// its double coordinates (vtkPLYReader makes float points).
/// @throws um::Error on another layout, a non-triangle face, an index out of
/// range or a truncated file
TriangleMesh readPly(const std::string& path);
} // namespace tiles
} // namespace um
