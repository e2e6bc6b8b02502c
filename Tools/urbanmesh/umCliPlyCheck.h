// Validation of PLY and VTK XML polydata files before VTK's readers see them. vtkPLYReader trusts
// its input (a missing element, an index past the points, a short line or a list count past the
// file make it crash, abort or print to stderr) and vtkXMLPolyDataReader allocates whatever
// counts the XML header announces, so the tool checks the files first and refuses bad ones with
// one line.
#pragma once

#include <string>

namespace umCli
{
/// Walks a whole PLY file the way vtkPLYReader will read it.
///
/// Checked: the header grammar ("ply", "format ascii|binary_little_endian|binary_big_endian 1.0",
/// comment/obj_info, element NAME COUNT, property TYPE NAME, property list CTYPE ITYPE NAME,
/// end_header; known types, no duplicate element or property, lines under 4,000 characters as
/// vtkPLY reads lines into a 4,096-byte buffer), a `vertex` element with scalar x, y, z, the
/// no other element with records before the last of `vertex` and `face` (vtkPLYReader does not
/// skip them), the properties vtkPLYReader reads with the kind it expects (scalars, or the face's
/// `vertex_indices` list), every record of every element to the end of the file (binary: exact
/// sizes with the list counts; ASCII: one line a record, every token a number of the property's
/// kind, the right number of tokens), face lists of 3..255 vertices (vtkPLYReader holds 255) with
/// every index in [0, vertex count), and nothing but whitespace after the last record.
/// @param path the file
/// @return empty if vtkPLYReader can read the file, else one line saying where and what is wrong
/// \bug A face's `texcoord` list must hold 2 values per vertex; PLY files with other layouts of
///   texture coordinates per face are refused.
std::string plyProblem(const std::string& path);

/// Cheap guard on a VTK XML polydata file: every NumberOfPoints/Verts/Lines/Strips/Polys of its
/// Piece elements must be a non-negative integer below 2^31 whose data can fit in the file
/// (generous: one byte a point or cell, or 1/258 of a byte a cell when the file is compressed,
/// above zlib's 1032:1 ratio for 4-byte offsets).
/// @param path the file
/// @return empty if the counts are plausible, else one line naming the piece and the attribute
/// \bug It checks counts only; the arrays themselves are vtkXMLPolyDataReader's business.
std::string vtpProblem(const std::string& path);
} // namespace umCli
