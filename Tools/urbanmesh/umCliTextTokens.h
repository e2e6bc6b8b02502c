// Reading numbers out of text files, shared by the text point-cloud readers and the OFF reader:
// a buffered line reader, a strict tokenizer and the points array they fill.
#pragma once

#include "vtkSmartPointer.h"

#include <cstdio>
#include <string>
#include <vector>

class vtkPoints;

namespace umCli
{
/// Reads a text file in large chunks and hands out its lines without the newline ("\r\n" too).
class LineReader
{
public:
  explicit LineReader(const std::string& path);
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  bool ok() const { return this->File != nullptr; }
  /// 1-based number of the line last returned by next().
  long long lineNumber() const { return this->Line; }
  /// Next line as [begin, end); false at the end of the file.
  bool next(const char*& begin, const char*& end);

private:
  std::FILE* File;
  std::vector<char> Buffer;
  std::size_t Size = 0;
  std::size_t Pos = 0;
  bool Eof = false;
  long long Line = 0;
};

/// Splits [begin, end) into numbers separated by spaces, tabs, commas or semicolons; a '#'
/// starts a comment. A number out of double's range becomes NaN. Returns false on a token that
/// is not a number.
bool parseNumbers(const char* begin, const char* end, std::vector<double>& out);

/// True when [begin, end) holds only whitespace or a comment.
bool blank(const char* begin, const char* end);

/// Points from x y z triples: float, or double when a coordinate is farther than 1e5 from the
/// origin (UTM coordinates lose centimetres in float).
vtkSmartPointer<vtkPoints> makePoints(const std::vector<double>& xyz);
} // namespace umCli
