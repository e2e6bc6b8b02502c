// Robustness suite of the VTK-free cores: a fixed, seeded budget of random and mutated meshes and
// point clouds, with random options, through decimate(), reconstructScreenedPoisson(),
// estimateNormals()/orientNormals(), computeStructureTensorFeatures() and hausdorffDistance().
// A case passes when the call returns a result that keeps the function's contract, or throws
// um::Error; any other exception, a broken contract, a sanitizer report, a crash or a case that
// takes more than --time-limit seconds of CPU time (or five times that in wall time) fails. Cases
// that once failed come first (the regression list below and the meshes of --corpus DIR/*.off).
//
//   um_fuzz_cores [--cases N] [--seed S] [--only K] [--regression K] [--time-limit SEC]
//                 [--corpus DIR] [--kind decimate|poisson|normals|features|hausdorff] [--verbose]
//
// Case K of seed S is the same whatever N, so `--seed S --only K` replays one failing case.
#include "umDecimate.h"
#include "umGridMesh.h"
#include "umHausdorff.h"
#include "umNormalEstimation.h"
#include "umScreenedPoisson.h"
#include "umStructureTensorFeatures.h"
#include "umSyntheticBuilding.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <sys/time.h>
#include <unistd.h>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/common_interface_defs.h>
#endif

namespace
{
// ------------------------------------------------------------------ what is running (for reports)
char CurrentCase[512] = "none";

void SayCurrentCase()
{
  const char* head = "\nfuzz: failing case: ";
  (void)!write(2, head, std::strlen(head));
  (void)!write(2, CurrentCase, std::strlen(CurrentCase));
  (void)!write(2, "\n", 1);
}

// Two limits per case: CPU time (all threads; a quadratic path, a busy loop) and, five times
// longer, wall time (a deadlock uses no CPU). CPU time keeps the verdict independent of the
// load of a shared machine.
void OnAlarm(int sig)
{
  const char* msg = sig == SIGPROF
    ? "\nfuzz: CPU TIME LIMIT exceeded (a quadratic path or a busy loop?)"
    : "\nfuzz: WALL TIME LIMIT exceeded (a hang or a deadlock?)";
  (void)!write(2, msg, std::strlen(msg));
  SayCurrentCase();
  _exit(3);
}

// Adds what the current case holds to the name a crash or a limit prints.
void Describe(const std::string& what)
{
  const std::size_t n = std::strlen(CurrentCase);
  std::snprintf(CurrentCase + n, sizeof CurrentCase - n, ": %s", what.c_str());
}

void OnCrash(int sig)
{
  SayCurrentCase();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// ------------------------------------------------------------------------------- random numbers
struct Rng
{
  std::mt19937_64 G;
  explicit Rng(std::uint64_t seed)
    : G(seed)
  {
  }
  // Own mappings (not std::uniform_*_distribution), so a seed means the same case everywhere.
  double Uni(double a, double b) { return a + (b - a) * ((G() >> 11) * 0x1.0p-53); }
  long Int(long a, long b)
  {
    return a + static_cast<long>(G() % static_cast<std::uint64_t>(b - a + 1));
  }
  bool Coin(double p) { return Uni(0, 1) < p; }
  template <typename T>
  const T& Pick(const std::vector<T>& v)
  {
    return v[static_cast<std::size_t>(Int(0, static_cast<long>(v.size()) - 1))];
  }
};

std::uint64_t Mix(std::uint64_t a, std::uint64_t b)
{
  std::uint64_t z = a * 0x9E3779B97F4A7C15ull + b + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// ------------------------------------------------------------------------------ meshes and clouds
using um::TriangleMesh;
using um::Vec3;

TriangleMesh Grid(int nx, int ny, double noise, Rng& r)
{
  return um::makeGrid(nx, ny, [&](int i, int j) { return Vec3(i, j, noise * r.Uni(-1, 1)); });
}

// A closed sphere: an octahedron with every face cut into n*n triangles, pushed onto the sphere.
TriangleMesh Sphere(int n)
{
  const Vec3 c[6] = { { 1, 0, 0 }, { -1, 0, 0 }, { 0, 1, 0 }, { 0, -1, 0 }, { 0, 0, 1 },
    { 0, 0, -1 } };
  const int f[8][3] = { { 0, 2, 4 }, { 2, 1, 4 }, { 1, 3, 4 }, { 3, 0, 4 }, { 2, 0, 5 },
    { 1, 2, 5 }, { 3, 1, 5 }, { 0, 3, 5 } };
  TriangleMesh m;
  std::vector<std::pair<Vec3, std::int32_t>> seen; // exact positions shared along face borders
  auto vertex = [&](const Vec3& p)
  {
    const Vec3 q = p.normalized();
    for (const auto& s : seen)
      if ((s.first - q).squaredNorm() < 1e-20)
        return s.second;
    m.points.push_back(q);
    seen.emplace_back(q, static_cast<std::int32_t>(m.points.size() - 1));
    return seen.back().second;
  };
  for (const auto& t : f)
  {
    const Vec3 &a = c[t[0]], &b = c[t[1]], &d = c[t[2]];
    auto at = [&](int i, int j)
    { return vertex(a + (b - a) * (double(i) / n) + (d - a) * (double(j) / n)); };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i + j < n; ++i)
      {
        m.triangles.push_back({ at(i, j), at(i + 1, j), at(i, j + 1) });
        if (i + j + 1 < n)
          m.triangles.push_back({ at(i + 1, j), at(i + 1, j + 1), at(i, j + 1) });
      }
  }
  return m;
}

TriangleMesh Soup(int points, int triangles, Rng& r)
{
  TriangleMesh m;
  for (int i = 0; i < points; ++i)
    m.points.emplace_back(r.Uni(-1, 1), r.Uni(-1, 1), r.Uni(-1, 1));
  for (int t = 0; t < triangles && points > 0; ++t)
    m.triangles.push_back({ static_cast<std::int32_t>(r.Int(0, points - 1)),
      static_cast<std::int32_t>(r.Int(0, points - 1)),
      static_cast<std::int32_t>(r.Int(0, points - 1)) });
  return m;
}

TriangleMesh Building(Rng& r)
{
  um::BuildingShape s;
  s.width = r.Uni(4, 20);
  s.depth = r.Uni(4, 12);
  s.wallHeight = r.Uni(3, 9);
  s.roofHeight = r.Uni(0.5, 4);
  s.windowColumns = static_cast<int>(r.Int(1, 5));
  s.windowRows = static_cast<int>(r.Int(1, 3));
  s.windowWidth = r.Uni(0.3, 0.8) * s.depth / s.windowColumns;
  s.windowHeight = r.Uni(0.3, 0.7) * s.wallHeight / s.windowRows;
  s.recess = r.Uni(0.05, 0.4);
  try
  {
    return um::makeSyntheticBuilding(s);
  }
  catch (const um::Error&)
  {
    return um::makeSyntheticBuilding();
  }
}

void Append(TriangleMesh& a, const TriangleMesh& b, const Vec3& shift)
{
  const auto base = static_cast<std::int32_t>(a.points.size());
  for (const Vec3& p : b.points)
    a.points.push_back(p + shift);
  for (const auto& t : b.triangles)
    a.triangles.push_back({ t[0] + base, t[1] + base, t[2] + base });
}

TriangleMesh RandomMesh(Rng& r, std::string& what)
{
  switch (r.Int(0, 4))
  {
    case 0:
    {
      const int nx = static_cast<int>(r.Int(1, 40)), ny = static_cast<int>(r.Int(1, 40));
      what = "grid " + std::to_string(nx) + "x" + std::to_string(ny);
      return Grid(nx, ny, r.Coin(0.5) ? r.Uni(0, 0.5) : 0, r);
    }
    case 1:
    {
      const int n = static_cast<int>(r.Int(1, 20));
      what = "sphere " + std::to_string(n);
      return Sphere(n);
    }
    case 2:
      what = "building";
      return Building(r);
    case 3:
    {
      const int p = static_cast<int>(r.Int(0, 300)), t = static_cast<int>(r.Int(0, 600));
      what = "soup " + std::to_string(p) + "/" + std::to_string(t);
      return Soup(p, t, r);
    }
    default:
    {
      what = "two spheres and a grid";
      TriangleMesh m = Sphere(static_cast<int>(r.Int(1, 8)));
      Append(m, Sphere(static_cast<int>(r.Int(1, 8))), Vec3(r.Uni(0, 3), 0, 0));
      Append(m, Grid(static_cast<int>(r.Int(1, 10)), static_cast<int>(r.Int(1, 10)), 0, r),
        Vec3(0, 0, -2));
      return m;
    }
  }
}

// Mutations of a valid mesh: the bad inputs that real files and earlier stages produce.
void Mutate(TriangleMesh& m, Rng& r, std::string& what)
{
  const int count = static_cast<int>(r.Int(0, 3));
  for (int k = 0; k < count; ++k)
  {
    const std::size_t np = m.points.size(), nt = m.triangles.size();
    const long kind = r.Int(0, 12);
    auto anyPoint = [&] { return static_cast<std::size_t>(r.Int(0, static_cast<long>(np) - 1)); };
    auto anyTri = [&] { return static_cast<std::size_t>(r.Int(0, static_cast<long>(nt) - 1)); };
    if (np == 0 || nt == 0)
      break;
    switch (kind)
    {
      case 0: // many points at one position (MaximumValence, d616a3c)
      {
        const Vec3 at = m.points[anyPoint()];
        const double share = r.Coin(0.3) ? 1.0 : r.Uni(0, 1);
        for (Vec3& p : m.points)
          if (r.Coin(share))
            p = at;
        what += " +coincident";
        break;
      }
      case 1:
        m.points[anyPoint()][static_cast<int>(r.Int(0, 2))] = r.Coin(0.5)
          ? std::numeric_limits<double>::quiet_NaN()
          : std::numeric_limits<double>::infinity();
        what += " +nan";
        break;
      case 2:
        m.triangles[anyTri()][static_cast<std::size_t>(r.Int(0, 2))] =
          r.Coin(0.5) ? -1 : static_cast<std::int32_t>(np + static_cast<std::size_t>(r.Int(0, 3)));
        what += " +badindex";
        break;
      case 3:
      {
        auto& t = m.triangles[anyTri()];
        t[1] = t[0];
        what += " +degenerate";
        break;
      }
      case 4:
        for (int i = 0, n = static_cast<int>(r.Int(1, 20)); i < n; ++i)
        {
          auto t = m.triangles[anyTri()];
          if (r.Coin(0.5))
            std::swap(t[1], t[2]);
          m.triangles.push_back(t);
        }
        what += " +duplicate faces";
        break;
      case 5: // a fin: a third face on an edge (non-manifold)
      {
        const auto t = m.triangles[anyTri()];
        m.points.push_back(m.points[static_cast<std::size_t>(t[0])] + Vec3(0, 0, r.Uni(0.1, 1)));
        m.triangles.push_back({ t[0], t[1], static_cast<std::int32_t>(np) });
        what += " +fin";
        break;
      }
      case 6:
        for (auto& t : m.triangles)
          if (r.Coin(0.2))
            std::swap(t[1], t[2]);
        what += " +flipped faces";
        break;
      case 7:
        m.triangles.erase(std::remove_if(m.triangles.begin(), m.triangles.end(),
                            [&](const um::Tri&) { return r.Coin(0.2); }),
          m.triangles.end());
        what += " +holes";
        break;
      case 8:
        for (int i = 0, n = static_cast<int>(r.Int(1, 50)); i < n; ++i)
          m.points.emplace_back(r.Uni(-5, 5), r.Uni(-5, 5), r.Uni(-5, 5));
        what += " +unused points";
        break;
      case 9:
      {
        const double s = r.Pick(std::vector<double>{ 1e-30, 1e-12, 1e6, 1e15, 1e30 });
        const Vec3 shift = r.Coin(0.5) ? Vec3(497151.0, 5419358.0, 0) : Vec3(0, 0, 0);
        for (Vec3& p : m.points)
          p = p * s + shift;
        what += " +scale";
        break;
      }
      case 10:
        for (Vec3& p : m.points)
          p.z() = 0;
        what += " +flat";
        break;
      case 11:
        for (Vec3& p : m.points)
          p = Vec3(p.x(), 2 * p.x(), 3 * p.x());
        what += " +collinear";
        break;
      default:
        for (Vec3& p : m.points)
          p += Vec3(r.Uni(-1e-9, 1e-9), r.Uni(-1e-9, 1e-9), r.Uni(-1e-9, 1e-9));
        what += " +jitter";
        break;
    }
  }
}

std::vector<Vec3> RandomCloud(Rng& r, std::vector<Vec3>& normals, std::string& what)
{
  std::vector<Vec3> pts;
  const long kind = r.Int(0, 3);
  if (kind == 0)
  {
    const TriangleMesh b = Building(r);
    const um::PointCloud c = um::sampleSurface(b, r.Uni(0.25, 0.8), r.Uni(0, 0.05), r.G());
    pts = c.points;
    normals = c.normals;
    what = "building scan";
  }
  else if (kind == 1)
  {
    const TriangleMesh s = Sphere(static_cast<int>(r.Int(2, 14)));
    pts = s.points;
    for (const Vec3& p : pts)
      normals.push_back(p.normalized());
    what = "sphere points";
  }
  else if (kind == 2)
  {
    const long n = r.Int(0, 400);
    for (long i = 0; i < n; ++i)
      pts.emplace_back(r.Uni(-1, 1), r.Uni(-1, 1), r.Coin(0.3) ? 0 : r.Uni(-1, 1));
    for (long i = 0; i < n; ++i)
      normals.emplace_back(r.Uni(-1, 1), r.Uni(-1, 1), r.Uni(-1, 1));
    what = "random points";
  }
  else
  {
    const long n = r.Int(1, 60);
    const Vec3 at(r.Uni(-1, 1), r.Uni(-1, 1), r.Uni(-1, 1));
    for (long i = 0; i < n; ++i)
      pts.push_back(r.Coin(0.8) ? at : Vec3(r.Uni(-1, 1), 0, 0));
    normals.assign(pts.size(), Vec3(0, 0, 1));
    what = "coincident points";
  }
  // Mutations: NaN, zero normals, duplicates, huge offsets, fewer normals.
  if (!pts.empty() && r.Coin(0.15))
  {
    pts[static_cast<std::size_t>(r.Int(0, static_cast<long>(pts.size()) - 1))].x() =
      std::numeric_limits<double>::quiet_NaN();
    what += " +nan";
  }
  if (!normals.empty() && r.Coin(0.2))
  {
    for (Vec3& n : normals)
      if (r.Coin(0.3))
        n = r.Coin(0.5) ? Vec3(0, 0, 0) : Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0);
    what += " +bad normals";
  }
  if (!pts.empty() && r.Coin(0.15))
  {
    const std::size_t n = pts.size();
    for (std::size_t i = 0; i < n; i += 3)
    {
      pts.push_back(pts[i]);
      normals.push_back(i < normals.size() ? normals[i] : Vec3(0, 0, 1));
    }
    what += " +duplicates";
  }
  if (r.Coin(0.1))
  {
    for (Vec3& p : pts)
      p += Vec3(497151.0, 5419358.0, 40.0);
    what += " +utm";
  }
  if (r.Coin(0.05) && !normals.empty())
  {
    normals.pop_back();
    what += " +normals short";
  }
  return pts;
}

// ---------------------------------------------------------------------------- contract checking
struct Failure : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

void Expect(bool ok, const std::string& what)
{
  if (!ok)
    throw Failure(what);
}

um::ProgressCallback RangeChecked(std::string& bad)
{
  return [&bad](double f)
  {
    if (!(f >= 0 && f <= 1) && bad.empty())
      bad = "progress " + std::to_string(f) + " out of [0,1]";
    return true;
  };
}

void CheckMesh(const TriangleMesh& m, const char* who)
{
  const auto n = static_cast<std::int64_t>(m.points.size());
  for (const auto& t : m.triangles)
    for (std::int32_t v : t)
      Expect(v >= 0 && v < n, std::string(who) + ": triangle index out of range");
  Expect(um::allFinite(m.points), std::string(who) + ": non-finite output coordinate");
}

bool ValidFace(const um::Tri& t, std::size_t n)
{
  for (std::int32_t v : t)
    if (v < 0 || static_cast<std::size_t>(v) >= n)
      return false;
  return t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
}

// ------------------------------------------------------------------------------------ the cases
struct Stats
{
  long cases = 0, results = 0, errors = 0;
};

void RunDecimate(const TriangleMesh& in, um::DecimateOptions o, Rng& r, bool checkThreads)
{
  std::string badProgress;
  o.progress = RangeChecked(badProgress);
  const um::DecimateResult out = um::decimate(in, o);
  Expect(badProgress.empty(), "decimate: " + badProgress);
  CheckMesh(out.mesh, "decimate");
  const std::size_t np = out.mesh.points.size();
  std::vector<char> used(np, 0);
  for (const auto& t : out.mesh.triangles)
  {
    Expect(t[0] != t[1] && t[1] != t[2] && t[0] != t[2], "decimate: a face with a repeated index");
    for (std::int32_t v : t)
      used[static_cast<std::size_t>(v)] = 1;
  }
  Expect(std::find(used.begin(), used.end(), 0) == used.end(), "decimate: an unused output point");
  Expect(out.mesh.triangles.size() <= in.triangles.size(), "decimate: more faces than the input");
  Expect(out.sourceA.size() == np && out.sourceB.size() == np && out.sourceT.size() == np,
    "decimate: source arrays not one per output point");
  for (std::size_t i = 0; i < np; ++i)
  {
    Expect(out.sourceA[i] >= 0 && static_cast<std::size_t>(out.sourceA[i]) < in.points.size() &&
        out.sourceB[i] >= 0 && static_cast<std::size_t>(out.sourceB[i]) < in.points.size(),
      "decimate: source index out of range");
    Expect(out.sourceT[i] >= 0 && out.sourceT[i] <= 1, "decimate: source weight out of [0,1]");
  }
  const std::size_t target = o.targetFaces >= 0
    ? static_cast<std::size_t>(o.targetFaces)
    : static_cast<std::size_t>(std::ceil(in.triangles.size() * (1.0 - o.targetReduction)));
  Expect(out.targetNotReached || out.mesh.triangles.size() <= target,
    "decimate: stopped above the target without saying so");
  // Locked vertices (lockedMask, or features with Lock) of a real face keep their place.
  std::vector<char> locked(in.points.size(), 0);
  for (std::size_t i = 0; i < o.lockedMask.size(); ++i)
    locked[i] = o.lockedMask[i] != 0;
  if (o.penalty == um::FeaturePenalty::Lock)
    for (std::size_t i = 0; i < o.featureMask.size(); ++i)
      locked[i] = locked[i] || o.featureMask[i] != 0;
  std::vector<char> onFace(in.points.size(), 0);
  for (const auto& t : in.triangles)
    if (ValidFace(t, in.points.size()) &&
      ((in.points[t[1]] - in.points[t[0]]).cross(in.points[t[2]] - in.points[t[0]])).squaredNorm() >
        0)
      onFace[t[0]] = onFace[t[1]] = onFace[t[2]] = 1;
  std::vector<char> kept(in.points.size(), 0);
  for (std::size_t i = 0; i < np; ++i)
    if (out.sourceA[i] == out.sourceB[i] && out.mesh.points[i] == in.points[out.sourceA[i]])
      kept[static_cast<std::size_t>(out.sourceA[i])] = 1;
  for (std::size_t v = 0; v < in.points.size(); ++v)
    Expect(!(locked[v] && onFace[v]) || kept[v],
      "decimate: locked vertex " + std::to_string(v) + " moved or vanished");
  // The same output whatever the number of threads.
  if (checkThreads)
  {
    um::DecimateOptions o2 = o;
    o2.threads = o.threads == 1 ? 3 : 1;
    o2.progress = nullptr;
    const um::DecimateResult again = um::decimate(in, o2);
    Expect(again.mesh.triangles == out.mesh.triangles && again.mesh.points == out.mesh.points,
      "decimate: the output depends on the thread count");
  }
  (void)r;
}

um::DecimateOptions RandomDecimateOptions(const TriangleMesh& m, Rng& r)
{
  um::DecimateOptions o;
  const std::size_t n = m.points.size();
  o.targetReduction = r.Coin(0.1) ? 0 : r.Uni(0, 0.999);
  if (r.Coin(0.2))
    o.targetFaces = r.Int(0, static_cast<long>(m.triangles.size()) + 2);
  if (r.Coin(0.1))
    o.maxError = r.Pick(std::vector<double>{ 0, 1e-12, 1e-3, 1 });
  if (r.Coin(0.6))
  {
    o.featureMask.resize(n);
    const double share = r.Pick(std::vector<double>{ 0, 0.05, 0.3, 1 });
    for (auto& f : o.featureMask)
      f = r.Coin(share) ? static_cast<std::uint8_t>(r.Int(1, 255)) : 0;
    if (r.Coin(0.03))
      o.featureMask.resize(n + 1); // wrong size: an um::Error
  }
  o.penalty = r.Pick(std::vector<um::FeaturePenalty>{
    um::FeaturePenalty::Additive, um::FeaturePenalty::Multiplicative, um::FeaturePenalty::Lock });
  o.penaltyScale = r.Pick(std::vector<double>{ 0, 1, 2, 1000 });
  o.penaltyReference = r.Coin(0.5) ? um::PenaltyReference::Current : um::PenaltyReference::Input;
  o.featureWeight = r.Pick(std::vector<double>{ 1, 10, 1e6 });
  o.featureSnap = r.Coin(0.7);
  if (r.Coin(0.3))
  {
    o.lockedMask.resize(n);
    const double share = r.Pick(std::vector<double>{ 0.05, 0.5, 1 }); // 1: every vertex (9d0dac8)
    for (auto& f : o.lockedMask)
      f = r.Coin(share) ? 1 : 0;
  }
  o.preventNonManifold = r.Coin(0.7);
  o.preserveTopology = r.Coin(0.7);
  if (r.Coin(0.1))
    o.virtualPairDistance = r.Uni(0, 0.3); // an um::Error unless both safeguards are off
  o.areaWeighting = r.Coin(0.03) ? 1.5 : r.Uni(0, 1);
  o.maxNormalDeviationDeg = r.Pick(std::vector<double>{ 0, 10, 60, 180 });
  o.minTriangleQuality = r.Pick(std::vector<double>{ 0, 0.05, 0.5 });
  o.maxValence = static_cast<int>(r.Pick(std::vector<long>{ 0, 3, 8, 64, -1 }));
  o.boundaryConstraints = r.Coin(0.7);
  o.boundaryWeight = r.Pick(std::vector<double>{ 0, 1, 1000, 1e12 });
  o.lockBoundary = r.Coin(0.2);
  o.partitions = static_cast<int>(r.Pick(std::vector<long>{ -1, 1, 2, 4, 8, 16 }));
  o.threads = static_cast<int>(r.Int(1, 3));
  // Drawn last so that the draws above stay those of earlier seeds. Every cost (the default is
  // LT lazy since 20 December 2026), with virtual pairs too.
  const long cost = r.Int(0, 2);
  o.cost = cost == 0 ? um::DecimateCost::GarlandHeckbert : um::DecimateCost::LindstromTurk;
  o.ltTwoRing = cost == 1;
  return o;
}

void DecimateCase(Rng& r, std::string& what)
{
  TriangleMesh m = RandomMesh(r, what);
  Mutate(m, r, what);
  um::DecimateOptions o = RandomDecimateOptions(m, r);
  what += ", target " + std::to_string(o.targetReduction) + " valence " +
    std::to_string(o.maxValence) + " partitions " + std::to_string(o.partitions);
  Describe(what);
  RunDecimate(m, o, r, r.Coin(0.25));
}

void PoissonCase(Rng& r, std::string& what)
{
  std::vector<Vec3> normals;
  std::vector<Vec3> pts = RandomCloud(r, normals, what);
  um::PoissonOptions o;
  o.depth = static_cast<int>(r.Int(1, 6));
  o.samplesPerNode = r.Pick(std::vector<double>{ 0, 0.5, 1.5, 5 });
  o.pointWeight = r.Pick(std::vector<double>{ 0, 4, 50 });
  o.scale = r.Uni(1, 2);
  o.outputNormals = r.Coin(0.5);
  o.neumannBoundary = r.Coin(0.2);
  o.threads = static_cast<int>(r.Int(1, 2));
  std::string badProgress;
  o.progress = RangeChecked(badProgress);
  what += ", depth " + std::to_string(o.depth);
  Describe(what);
  um::PoissonResult out = um::reconstructScreenedPoisson(pts, normals, o);
  Expect(badProgress.empty(), "poisson: " + badProgress);
  CheckMesh(out.mesh, "poisson");
  Expect(out.sampleDistance.size() == out.mesh.points.size(), "poisson: sampleDistance size");
  Expect(!o.outputNormals || out.normals.size() == out.mesh.points.size(), "poisson: normals size");
  if (r.Coin(0.5))
  {
    um::trimBySampleDistance(
      out, r.Uni(0, 0.5), r.Coin(0.5) ? um::TrimRule::AnyVertexFar : um::TrimRule::AllVerticesFar);
    CheckMesh(out.mesh, "poisson trim");
  }
}

void NormalsCase(Rng& r, std::string& what)
{
  std::vector<Vec3> normals;
  std::vector<Vec3> pts = RandomCloud(r, normals, what);
  um::NormalOptions o;
  o.neighbours = static_cast<int>(r.Pick(std::vector<long>{ 2, 3, 8, 16, 64 }));
  o.orientation = r.Pick(std::vector<um::NormalOrientation>{ um::NormalOrientation::Up,
    um::NormalOrientation::Viewpoint, um::NormalOrientation::Propagate });
  o.viewpoint = Vec3(r.Uni(-3, 3), r.Uni(-3, 3), r.Uni(-3, 3));
  o.threads = static_cast<int>(r.Int(1, 2));
  std::string badProgress;
  o.progress = RangeChecked(badProgress);
  Describe(what);
  if (r.Coin(0.5))
  {
    const std::vector<Vec3> n = um::estimateNormals(pts, o);
    Expect(n.size() == pts.size(), "estimateNormals: not one normal per point");
    for (const Vec3& v : n)
      Expect(v.allFinite() && std::abs(v.norm() - 1) < 1e-6, "estimateNormals: not a unit normal");
  }
  else
  {
    um::orientNormals(pts, normals, o);
    Expect(normals.size() == pts.size(), "orientNormals: not one normal per point");
    for (const Vec3& v : normals)
      Expect(v.allFinite() && std::abs(v.norm() - 1) < 1e-6, "orientNormals: not a unit normal");
  }
  Expect(badProgress.empty(), "normals: " + badProgress);
}

void FeaturesCase(Rng& r, std::string& what)
{
  std::vector<Vec3> normals;
  std::vector<Vec3> pts;
  if (r.Coin(0.5))
  {
    TriangleMesh m = RandomMesh(r, what);
    Mutate(m, r, what);
    pts = m.points;
  }
  else
    pts = RandomCloud(r, normals, what);
  um::FeatureOptions o;
  if (r.Coin(0.3))
  {
    o.scales.clear();
    for (long i = 0, n = r.Int(0, 4); i < n; ++i)
      o.scales.push_back(r.Pick(std::vector<double>{ -1, 0, 0.1, 1, 3, 20 }));
  }
  o.meanSpacing = r.Coin(0.7) ? 0 : r.Pick(std::vector<double>{ 1e-9, 0.1, 1, 100 });
  o.spacingNeighbours = static_cast<int>(r.Int(1, 20));
  o.k = r.Uni(0, 0.25);
  o.mode = r.Coin(0.5) ? um::ThresholdMode::Relative : um::ThresholdMode::Absolute;
  o.gradientVector = r.Pick(std::vector<um::GradientVector>{ um::GradientVector::LeastSquares,
    um::GradientVector::MaxDifference, um::GradientVector::Hybrid });
  o.threads = static_cast<int>(r.Int(1, 2));
  std::string badProgress;
  o.progress = RangeChecked(badProgress);
  Describe(what);
  const um::FeatureResult out = um::computeStructureTensorFeatures(pts, o);
  Expect(badProgress.empty(), "features: " + badProgress);
  const std::size_t n = pts.size();
  Expect(out.isFeature.size() == n && out.featureClass.size() == n && out.confidence.size() == n &&
      out.response.size() == n && out.eigenvalues.size() == n,
    "features: arrays not one value per point");
  for (std::size_t i = 0; i < n; ++i)
    Expect(out.isFeature[i] <= 1 && out.featureClass[i] <= 3 &&
        (out.isFeature[i] != 0) == (out.featureClass[i] != 0),
      "features: IsFeature/FeatureClass out of range or disagreeing at point " + std::to_string(i));
}

void HausdorffCase(Rng& r, std::string& what)
{
  std::string wa, wb;
  TriangleMesh a = RandomMesh(r, wa), b = RandomMesh(r, wb);
  Mutate(a, r, wa);
  if (r.Coin(0.3))
    Mutate(b, r, wb);
  what = wa + " vs " + wb;
  um::DistanceOptions o;
  o.faceSamples = static_cast<std::size_t>(r.Pick(std::vector<long>{ 0, 0, 1, 100, 3000 }));
  o.faceSampleDensity = r.Coin(0.2) ? r.Pick(std::vector<double>{ -1, 0, 10, 1e12 }) : 0;
  o.seed = r.G();
  o.threads = static_cast<int>(r.Int(1, 2));
  o.storeClosestPoints = r.Coin(0.3);
  std::string badProgress;
  o.progress = RangeChecked(badProgress);
  Describe(what);
  const um::HausdorffDistance d = um::hausdorffDistance(a, b, o);
  Expect(badProgress.empty(), "hausdorff: " + badProgress);
  for (const um::OneSidedDistance* s : { &d.aToB, &d.bToA })
  {
    Expect(s->distances.size() == s->samples.size(), "hausdorff: distances not one per sample");
    for (double v : s->distances)
      Expect(v >= 0, "hausdorff: a NaN or negative distance"); // +inf allowed for huge inputs
  }
  Expect(!(d.hausdorff < 0) && d.hausdorff == d.hausdorff, "hausdorff: NaN distance");
}

// Inputs that once failed, by the commit that fixed them (see git log).
void Regression(int k, std::string& what)
{
  Rng r(static_cast<std::uint64_t>(k) + 1);
  switch (k)
  {
    case 0:
    {
      what = "d616a3c: a 10k-face sphere with every point at one place (quadratic before "
             "MaximumValence)";
      TriangleMesh m = Sphere(36); // 10,368 faces
      for (Vec3& p : m.points)
        p = Vec3(1, 2, 3);
      um::DecimateOptions o;
      o.threads = 2;
      RunDecimate(m, o, r, false);
      break;
    }
    case 1:
    {
      what = "9d0dac8/cf988c2: every vertex locked, serial and 4 partitions, safeguards on and off";
      const TriangleMesh m = Grid(12, 12, 0.1, r);
      for (int partitions : { 1, 4 })
        for (bool safe : { true, false })
        {
          um::DecimateOptions o;
          o.lockedMask.assign(m.points.size(), 1);
          o.partitions = partitions;
          o.preventNonManifold = o.preserveTopology = safe;
          RunDecimate(m, o, r, false);
          o.lockedMask.clear();
          o.featureMask.assign(m.points.size(), 1);
          o.penalty = um::FeaturePenalty::Lock;
          RunDecimate(m, o, r, false);
        }
      break;
    }
    case 2:
    {
      what = "36c7c1b: progress above 1 (12 faces to remove of 2450, 8 partitions)";
      TriangleMesh m = Grid(35, 35, 0.2, r);
      m.triangles.resize(2450);
      um::DecimateOptions o;
      o.targetFaces = 2450 - 12;
      o.partitions = 8;
      RunDecimate(m, o, r, false);
      break;
    }
    case 3:
    {
      // Found by this suite (2026-12-19, open): a collinear soup scaled to 1e30 against a grid
      // scaled twice; the BVH's SAH binning turns a NaN centroid offset into bin index INT_MIN
      // (umTriangleBVHInternal.h binsOf: _mm_cvttps_epi32 clamped from above only) and writes
      // outside its bins. It is random case 2584 of seed 20261219, kept here whatever the budget.
      Rng replay(Mix(20261219, 2584));
      HausdorffCase(replay, what);
      what = "BVH bin index of a NaN centroid offset: " + what;
      break;
    }
    default:
      break;
  }
}

// A small ASCII OFF reader of our own (strtod, so "nan" and "inf" coordinates read as such).
TriangleMesh ReadOff(const std::string& path)
{
  std::ifstream f(path);
  std::vector<std::string> tok;
  for (std::string t; f >> t;)
    tok.push_back(t);
  std::size_t at = 0;
  auto next = [&]() -> const std::string&
  {
    if (at >= tok.size())
      throw std::runtime_error(path + ": truncated OFF file");
    return tok[at++];
  };
  auto integer = [&]() { return std::stol(next()); };
  if (next() != "OFF")
    throw std::runtime_error(path + ": not an OFF file");
  const long nv = integer(), nf = integer();
  integer();
  if (nv < 0 || nf < 0 || nv > 10000000 || nf > 10000000)
    throw std::runtime_error(path + ": not a small OFF file");
  TriangleMesh m;
  m.points.resize(static_cast<std::size_t>(nv));
  for (Vec3& p : m.points)
    for (int c = 0; c < 3; ++c)
      p[c] = std::strtod(next().c_str(), nullptr);
  for (long i = 0; i < nf; ++i)
  {
    std::vector<std::int32_t> v(static_cast<std::size_t>(std::max(integer(), 0L)));
    for (auto& x : v)
      x = static_cast<std::int32_t>(integer());
    for (std::size_t j = 2; j < v.size(); ++j)
      m.triangles.push_back({ v[0], v[j - 1], v[j] });
  }
  return m;
}

std::vector<std::string> CorpusMeshes(const std::string& dir)
{
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str()))
  {
    while (dirent* e = readdir(d))
    {
      const std::string name = e->d_name;
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".off") == 0)
        out.push_back(dir + "/" + name);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}
} // namespace

int main(int argc, char* argv[])
{
  long cases = 1000, only = -1, regression = -1;
  std::uint64_t seed = 1;
  unsigned timeLimit = 30;
  std::string corpus;
  bool verbose = false;
  std::string onlyKind; // --kind decimate|poisson|normals|features|hausdorff
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&]() -> std::string
    {
      if (i + 1 >= argc)
      {
        std::cerr << "um_fuzz_cores: " << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--cases")
      cases = std::stol(next());
    else if (a == "--seed")
      seed = std::stoull(next());
    else if (a == "--only")
      only = std::stol(next());
    else if (a == "--time-limit")
      timeLimit = static_cast<unsigned>(std::stoul(next()));
    else if (a == "--corpus")
      corpus = next();
    else if (a == "--verbose")
      verbose = true;
    else if (a == "--kind")
      onlyKind = next();
    else if (a == "--regression")
      regression = std::stol(next());
    else
    {
      std::cerr << "usage: um_fuzz_cores [--cases N] [--seed S] [--only K] [--time-limit SEC] "
                   "[--corpus DIR] [--regression K] [--kind KIND] [--verbose]\n";
      return 2;
    }
  }
  std::signal(SIGALRM, OnAlarm);
  std::signal(SIGPROF, OnAlarm);
  for (int sig : { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT })
    std::signal(sig, OnCrash);
#if defined(__SANITIZE_ADDRESS__)
  __sanitizer_set_death_callback(SayCurrentCase);
#endif

  Stats stats;
  int failures = 0;
  const auto start = std::chrono::steady_clock::now();
  std::map<std::string, std::pair<long, double>> perKind; // cases, seconds
  auto run = [&](const std::string& label, const std::function<void(std::string&)>& body)
  {
    std::string what;
    const auto caseStart = std::chrono::steady_clock::now();
    std::snprintf(CurrentCase, sizeof CurrentCase, "%s", label.c_str());
    if (verbose)
      std::cout << "start " << label << std::endl;
    alarm(5 * timeLimit);
    itimerval cpu{};
    cpu.it_value.tv_sec = static_cast<time_t>(timeLimit);
    setitimer(ITIMER_PROF, &cpu, nullptr);
    ++stats.cases;
    try
    {
      body(what);
      ++stats.results;
    }
    catch (const Failure& e)
    {
      ++failures;
      std::cerr << "FAILED " << label << " (" << what << "): " << e.what() << "\n";
    }
    catch (const um::Error& e)
    {
      ++stats.errors;
      if (verbose)
        std::cout << label << " (" << what << "): um::Error: " << e.what() << "\n";
      if (std::strlen(e.what()) == 0)
      {
        ++failures;
        std::cerr << "FAILED " << label << " (" << what << "): um::Error without a message\n";
      }
    }
    catch (const std::exception& e)
    {
      ++failures;
      std::cerr << "FAILED " << label << " (" << what << "): unexpected exception: " << e.what()
                << "\n";
    }
    alarm(0);
    itimerval off{};
    setitimer(ITIMER_PROF, &off, nullptr);
    auto& k = perKind[label.substr(0, label.find(' '))];
    ++k.first;
    k.second += std::chrono::duration<double>(std::chrono::steady_clock::now() - caseStart).count();
  };

  if (regression >= 0)
  {
    only = -2; // that regression alone
    cases = 0;
    run("regression " + std::to_string(regression),
      [regression](std::string& what) { Regression(static_cast<int>(regression), what); });
  }
  if (only == -1)
  {
    for (int k = 0; k < 4; ++k)
      run("regression " + std::to_string(k), [k](std::string& what) { Regression(k, what); });
    for (const std::string& path : CorpusMeshes(corpus))
      for (int variant = 0; variant < 5; ++variant)
        run("corpus " + path + " variant " + std::to_string(variant),
          [&path, variant](std::string& what)
          {
            what = path;
            const TriangleMesh m = ReadOff(path);
            Rng r(static_cast<std::uint64_t>(variant) + 7);
            if (variant == 4) // the distances of the mesh to a copy of itself, moved by one unit
            {
              TriangleMesh moved = m;
              for (Vec3& p : moved.points)
                p += Vec3(1, 0, 0);
              Describe(what + " (hausdorff)");
              const um::HausdorffDistance d =
                um::hausdorffDistance(m, moved, um::DistanceOptions());
              Expect(!(d.hausdorff < 0) && d.hausdorff == d.hausdorff, "hausdorff: NaN distance");
              return;
            }
            um::DecimateOptions o; // the defaults first, then random options, then Hausdorff
            if (variant > 0)
              o = RandomDecimateOptions(m, r);
            RunDecimate(m, o, r, variant == 1);
          });
  }
  const char* kinds[] = { "decimate", "decimate", "decimate", "poisson", "normals", "features",
    "hausdorff" };
  for (long k = only < 0 ? 0 : only; k < (only == -2 ? 0 : only < 0 ? cases : only + 1); ++k)
  {
    const std::uint64_t caseSeed = Mix(seed, static_cast<std::uint64_t>(k));
    const char* kind = kinds[caseSeed % 7];
    if (!onlyKind.empty() && onlyKind != kind)
      continue;
    const std::string label = std::string(kind) + " case " + std::to_string(k) +
      " (replay: --seed " + std::to_string(seed) + " --only " + std::to_string(k) + ")";
    run(label,
      [caseSeed, kind](std::string& what)
      {
        Rng r(caseSeed);
        const std::string k(kind);
        if (k == "decimate")
          DecimateCase(r, what);
        else if (k == "poisson")
          PoissonCase(r, what);
        else if (k == "normals")
          NormalsCase(r, what);
        else if (k == "features")
          FeaturesCase(r, what);
        else
          HausdorffCase(r, what);
      });
  }
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
    "um_fuzz_cores: %ld cases in %.1f s (seed %llu): %ld results, %ld clean errors, %d failed\n",
    stats.cases, seconds, static_cast<unsigned long long>(seed), stats.results, stats.errors,
    failures);
  for (const auto& k : perKind)
    std::printf("  %-11s %6ld cases %8.1f s\n", k.first.c_str(), k.second.first, k.second.second);
  return failures ? 1 : 0;
}
