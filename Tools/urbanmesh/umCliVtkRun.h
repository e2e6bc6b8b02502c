// Running a VTK reader or writer with the tool's error policy: VTK's messages are caught (see
// umCliProgress.h) and turned into one RunError line naming the file.
#pragma once

#include "umCliDiagnostics.h"
#include "umCliFormats.h"
#include "umCliOptions.h"

#include "vtkErrorCode.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

#include <string>

namespace umCli
{
/// Reads `path` with `reader`; returns a copy of its output independent of the reader.
template <class Reader>
vtkSmartPointer<vtkPolyData> runReader(Reader* reader, const std::string& path)
{
  watch(reader);
  clearErrors();
  reader->SetFileName(path.c_str());
  reader->Update();
  std::string error = lastError();
  if (error.empty())
  {
    // vtkPLY reports a truncated file only by generic warnings, and returns the points anyway.
    error = lastGenericWarning();
  }
  if (!error.empty())
  {
    throw RunError("cannot read " + inQuotes(path) + ": " + error);
  }
  if (reader->GetErrorCode() != vtkErrorCode::NoError)
  {
    throw RunError("cannot read " + inQuotes(path) + ": " +
      vtkErrorCode::GetStringFromErrorCode(reader->GetErrorCode()));
  }
  vtkPolyData* out = reader->GetOutput();
  if (!out)
  {
    throw RunError("cannot read " + inQuotes(path));
  }
  auto copy = vtkSmartPointer<vtkPolyData>::New();
  copy->ShallowCopy(out);
  return copy;
}

/// Writes `data` to `file` with `writer`; messages name `shownPath`.
template <class Writer>
void runWriter(
  Writer* writer, vtkPolyData* data, const std::string& file, const std::string& shownPath)
{
  watch(writer);
  clearErrors();
  writer->SetInputData(data);
  writer->SetFileName(file.c_str());
  const int ok = writer->Write();
  const std::string error = lastError();
  if (!ok || !error.empty() || writer->GetErrorCode() != vtkErrorCode::NoError)
  {
    std::string why = error;
    if (why.empty() && writer->GetErrorCode() != vtkErrorCode::NoError)
    {
      why = vtkErrorCode::GetStringFromErrorCode(writer->GetErrorCode());
    }
    throw RunError("cannot write " + inQuotes(shownPath) + (why.empty() ? "" : ": " + why));
  }
}
} // namespace umCli
