// The formats VTK reads and writes itself: OBJ, VTK XML polydata (.vtp), legacy VTK (.vtk).
#include "umCliFormats.h"
#include "umCliOptions.h"
#include "umCliPlyCheck.h"
#include "umCliVtkRun.h"

#include "vtkNew.h"
#include "vtkOBJReader.h"
#include "vtkOBJWriter.h"
#include "vtkPolyData.h"
#include "vtkPolyDataReader.h"
#include "vtkPolyDataWriter.h"
#include "vtkXMLPolyDataReader.h"
#include "vtkXMLPolyDataWriter.h"

namespace umCli
{
vtkSmartPointer<vtkPolyData> readObj(const std::string& path)
{
  vtkNew<vtkOBJReader> reader;
  return runReader(reader.Get(), path);
}

void writeObj(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool)
{
  vtkNew<vtkOBJWriter> writer;
  runWriter(writer.Get(), data, file, shownPath);
}

vtkSmartPointer<vtkPolyData> readVtp(const std::string& path)
{
  vtkNew<vtkXMLPolyDataReader> reader;
  if (!reader->CanReadFile(path.c_str()))
  {
    throw RunError("cannot read " + inQuotes(path) + ": not a VTK XML polydata (.vtp) file");
  }
  // vtkXMLPolyDataReader allocates the counts of the XML header before reading any data.
  const std::string problem = vtpProblem(path);
  if (!problem.empty())
  {
    throw RunError("cannot read " + inQuotes(path) + ": " + problem);
  }
  return runReader(reader.Get(), path);
}

void writeVtp(vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii)
{
  vtkNew<vtkXMLPolyDataWriter> writer;
  if (ascii)
  {
    writer->SetDataModeToAscii();
  }
  runWriter(writer.Get(), data, file, shownPath);
}

vtkSmartPointer<vtkPolyData> readLegacyVtk(const std::string& path)
{
  vtkNew<vtkPolyDataReader> reader;
  reader->SetFileName(path.c_str());
  if (!reader->IsFilePolyData())
  {
    throw RunError("cannot read " + inQuotes(path) + ": not a legacy VTK polydata file");
  }
  return runReader(reader.Get(), path);
}

void writeLegacyVtk(
  vtkPolyData* data, const std::string& file, const std::string& shownPath, bool ascii)
{
  vtkNew<vtkPolyDataWriter> writer;
  if (ascii)
  {
    writer->SetFileTypeToASCII();
  }
  else
  {
    writer->SetFileTypeToBinary();
  }
  runWriter(writer.Get(), data, file, shownPath);
}
} // namespace umCli
