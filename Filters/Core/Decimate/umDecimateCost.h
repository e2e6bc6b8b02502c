// Cost and placement of the decimator: the one place that says what a pair costs and where the
// merged vertex goes. Internal to um_decimate (see umDecimate.h).
//
// The decimator is split as CGAL's Surface_mesh_simplification is, without its templates:
//   cost + placement   here (GarlandHeckbertCost; a second policy, e.g. Lindstrom-Turk, goes
//                      beside it with the same three entry points: the per-vertex data it
//                      accumulates from the input, pairCost(), and what a collapse merges)
//   stop predicate     Decimator::collapseLoop() (face target, maxError, KeyLimit)
//   filter (legality)  Decimator::check() and its rules (umDecimateCollapse.cxx)
//   visitor            DecimateResult counters and the progress callback
#pragma once

#include "umDecimate.h"
#include "umDecimateQuadric.h"
#include "umDecimateRecords.h"

#include <algorithm>
#include <cstdint>

namespace um
{
namespace detail
{
// Garland-Heckbert quadric error metric (1997) with the project's additions: blended face
// weights, edge constraint planes (boundaries; feature lines), locks, the feature snap and the
// feature penalty of thesis eq. 4.5.
struct GarlandHeckbertCost
{
  // ---- what the vertices accumulate from the input

  // Weight of the plane of a face whose cross product has norm `len` (twice its area): a blend
  // of its area and the mean face area, see DecimateOptions::areaWeighting.
  struct FaceWeight
  {
    double wA, wU;
    FaceWeight(const DecimateOptions& opt, double meanFaceArea)
      : wA(opt.areaWeighting)
      , wU((1.0 - opt.areaWeighting) * meanFaceArea)
    {
    }
    double operator()(double len) const { return wA * 0.5 * len + wU; }
  };

  // Adds to Q the constraint plane of the edge from pv along ed: through the edge, perpendicular
  // to the face of normal fn (any length), weighted by `weight` times the squared edge length
  // (an area, like the face weights). A degenerate edge or face adds nothing.
  static void addEdgePlane(
    Quadric& Q, const Vec3& pv, const Vec3& ed, const Vec3& fn, double weight)
  {
    Vec3 bn = ed.cross(fn);
    const double bl = bn.norm();
    if (bl > 0)
    {
      bn /= bl;
      Q.addPlane(bn, -bn.dot(pv), weight * ed.squaredNorm());
    }
  }

  // ---- the cost of a pair and where the merged vertex goes

  // Unpenalised cost of merging vertices a and b (records va, vb; a < b for symmetry) and its
  // placement p. kInf: the pair may not collapse (two locked ends, a frozen end).
  //   locked end          -> p = that end
  //   one line end (FeaturePenalty::Lines) -> p = that end: a line vertex never leaves its line
  //   two line ends       -> the best point of the segment: it slides along its line
  //   featureSnap, exactly one feature end -> p = the feature end
  //   otherwise           -> optimalPlacement()
  static double pairCost(
    const Vertex& va, const Vertex& vb, const DecimateOptions& opt, Vec3& p)
  {
    const std::uint8_t fa = va.flags, fb = vb.flags;
    const Quadric Q = sum(va.q, vb.q);
    if (((fa & kLocked) && (fb & kLocked)) || ((fa | fb) & kFrozen))
    {
      return kInf;
    }
    if (fa & kLocked)
    {
      p = va.p;
      return std::max(0.0, Q.eval(p));
    }
    if (fb & kLocked)
    {
      p = vb.p;
      return std::max(0.0, Q.eval(p));
    }
    if ((fa | fb) & kOnLine)
    {
      if ((fa ^ fb) & kOnLine)
      {
        p = (fa & kOnLine) ? va.p : vb.p;
        return std::max(0.0, Q.eval(p));
      }
      return segmentPlacement(Q, va.p, vb.p, p);
    }
    if (opt.featureSnap && ((fa ^ fb) & kFeature))
    {
      p = (fa & kFeature) ? va.p : vb.p;
      return std::max(0.0, Q.eval(p));
    }
    return optimalPlacement(Q, va.p, vb.p, p);
  }

  // Queue key of a pair with a feature end (kFeature) from its unpenalised cost: thesis eq. 4.5
  // (Additive: + penalty) or cost * featureWeight (Multiplicative).
  static double penalise(double raw, const DecimateOptions& opt, double penalty)
  {
    if (opt.penalty == FeaturePenalty::Multiplicative)
    {
      return raw * opt.featureWeight;
    }
    return raw + penalty;
  }

  // ---- what a collapse merges: the quadric of the survivor is the sum (Decimator::collapse()).
  static void merge(Quadric& survivor, const Quadric& gone) { survivor.add(gone); }
};

// The cost policy in use.
using PairCost = GarlandHeckbertCost;
} // namespace detail
} // namespace um
