#include "umCliTextTokens.h"

#include "vtkPoints.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace umCli
{
LineReader::LineReader(const std::string& path)
  : File(std::fopen(path.c_str(), "rb"))
{
  this->Buffer.resize(1 << 22);
}

LineReader::~LineReader()
{
  if (this->File)
  {
    std::fclose(this->File);
  }
}

bool LineReader::next(const char*& begin, const char*& end)
{
  while (true)
  {
    const char* data = this->Buffer.data();
    const void* nl = std::memchr(data + this->Pos, '\n', this->Size - this->Pos);
    if (nl)
    {
      begin = data + this->Pos;
      end = static_cast<const char*>(nl);
      this->Pos = static_cast<std::size_t>(end - data) + 1;
      ++this->Line;
      if (end > begin && end[-1] == '\r')
      {
        --end;
      }
      return true;
    }
    if (this->Eof)
    {
      if (this->Pos < this->Size)
      {
        begin = data + this->Pos;
        end = data + this->Size;
        this->Pos = this->Size;
        ++this->Line;
        if (end > begin && end[-1] == '\r')
        {
          --end;
        }
        return true;
      }
      return false;
    }
    // Move the partial line to the front and read more.
    const std::size_t rest = this->Size - this->Pos;
    std::memmove(this->Buffer.data(), data + this->Pos, rest);
    this->Size = rest;
    this->Pos = 0;
    if (this->Size == this->Buffer.size())
    {
      this->Buffer.resize(this->Buffer.size() * 2);
    }
    const std::size_t got =
      std::fread(this->Buffer.data() + this->Size, 1, this->Buffer.size() - this->Size, this->File);
    this->Size += got;
    if (got == 0)
    {
      this->Eof = true;
    }
  }
}

bool parseNumbers(const char* begin, const char* end, std::vector<double>& out)
{
  out.clear();
  const char* p = begin;
  while (p < end)
  {
    while (p < end && (*p == ' ' || *p == '\t' || *p == ',' || *p == ';'))
    {
      ++p;
    }
    if (p >= end || *p == '#')
    {
      break;
    }
    if (*p == '+')
    {
      ++p;
    }
    double v = 0;
    auto r = std::from_chars(p, end, v);
    if (r.ec == std::errc::result_out_of_range)
    {
      v = std::numeric_limits<double>::quiet_NaN();
    }
    else if (r.ec != std::errc())
    {
      return false;
    }
    out.push_back(v);
    p = r.ptr;
    if (p < end && !(*p == ' ' || *p == '\t' || *p == ',' || *p == ';' || *p == '#'))
    {
      return false;
    }
  }
  return true;
}

bool blank(const char* begin, const char* end)
{
  for (const char* p = begin; p < end; ++p)
  {
    if (*p == '#')
    {
      return true;
    }
    if (!std::isspace(static_cast<unsigned char>(*p)))
    {
      return false;
    }
  }
  return true;
}

vtkSmartPointer<vtkPoints> makePoints(const std::vector<double>& xyz)
{
  double largest = 0;
  for (double v : xyz)
  {
    if (std::isfinite(v))
    {
      largest = std::max(largest, std::abs(v));
    }
  }
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataType(largest > 1e5 ? VTK_DOUBLE : VTK_FLOAT);
  const vtkIdType n = static_cast<vtkIdType>(xyz.size() / 3);
  points->SetNumberOfPoints(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->SetPoint(i, xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
  }
  return points;
}
} // namespace umCli
