// CGAL peer for bench_decimate.py: Surface_mesh_simplification edge collapse, Lindstrom-Turk
// or Garland-Heckbert (plane quadric) policies, stopped by an edge-count predicate derived from a
// face budget.
//
//   cgal_decimate <lt|gh> in.ply out.ply <target_faces>
//
// Reads a triangle PLY (ASCII or binary) as a polygon soup, orients it into a Surface_mesh
// (non-manifold vertices are duplicated by orient_polygon_soup when needed), simplifies, writes
// binary PLY. Prints one line of key=value pairs on stdout:
//   method, in_faces, in_edges, edge_threshold, out_faces, read_s, prep_s, simplify_s, write_s,
//   peak_rss_kb (VmHWM), rss_before_kb (VmRSS after the input is in memory, before simplifying)
//
// Face budget -> edge threshold: every interior collapse removes 3 edges and 2 faces, so
// stopping when the edge count drops below E0 - 1.5 (F0 - target) lands on the face budget.
#include "umProcessStats.h"

#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh/IO/PLY.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace SMS = CGAL::Surface_mesh_simplification;
namespace PMP = CGAL::Polygon_mesh_processing;

namespace
{
double seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}
} // namespace

int main(int argc, char** argv)
{
  if (argc != 5)
  {
    std::cerr << "usage: " << argv[0] << " <lt|gh> in.ply out.ply target_faces\n";
    return 2;
  }
  const std::string method = argv[1];
  if (method != "lt" && method != "gh")
  {
    std::cerr << "method must be lt or gh\n";
    return 2;
  }
  const long long target = std::atoll(argv[4]);

  auto t0 = std::chrono::steady_clock::now();
  std::vector<Point> points;
  std::vector<std::vector<std::size_t>> polygons;
  {
    std::ifstream in(argv[2], std::ios::binary);
    if (!in || !CGAL::IO::read_PLY(in, points, polygons))
    {
      std::cerr << "cannot read " << argv[2] << "\n";
      return 1;
    }
  }
  auto t1 = std::chrono::steady_clock::now();

  Mesh mesh;
  PMP::repair_polygon_soup(points, polygons);
  const bool wasMesh = PMP::is_polygon_soup_a_polygon_mesh(polygons);
  if (!wasMesh)
  {
    PMP::orient_polygon_soup(points, polygons);
  }
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  points.clear();
  points.shrink_to_fit();
  polygons.clear();
  polygons.shrink_to_fit();
  if (!CGAL::is_triangle_mesh(mesh))
  {
    std::cerr << "input is not a triangle mesh\n";
    return 1;
  }
  auto t2 = std::chrono::steady_clock::now();

  const long long f0 = static_cast<long long>(mesh.number_of_faces());
  const long long e0 = static_cast<long long>(mesh.number_of_edges());
  long long threshold = e0 - (3 * (f0 - target)) / 2;
  if (threshold < 0)
  {
    threshold = 0;
  }
  SMS::Count_stop_predicate<Mesh> stop(static_cast<std::size_t>(threshold));
  const long rssBefore = um::residentKiB();

  auto t3 = std::chrono::steady_clock::now();
  int removed = 0;
  if (method == "lt")
  {
    removed = SMS::edge_collapse(mesh, stop,
      CGAL::parameters::get_cost(SMS::LindstromTurk_cost<Mesh>())
        .get_placement(SMS::LindstromTurk_placement<Mesh>()));
  }
  else
  {
    using GH = SMS::GarlandHeckbert_plane_policies<Mesh, Kernel>;
    GH gh(mesh);
    removed = SMS::edge_collapse(
      mesh, stop, CGAL::parameters::get_cost(gh.get_cost()).get_placement(gh.get_placement()));
  }
  auto t4 = std::chrono::steady_clock::now();

  mesh.collect_garbage();
  {
    std::ofstream out(argv[3], std::ios::binary);
    CGAL::IO::set_binary_mode(out);
    if (!out || !CGAL::IO::write_PLY(out, mesh))
    {
      std::cerr << "cannot write " << argv[3] << "\n";
      return 1;
    }
  }
  auto t5 = std::chrono::steady_clock::now();

  std::printf("method=cgal_%s in_faces=%lld in_edges=%lld edge_threshold=%lld removed_edges=%d "
              "out_faces=%lld was_mesh=%d read_s=%.3f prep_s=%.3f simplify_s=%.3f write_s=%.3f "
              "peak_rss_kb=%ld rss_before_kb=%ld\n",
    method.c_str(), f0, e0, threshold, removed, static_cast<long long>(mesh.number_of_faces()),
    wasMesh ? 1 : 0, seconds(t0, t1), seconds(t1, t2), seconds(t3, t4), seconds(t4, t5),
    um::peakResidentKiB(), rssBefore);
  return 0;
}
