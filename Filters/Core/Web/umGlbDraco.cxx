// The Draco half of the glb writer (KHR_draco_mesh_compression), compiled with or without Draco.
#include "umGlbInternal.h"

#include <algorithm>
#include <cmath>

#ifdef UM_WEB_HAVE_DRACO
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>
#endif

namespace um
{
bool glbHasDraco()
{
#ifdef UM_WEB_HAVE_DRACO
  return true;
#else
  return false;
#endif
}

namespace glb
{
#ifdef UM_WEB_HAVE_DRACO
namespace
{
int addAttribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, int components,
  draco::DataType dataType, bool normalized, const void* values, std::size_t valueBytes)
{
  draco::GeometryAttribute ga;
  ga.Init(type, nullptr, static_cast<std::int8_t>(components), dataType, normalized,
    static_cast<std::int64_t>(valueBytes), 0);
  const int id = mesh.AddAttribute(ga, true, static_cast<std::uint32_t>(mesh.num_points()));
  draco::PointAttribute* att = mesh.attribute(id);
  const auto* bytes = static_cast<const std::uint8_t*>(values);
  for (std::uint32_t i = 0; i < mesh.num_points(); ++i)
  {
    att->SetAttributeValue(draco::AttributeValueIndex(i), bytes + i * valueBytes);
  }
  return static_cast<int>(att->unique_id());
}
} // namespace

DracoData encodeDraco(const LocalData& data, const GlbOptions& options)
{
  const std::size_t n = data.positions.size() / 3;
  draco::Mesh mesh;
  mesh.set_num_points(static_cast<std::uint32_t>(n));
  DracoData out;
  out.positionId = addAttribute(mesh, draco::GeometryAttribute::POSITION, 3, draco::DT_FLOAT32,
    false, data.positions.data(), 3 * sizeof(float));
  if (!data.normals.empty())
  {
    out.normalId = addAttribute(mesh, draco::GeometryAttribute::NORMAL, 3, draco::DT_FLOAT32, false,
      data.normals.data(), 3 * sizeof(float));
  }
  if (!data.colors.empty())
  {
    out.colorId = addAttribute(
      mesh, draco::GeometryAttribute::COLOR, 3, draco::DT_UINT8, true, data.colors.data(), 3);
  }
  mesh.SetNumFaces(data.indices.size() / 3);
  for (std::size_t f = 0; f < data.indices.size() / 3; ++f)
  {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k)
    {
      face[k] = draco::PointIndex(data.indices[3 * f + k]);
    }
    mesh.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(f)), face);
  }

  // Draco quantises the three axes on one cubic grid: the distance error is at most
  // sqrt(3) * step/2. The step is set to exactly what the tolerance allows (explicit origin and
  // range) instead of range/(2^bits-1) for the next whole number of bits, which would waste up
  // to one bit per coordinate (on average ~0.3 bit: 2-3% of a coarse level's bytes). The
  // float32 rounding of the positions themselves (half an ulp per axis at the largest local
  // coordinate) is taken off the tolerance first, so the bound holds for the decoded floats.
  float lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
  for (std::size_t i = 0; i < n; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], data.positions[3 * i + k]);
      hi[k] = std::max(hi[k], data.positions[3 * i + k]);
    }
  }
  const double range = std::max({ hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-9f });
  double largest = 0;
  for (int k = 0; k < 3; ++k)
  {
    largest = std::max({ largest, std::abs(double(lo[k])), std::abs(double(hi[k])) });
  }
  // Rounding to float32 (stored positions) and back from the grid (decoder): 2 half-ulps a axis.
  const double floatSlack = std::sqrt(3.0) * 2 * largest * std::ldexp(1.0, -24);
  const double tolerance =
    std::max(options.positionTolerance - floatSlack, 0.5 * options.positionTolerance);
  double step = std::max(2 * tolerance / std::sqrt(3.0), 1e-12);
  int bits = static_cast<int>(std::ceil(std::log2(range / step + 1)));
  if (bits < 8 || bits > 30)
  {
    bits = std::clamp(bits, 8, 30);
    step = range / static_cast<double>((1u << bits) - 1);
  }
  out.positionBits = bits;
  out.positionStep = step;
  // The grid's range, in float, must cover the data: rounded up by one float step.
  const float gridRange =
    std::nextafter(static_cast<float>(step * static_cast<double>((1u << bits) - 1)), INFINITY);
  out.positionStep = gridRange / static_cast<double>((1u << bits) - 1);

  draco::Encoder encoder;
  encoder.SetAttributeExplicitQuantization(
    draco::GeometryAttribute::POSITION, bits, 3, lo, gridRange);
  encoder.SetAttributeQuantization(
    draco::GeometryAttribute::NORMAL, std::clamp(options.dracoNormalBits, 4, 16));
  const int speed = std::clamp(options.dracoSpeed, 0, 10);
  encoder.SetSpeedOptions(speed, speed);
  encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeMeshToBuffer(mesh, &buffer);
  if (!status.ok())
  {
    throw Error(std::string("Draco encoding failed: ") + status.error_msg());
  }
  out.bytes.assign(buffer.data(), buffer.data() + buffer.size());

  // The accessors must give the decoded counts (Edgebreaker may split non-manifold vertices)
  // and the decoded bounds.
  draco::DecoderBuffer in;
  in.Init(reinterpret_cast<const char*>(out.bytes.data()), out.bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok())
  {
    throw Error(
      std::string("Draco could not decode its own output: ") + decoded.status().error_msg());
  }
  const std::unique_ptr<draco::Mesh>& dm = decoded.value();
  out.points = dm->num_points();
  out.triangles = dm->num_faces();
  const draco::PointAttribute* pos = dm->GetAttributeByUniqueId(out.positionId);
  if (!pos)
  {
    throw Error("Draco output lost the position attribute");
  }
  out.min = { INFINITY, INFINITY, INFINITY };
  out.max = { -INFINITY, -INFINITY, -INFINITY };
  for (std::uint32_t i = 0; i < dm->num_points(); ++i)
  {
    std::array<float, 3> p;
    pos->GetMappedValue(draco::PointIndex(i), p.data());
    for (int k = 0; k < 3; ++k)
    {
      out.min[k] = std::min(out.min[k], p[k]);
      out.max[k] = std::max(out.max[k], p[k]);
    }
  }
  return out;
}
#else
DracoData encodeDraco(const LocalData&, const GlbOptions&)
{
  throw Error("this UrbanMesh was built without Draco (install libdraco-dev and reconfigure)");
}
#endif
} // namespace glb
} // namespace um
