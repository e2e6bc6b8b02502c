// vtkUrbanMeshLASReader: a file written by the core writer in RD New coordinates comes back with
// its points (recentred float32 + Offset, or absolute doubles), every attribute array, the CRS,
// the class and bounds filters, also from LAZ; bad files give one error and an empty output.
#include "vtkUrbanMeshLASReader.h"

#include "UrbanMeshTestUtilities.h"
#include "umLas.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkStringArray.h"

#include <cmath>
#include <cstdio>
#include <fstream>

namespace
{
int failures = 0;
void Check(bool ok, const std::string& what)
{
  if (!ok)
  {
    std::cerr << "FAILED: " << what << "\n";
    ++failures;
  }
}

um::las::PointCloud MakeCloud(std::size_t n)
{
  um::las::PointCloud pc;
  for (std::size_t i = 0; i < n; ++i)
  {
    pc.xyz.push_back(85000.0 + 0.001 * double((i * 7919) % 50000));
    pc.xyz.push_back(446000.0 + 0.001 * double((i * 104729) % 50000));
    pc.xyz.push_back(2.0 + 0.001 * double((i * 31) % 20000));
    pc.classification.push_back(std::uint8_t(i % 3 == 0 ? 6 : i % 3 == 1 ? 2 : 1));
    pc.intensity.push_back(std::uint16_t(i * 11));
    pc.returnNumber.push_back(std::uint8_t(1 + i % 2));
    pc.numberOfReturns.push_back(2);
    pc.gpsTime.push_back(5.0e5 + 0.25 * double(i));
    pc.rgb.push_back(std::uint16_t(i));
    pc.rgb.push_back(std::uint16_t(2 * i));
    pc.rgb.push_back(std::uint16_t(3 * i));
  }
  return pc;
}
}

int TestLASReader(int, char*[])
{
  const std::string dir = std::getenv("TMPDIR") ? std::getenv("TMPDIR") : "/tmp";
  const std::string path = dir + "/TestLASReader.las";
  const std::size_t n = 3000;
  const um::las::PointCloud cloud = MakeCloud(n);
  um::las::WriteOptions wo;
  wo.crs = "EPSG:28992+5709";
  um::las::writeLas(path, cloud, wo);

  Check(vtkUrbanMeshLASReader::CanReadFile(path.c_str()), "CanReadFile");

  vtkNew<vtkUrbanMeshLASReader> reader;
  vtkNew<urbanmesh_test::ErrorCounter> errors;
  errors->Watch(reader);
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* out = reader->GetOutput();
  Check(errors->Errors == 0, "no error on a good file");
  Check(out->GetNumberOfPoints() == vtkIdType(n), "all points read");
  Check(out->GetNumberOfVerts() == vtkIdType(n), "one vertex cell per point");
  Check(out->GetPoints()->GetDataType() == VTK_FLOAT, "recentred points are float");
  const double* origin = reader->GetOffset();
  for (int a = 0; a < 3; ++a)
  {
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < n; ++i)
    {
      lo = std::min(lo, cloud.xyz[3 * i + a]);
      hi = std::max(hi, cloud.xyz[3 * i + a]);
    }
    Check(origin[a] == std::round(0.5 * (lo + hi)), "origin: the rounded bounds centre");
  }
  Check(origin[0] > 85000.0 && origin[1] > 446000.0, "origin in RD New");
  vtkDataArray* offsetArray =
    vtkDataArray::SafeDownCast(out->GetFieldData()->GetAbstractArray("Offset"));
  Check(offsetArray && offsetArray->GetTuple3(0)[1] == origin[1], "Offset field data");
  auto* crs = vtkStringArray::SafeDownCast(out->GetFieldData()->GetAbstractArray("CRS"));
  Check(crs && crs->GetValue(0) == "EPSG:28992+5709", "CRS field data");
  Check(std::string(reader->GetCRS()) == "EPSG:28992+5709", "GetCRS");
  Check(reader->GetPointFormat() == 3, "format 3 chosen for GPS + RGB");
  double worst = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    double p[3];
    out->GetPoint(vtkIdType(i), p);
    for (int a = 0; a < 3; ++a)
    {
      worst = std::max(worst, std::abs(p[a] + origin[a] - cloud.xyz[3 * i + a]));
    }
  }
  // float32 of values below 50 m: a few micrometres, well under the 1 mm scale step
  Check(worst < 1e-5,
    "recentred points + Offset give the coordinates (error " + std::to_string(worst) + ")");
  vtkPointData* pd = out->GetPointData();
  const char* names[] = { "Classification", "Intensity", "ReturnNumber", "NumberOfReturns",
    "GpsTime", "RGB" };
  for (const char* name : names)
  {
    Check(pd->GetArray(name) != nullptr, std::string("array ") + name);
  }
  if (failures)
  {
    return EXIT_FAILURE;
  }
  for (std::size_t i = 0; i < n; i += 7)
  {
    const vtkIdType id = vtkIdType(i);
    Check(pd->GetArray("Classification")->GetTuple1(id) == cloud.classification[i], "class");
    Check(pd->GetArray("Intensity")->GetTuple1(id) == cloud.intensity[i], "intensity");
    Check(pd->GetArray("ReturnNumber")->GetTuple1(id) == cloud.returnNumber[i], "return");
    Check(pd->GetArray("NumberOfReturns")->GetTuple1(id) == 2, "returns");
    Check(pd->GetArray("GpsTime")->GetTuple1(id) == cloud.gpsTime[i], "gps time");
    Check(pd->GetArray("RGB")->GetComponent(id, 2) == cloud.rgb[3 * i + 2], "blue");
  }

  // Absolute doubles.
  reader->RecentreOff();
  reader->Update();
  out = reader->GetOutput();
  Check(out->GetPoints()->GetDataType() == VTK_DOUBLE, "absolute points are double");
  Check(std::abs(out->GetPoint(5)[0] - cloud.xyz[15]) < 1e-9, "absolute coordinate");
  Check(reader->GetOffset()[0] == 0.0, "no offset without Recentre");

  // Filters while streaming.
  reader->SetClasses("6");
  reader->Update();
  Check(reader->GetOutput()->GetNumberOfPoints() == vtkIdType(n / 3), "class 6: a third");
  {
    // Filtered, the arrays were allocated for every record and shrunk: sizes and values agree.
    vtkPolyData* six = reader->GetOutput();
    vtkPointData* spd = six->GetPointData();
    bool ok = six->GetNumberOfVerts() == six->GetNumberOfPoints();
    for (int k = 0; k < spd->GetNumberOfArrays(); ++k)
    {
      ok = ok && spd->GetArray(k)->GetNumberOfTuples() == six->GetNumberOfPoints();
    }
    for (vtkIdType i = 0; i < six->GetNumberOfPoints(); ++i)
    {
      const std::size_t src = 3 * std::size_t(i); // every third point of the cloud is class 6
      ok = ok && spd->GetArray("Classification")->GetTuple1(i) == 6 &&
        spd->GetArray("GpsTime")->GetTuple1(i) == cloud.gpsTime[src] &&
        std::abs(six->GetPoint(i)[2] - cloud.xyz[3 * src + 2]) < 1e-9;
    }
    Check(ok, "class 6: arrays of the kept points");
  }
  reader->SetClasses("2, 6");
  reader->Update();
  Check(reader->GetOutput()->GetNumberOfPoints() == vtkIdType(2 * n / 3), "classes 2 and 6");
  reader->SetClasses("");
  reader->UseBoundsOn();
  reader->SetBounds(85000, 85025, 446000, 446050, -100, 100);
  reader->Update();
  const vtkIdType inBox = reader->GetOutput()->GetNumberOfPoints();
  std::size_t expected = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    expected += cloud.xyz[3 * i] <= 85025.0;
  }
  Check(inBox == vtkIdType(expected) && inBox > 0 && inBox < vtkIdType(n), "bounds filter");
  reader->UseBoundsOff();

  // Bad input: one error, empty output.
  errors->Reset();
  reader->SetClasses("6,x");
  reader->Update();
  Check(errors->Errors == 1 && errors->Last.find("'x'") != std::string::npos, "bad Classes");
  reader->SetClasses(nullptr);
  const std::string bad = dir + "/TestLASReader-bad.las";
  {
    std::ofstream f(bad, std::ios::binary);
    f << "LASF but nothing more";
  }
  errors->Reset();
  reader->SetFileName(bad.c_str());
  reader->Update();
  Check(errors->Errors == 1 && errors->Last.find("truncated") != std::string::npos,
    "truncated file: " + errors->Last);
  Check(reader->GetOutput()->GetNumberOfPoints() == 0, "no half output");

  // LAZ: the same cloud compressed reads to the same arrays; a LAZ mark without LASzip data
  // gives one error.
  const std::string laz = dir + "/TestLASReader.laz";
  um::las::writeLas(laz, cloud, wo);
  errors->Reset();
  reader->SetFileName(laz.c_str());
  reader->SetClasses("6");
  reader->Update();
  {
    vtkPolyData* six = reader->GetOutput();
    vtkPointData* spd = six->GetPointData();
    bool ok = errors->Errors == 0 && six->GetNumberOfPoints() == vtkIdType(n / 3);
    for (vtkIdType i = 0; ok && i < six->GetNumberOfPoints(); ++i)
    {
      const std::size_t src = 3 * std::size_t(i);
      ok = spd->GetArray("GpsTime")->GetTuple1(i) == cloud.gpsTime[src] &&
        spd->GetArray("RGB")->GetComponent(i, 1) == cloud.rgb[3 * src + 1] &&
        std::abs(six->GetPoint(i)[0] - cloud.xyz[3 * src]) < 1e-9;
    }
    Check(ok, "LAZ, class 6: the points and arrays of the LAS");
  }
  reader->SetClasses(nullptr);
  std::ifstream src(path, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
  bytes[104] = char(bytes[104] | 0x80);
  const std::string marked = dir + "/TestLASReader-marked.laz";
  std::ofstream(marked, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  errors->Reset();
  reader->SetFileName(marked.c_str());
  reader->Update();
  Check(errors->Errors == 1 && errors->Last.find("no LASzip VLR") != std::string::npos &&
      reader->GetOutput()->GetNumberOfPoints() == 0,
    "LAZ mark without LASzip VLR: " + errors->Last);

  errors->Reset();
  reader->SetFileName((dir + "/does-not-exist.las").c_str());
  reader->Update();
  Check(
    errors->Errors == 1 && errors->Last.find("cannot open") != std::string::npos, "missing file");

  std::remove(path.c_str());
  std::remove(bad.c_str());
  std::remove(laz.c_str());
  std::remove(marked.c_str());
  return failures ? EXIT_FAILURE : EXIT_SUCCESS;
}
