// Cost and placement of the decimator: the one place that says what a pair costs and where the
// merged vertex goes. Internal to um_decimate (see umDecimate.h).
//
// The decimator is split as CGAL's Surface_mesh_simplification is, without its templates:
//   cost + placement   here (GarlandHeckbertCost: per-vertex quadrics, pairCost(), merge();
//                      LindstromTurkCost: pairCost() from a Region of the current faces
//                      around the pair, which the Decimator gathers)
//   stop predicate     Decimator::collapseLoop() (face target, maxError, KeyLimit)
//   filter (legality)  Decimator::check() and its rules (umDecimateCollapse.cxx)
//   visitor            DecimateResult counters and the progress callback
#pragma once

#include "umDecimate.h"
#include "umDecimateQuadric.h"
#include "umDecimateRecords.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Dense>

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
  static double pairCost(const Vertex& va, const Vertex& vb, const DecimateOptions& opt, Vec3& p)
  {
    if (blocked(va, vb))
    {
      return kInf;
    }
    const Quadric Q = sum(va.q, vb.q);
    double cost;
    if (ruledPlacement(va, vb, Q, opt, p, cost))
    {
      return cost;
    }
    return optimalPlacement(Q, va.p, vb.p, p);
  }

  // A pair that may not collapse whatever it costs: two locked ends, or a frozen end.
  static bool blocked(const Vertex& va, const Vertex& vb)
  {
    const std::uint8_t fa = va.flags, fb = vb.flags;
    return ((fa & kLocked) && (fb & kLocked)) || ((fa | fb) & kFrozen);
  }

  // The placement rules every cost policy shares (see pairCost()): a locked end, a line end,
  // two line ends (the segment), the feature snap. True with p and its cost under Q when one
  // applies; false leaves the free placement to the policy.
  static bool ruledPlacement(const Vertex& va, const Vertex& vb, const Quadric& Q,
    const DecimateOptions& opt, Vec3& p, double& cost)
  {
    const std::uint8_t fa = va.flags, fb = vb.flags;
    if (fa & kLocked)
    {
      p = va.p;
    }
    else if (fb & kLocked)
    {
      p = vb.p;
    }
    else if ((fa | fb) & kOnLine)
    {
      if (!((fa ^ fb) & kOnLine))
      {
        cost = segmentPlacement(Q, va.p, vb.p, p);
        return true;
      }
      p = (fa & kOnLine) ? va.p : vb.p;
    }
    else if (opt.featureSnap && ((fa ^ fb) & kFeature))
    {
      p = (fa & kFeature) ? va.p : vb.p;
    }
    else
    {
      return false;
    }
    cost = std::max(0.0, Q.eval(p));
    return true;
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

// Lindstrom-Turk 1998 (memoryless). The Decimator sums the current faces around the two ends of
// a pair into a Region (Decimator::ltRegion()); pairCost() places the merged vertex by LT's
// ordered constraints and prices it with the same terms. Our reading of the paper and of
// CGAL's LindstromTurk_core, written anew: each objective (H, c), minimised as H v = c, adds its
// rows inside the subspace the accepted rows leave free; a row nearly dependent on the accepted
// ones (within about 1 degree) or negligible against its objective is dropped.
struct LindstromTurkCost
{
  struct Region
  {
    Quadric vol; // sum over the faces t of (n_t . v - L_t)^2, n_t = 2 x area normal
    Quadric bnd; // sum over the boundary edges (s,t) of |e x (v - t)|^2, e = t - s
    Vec3 sumN = Vec3::Zero();
    double sumL = 0;
    Vec3 E = Vec3::Zero(), M = Vec3::Zero(); // sum of e, sum of s x t over the boundary edges
    // Box of the region's vertices; filled only where the faces are read one by one (a
    // boundary pair, or the shape term), else empty.
    Vec3 lo = Vec3::Constant(kInf), hi = Vec3::Constant(-kInf);
    bool boundary = false;
    Vec3 linkSum = Vec3::Zero(); // link vertices, once per face of the region they are in
    double linkSq = 0;
    int linkCount = 0;
  };

  // Up to three accepted rows a . v = b.
  struct Constraints
  {
    Vec3 a[3];
    double b[3];
    int n = 0;
    void add(const Vec3& r, double rhs, double scale)
    {
      const double r2 = r.squaredNorm();
      if (n == 3 || !(r2 > 1e-24 * scale * scale) || !std::isfinite(rhs))
      {
        return;
      }
      constexpr double kSin2 = 3.0462e-4; // sin^2(1 degree)
      if (n == 1 && a[0].cross(r).squaredNorm() <= kSin2 * r2 * a[0].squaredNorm())
      {
        return;
      }
      if (n == 2)
      {
        const Vec3 c = a[0].cross(a[1]);
        const double t = c.dot(r);
        if (t * t <= kSin2 * r2 * c.squaredNorm())
        {
          return;
        }
      }
      a[n] = r;
      b[n] = rhs;
      ++n;
    }
    // The rows of H v = c inside the subspace the accepted rows leave free.
    void addObjective(const Eigen::Matrix3d& H, const Vec3& c)
    {
      const double scale = H.trace();
      if (!(scale > 0))
      {
        return;
      }
      if (n == 0)
      {
        for (int i = 0; i < 3; ++i)
        {
          add(H.row(i).transpose(), c[i], scale);
        }
      }
      else if (n == 1)
      {
        const Vec3 d = a[0].normalized();
        const Vec3 q1 = d.unitOrthogonal();
        const Vec3 q2 = d.cross(q1);
        add(H * q1, q1.dot(c), scale);
        add(H * q2, q2.dot(c), scale);
      }
      else if (n == 2)
      {
        const Vec3 q = a[0].cross(a[1]).normalized();
        add(H * q, q.dot(c), scale);
      }
    }
    bool solve(Vec3& p) const
    {
      if (n < 3)
      {
        return false;
      }
      // Cramer: the rows are independent by construction (add()).
      const Vec3 c12 = a[1].cross(a[2]), c20 = a[2].cross(a[0]), c01 = a[0].cross(a[1]);
      const double det = a[0].dot(c12);
      if (det == 0)
      {
        return false;
      }
      p = (b[0] * c12 + b[1] * c20 + b[2] * c01) / det;
      return p.allFinite();
    }
  };

  static Eigen::Matrix3d hessian(const Quadric& Q)
  {
    const double* q = Q.q;
    Eigen::Matrix3d H;
    H << q[0], q[1], q[2], q[1], q[4], q[5], q[2], q[5], q[7];
    return H;
  }
  static Vec3 rhs(const Quadric& Q) { return Vec3(-Q.q[3], -Q.q[6], -Q.q[8]); }
  static void scaledAdd(Quadric& Q, const Quadric& o, double w)
  {
    for (int i = 0; i < 10; ++i)
    {
      Q.q[i] += w * o.q[i];
    }
  }

  // The cost as a quadric of the placement: w_v/36 vol + w_b l^2/4 bnd + w_s l^4 shape (a
  // squared volume, length^6, in every term).
  static Quadric costQuadric(const Region& R, const DecimateOptions& opt, double l2, bool shape)
  {
    Quadric Q;
    Q.setZero();
    scaledAdd(Q, R.vol, opt.ltVolumeWeight / 36.0);
    scaledAdd(Q, R.bnd, opt.ltBoundaryWeight * l2 / 4.0);
    if (shape && opt.ltShapeWeight > 0 && R.linkCount > 0)
    {
      const double w = opt.ltShapeWeight * l2 * l2;
      Q.q[0] += w * R.linkCount;
      Q.q[4] += w * R.linkCount;
      Q.q[7] += w * R.linkCount;
      Q.q[3] -= w * R.linkSum.x();
      Q.q[6] -= w * R.linkSum.y();
      Q.q[8] -= w * R.linkSum.z();
      Q.q[9] += w * R.linkSq;
    }
    return Q;
  }

  // LT placement of a free pair (no lock, line or snap rule): the ordered constraints.
  static bool placement(const Region& R, const DecimateOptions& opt, double l2, Vec3& p)
  {
    Constraints C;
    if (R.boundary)
    {
      // 1. Boundary preservation: keep the boundary's area vector, |v x E - M|^2 minimal.
      Eigen::Matrix3d H = R.E.squaredNorm() * Eigen::Matrix3d::Identity() - R.E * R.E.transpose();
      C.addObjective(H, R.E.cross(R.M));
    }
    // 2. Volume preservation.
    double nScale = 0;
    for (int i : { 0, 4, 7 })
    {
      nScale += R.vol.q[i];
    }
    C.add(R.sumN, R.sumL, std::sqrt(std::max(0.0, nScale)));
    // 3. Volume + boundary optimisation (the cost without the shape term).
    const Quadric Qo = costQuadric(R, opt, l2, false);
    C.addObjective(hessian(Qo), rhs(Qo));
    // 4. Shape: the link centroid (plus the shape term) for what is left free.
    if (R.linkCount > 0)
    {
      C.addObjective(R.linkCount * Eigen::Matrix3d::Identity(), R.linkSum);
    }
    return C.solve(p);
  }

  // Whether p lies in the box of the region's vertices (filled for a boundary pair). A boundary
  // pair's LT placement must. Why: on a piece whose vertices are all on a boundary (a thin
  // trimmed ribbon, a strip of two faces) the boundary-preservation line |v x E - M| = min runs
  // parallel to the chord E of the boundary chain through the pair; where that chain turns
  // back E is short and the line far, and the placement lands off the piece (2M-point district,
  // level 3: 29 m outside its input's box, within the 4 edge lengths). Confined, a boundary
  // vertex never leaves the box of the vertices it replaces, hence never the input's. A margin
  // of a quarter edge let long ribbon edges drift 8 m out; with none the Poisson scans'
  // distances moved by less than 0.3% (Testing/Benchmarks/results/2026-12-20_gltf.md,
  // session 12).
  static bool inBox(const Region& R, const Vec3& p)
  {
    return (p.array() >= R.lo.array()).all() && (p.array() <= R.hi.array()).all();
  }

  // Unpenalised cost and placement of the pair (va, vb) with region R, under the same lock,
  // line and snap rules as GarlandHeckbertCost::pairCost(), priced by costQuadric(). A free
  // pair whose LT placement fails, lands more than 4 edge lengths from the midpoint or, for a
  // boundary pair, outside its region's box (inBox()) takes the cheapest of the two ends and
  // the midpoint.
  static double pairCost(
    const Vertex& va, const Vertex& vb, const Region& R, const DecimateOptions& opt, Vec3& p)
  {
    if (GarlandHeckbertCost::blocked(va, vb))
    {
      return kInf;
    }
    const double l2 = (va.p - vb.p).squaredNorm();
    const Quadric Q = costQuadric(R, opt, l2, true);
    double cost;
    if (GarlandHeckbertCost::ruledPlacement(va, vb, Q, opt, p, cost))
    {
      return cost;
    }
    const Vec3 mid = 0.5 * (va.p + vb.p);
    if (placement(R, opt, l2, p) && (p - mid).squaredNorm() <= 16.0 * l2 &&
      (!R.boundary || inBox(R, p)))
    {
      return std::max(0.0, Q.eval(p));
    }
    const Vec3 cand[3] = { va.p, vb.p, mid };
    double best = kInf;
    for (const Vec3& c : cand)
    {
      const double v = std::max(0.0, Q.eval(c));
      if (v < best)
      {
        best = v;
        p = c;
      }
    }
    return best;
  }
};

// The cost policy in use for GH (LindstromTurkCost is chosen at run time, see
// Decimator::evalPair()).
using PairCost = GarlandHeckbertCost;
} // namespace detail
} // namespace um
