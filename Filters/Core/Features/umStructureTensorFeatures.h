// Critical feature points (corner / edge / boundary) of a point set from the gradient structure
// tensor of a per-point confidence field: thesis section 4.3, after Chen et al. 2021, "Critical
// Points Extraction from Building Facades by Analyzing Gradient Structure Tensor".
// Plain C++17 + Eigen, no VTK (the VTK adapter is vtkStructureTensorFeatures).
//
// What is implemented, equation by equation (h = mean spacing, p_i recentred coordinates):
//
//  0. Units. Coordinates are recentred on the bounding-box centre (in double) before any other
//     arithmetic; every length below is measured in units of h. In Relative mode all outputs are
//     therefore dimensionless and the classes do not depend on the unit or the placement of the
//     input. Absolute mode converts the same quantities back to the input's length unit.
//  1. Mean spacing h: mean distance to the `spacingNeighbours` nearest neighbours (zero distances,
//     i.e. duplicates, skipped), averaged over at most 100k points taken with a fixed stride.
//  2. Confidence (eq. 4.2). For each scale s, N_s(i) = points strictly within s*h of p_i (p_i and
//     its duplicates included); covariance eigenvalues l0 <= l1 <= l2;
//     Cf = l0/(l0+l1+l2), Cs = l1/l2, Conf_i = 1 - (1/n) sum_s (1 - 3 Cf) Cs, clamped to [0,1].
//     A scale whose sphere holds fewer than minScalePoints (default 6) points, or whose
//     covariance has zero trace (all duplicates), is skipped (n counts only the usable scales);
//     Cs = 0 when l2 = 0. When no scale is usable the point is isolated and Conf = 1.
//  3. Gradient, scalar (thesis): G_i = max_{j in N_g(i), d_ij > 0} (C_i - C_j) / d_ij, with
//     N_g = sphere of radius gradientScale*h; G_i = 0 when there is no neighbour at d > 0.
//     Reported in units of 1/h (Relative) or 1/length (Absolute). Can be negative (local minima).
//  4. Gradient, vector g_i (input of the tensor; the thesis does not define it). Three choices:
//     LeastSquares: the weighted least-squares gradient of the confidence field,
//       g_ls = argmin sum_j w_ij ((C_j - C_i) - g.(p_j - p_i))^2 + eps |g|^2, Gaussian
//       w_ij = exp(-d^2 / (2 sigma^2)), sigma = gradientScale*h/2, eps = 0.1 trace(A)/3 with
//       A = sum_j w_ij d d^T (ridge term: on a surface the normal direction is unconstrained and
//       would otherwise amplify noise). Smooth, but near a crease it points along the bisector
//       of the two faces on both faces, so the tensor of an edge comes out of rank ~1.
//     MaxDifference: the thesis' maximising neighbour j*: g = G_i (p_i - p_j*)/d_ij*. Points
//       along the face (rank 2 at an edge) but a single difference is very noise sensitive.
//     Hybrid (default): |g_ls| along (p_i - p_j*)/d_ij*: the noise robustness of the least
//       squares magnitude with the in-face direction of the steepest difference. Measured on
//       the synthetic building (Testing/): LeastSquares gives e1/e2 ~ 0.05 at edges (classes
//       collapse to Boundary), MaxDifference gives a flat-area |R| as large as at edges under
//       noise 0.05h, Hybrid gives both separation and e1/e2 ~ 0.6-0.75 at edges.
//  5. Structure tensor: M_i = sum_j w_ij g_j g_j^T over N_g(i) (same Gaussian, w_ii = 1);
//     Relative mode uses the weighted mean (divided by sum_j w_ij) so that M does not grow with
//     the local density; Absolute mode the plain weighted sum (thesis). Eigenvalues
//     e0 <= e1 <= e2 (negative round-off clamped to 0).
//  6. Response: R = e0 e1 e2 - k (e0 + e1 + e2)^3.
//     NOTE: by AM-GM e0 e1 e2 <= (tr/3)^3, so R <= (1/27 - k) tr^3: with the thesis' k = 0.04 >
//     1/27, R is never positive, and the thesis' test R >= T_M = 25 can never hold. Even for
//     k < 1/27, R > 0 only where the tensor is nearly isotropic (corners): edges (rank 2) and
//     boundaries (rank 1) have R = -k tr^3 + (small) < 0. In the Harris sense |R| small = flat,
//     R << 0 = edge-like, R > 0 = corner-like.
//  7. Dual threshold.
//     Absolute: feature <=> G >= gradientThreshold and R >= responseThreshold, the thesis' raw
//       values (2.25, 25), G in 1/length and M in 1/length^2 of the input unit. With k > 1/27 this
//       selects nothing (see 6); it is kept verbatim for comparison with the thesis.
//     Relative (default): feature <=> G*h >= T_G and |R(M~)| >= T_R, M~ = h^2 M the
//       dimensionless weighted-mean tensor, T_G = relativeGradientThreshold / gScale and
//       T_R = max(relativeResponseThreshold / gScale^6, relativeResponseMedianFactor *
//       median_i |R_i|) (the options are stated per gradient radius gScale*h, see there).
//       |R| grows like tr(M~)^3 for every tensor shape when k > 1/27 (it lies in
//       [(k - 1/27) tr^3, k tr^3]), so it measures how strong the gradient field is around the
//       point, whatever its rank; the shape is decided by step 8. The median term makes the
//       threshold rise with the noise floor of the confidence (irregular sampling, noise); it
//       assumes features are a minority (< 50%) of the points, true of buildings. All of it is
//       dimensionless, so scaling or translating the input leaves the classes unchanged up to
//       float rounding.
//  8. Class of a feature point from the number of "large" eigenvalues: Corner (three large) when
//     e1 >= eigenRatio e2 and e0 >= cornerRatio e2, Edge (two) when only e1 >= eigenRatio e2,
//     Boundary (one) otherwise; non-feature points get None. "Large" is relative to the
//     point's own e2 (shape only: the strength was decided in 7). Defaults 0.2 and 0.4,
//     measured on the clean synthetic building: edges have e1/e2 >= 0.26 for 90% of their
//     points but e0/e2 up to ~0.27, so a single 0.2 made half the Corner points edge points
//     (corner precision 0.49); 0.4 gives 0.90 with every true corner still found.
//
// Cost: one radius search per point whose neighbour lists are kept per chunk for the gradient
// and tensor passes (FeatureOptions::maxCachedNeighbours bounds them, otherwise the search is
// repeated); memory ~ 70 bytes per point besides the input and the lists (recentred copy,
// kd-tree, C, g, outputs, one float per point for the median), ~180 with the lists.
// 742k Poisson vertices: 2.7 s CPU, 150 MB peak for the whole benchmark process.
// Results are bit-identical for any thread count (per-point outputs from const data).
#pragma once

#include "umTypes.h"

#include <array>
#include <cstdint>
#include <vector>

namespace um
{
enum class ThresholdMode
{
  Relative, ///< unit-free thresholds (default), see relativeGradientThreshold
  Absolute  ///< the thesis' raw thresholds in the input's length unit
};

enum class GradientVector
{
  LeastSquares,  ///< weighted least-squares gradient of the confidence
  MaxDifference, ///< direction and size of the thesis' maximising difference quotient
  Hybrid         ///< least-squares magnitude along the maximising difference's direction (default)
};

enum FeatureClass : std::uint8_t
{
  None = 0,
  Boundary = 1,
  Edge = 2,
  Corner = 3
};

struct FeatureOptions
{
  /// Neighbourhood radii for the confidence (eq. 4.2), in units of the mean spacing.
  std::vector<double> scales{ 1.0, 1.5, 2.0 };
  /// Radius of the gradient / tensor neighbourhood in units of the mean spacing;
  /// 0: the largest of `scales`.
  double gradientScale = 0;
  /// Mean spacing in the input unit; 0: measured (mean distance to spacingNeighbours nearest).
  double meanSpacing = 0;
  int spacingNeighbours = 6;
  /// A scale whose sphere holds fewer points (p_i and duplicates included) is skipped in eq. 4.2.
  /// 6, not the 3-4 a covariance needs: Cs = l1/l2 of 4-5 points is mostly sampling noise (on
  /// the synthetic building with jitter 0.2h, 4 -> 6 raises recall from 0.27 to 0.68).
  int minScalePoints = 6;
  /// R = e0 e1 e2 - k (e0+e1+e2)^3.
  double k = 0.04;
  ThresholdMode mode = ThresholdMode::Relative;
  /// Absolute mode (thesis values): G >= gradientThreshold [1/length], R >= responseThreshold.
  double gradientThreshold = 2.25, responseThreshold = 25;
  /// Relative mode thresholds, stated per gradient radius rho = gradientScale*h (2h by
  /// default) so that they carry over to other scales: G*rho >= relativeGradientThreshold (the
  /// confidence drop across one radius) and |R(rho^2 M)| >= relativeResponseThreshold (M the
  /// Gaussian-weighted mean tensor). In the units of the outputs (per h) they are
  /// usedGradientThreshold = 0.2/2 = 0.1 and usedResponseThreshold = 2e-5/2^6 = 3.1e-7.
  /// Calibration (synthetic building, Testing/, per h): G*h is >= 0.15 on 90% of the points
  /// next to a crease, ~0.08 median on noisy flat areas, ~1e-9 on clean ones; 3.1e-7 on |R| is,
  /// for a rank-2 tensor with k = 0.04, a trace of ~0.02, i.e. a gradient of ~0.1 per spacing,
  /// while |R| next to creases is 1e-6..2.5e-5.
  double relativeGradientThreshold = 0.2, relativeResponseThreshold = 2e-5;
  /// Relative mode: the response threshold is max(relativeResponseThreshold, this * median |R|)
  /// over all points, so that it rises with the noise floor of the data; 0 disables.
  double relativeResponseMedianFactor = 50;
  /// Class (step 8): e1 is "large" when e1 >= eigenRatio * e2, e0 when e0 >= cornerRatio * e2
  /// (cornerRatio below eigenRatio acts as eigenRatio).
  double eigenRatio = 0.2, cornerRatio = 0.4;
  GradientVector gradientVector = GradientVector::Hybrid;
  /// The neighbour lists of the first pass are kept for the next two (saves two of the three
  /// searches) for every chunk of 1024 points with at most this many neighbours per point on
  /// average: memory <= 4 bytes x this per point; 0 disables (search three times). Results are
  /// identical either way.
  int maxCachedNeighbours = 40;
  int threads = 0; ///< 0: um::defaultThreadCount() / hardware
  ProgressCallback progress;
};

struct FeatureResult
{
  /// Conf (eq. 4.2) in [0,1] and G = max_j (C_i - C_j)/d_ij (1/h in Relative mode, 1/length in
  /// Absolute mode).
  std::vector<float> confidence, gradient;
  /// Eigenvalues of the smoothed structure tensor, ascending (Relative: of h^2 * weighted mean;
  /// Absolute: of the weighted sum, in 1/length^2).
  std::vector<std::array<float, 3>> eigenvalues;
  /// R = e0 e1 e2 - k (e0+e1+e2)^3 of those eigenvalues (signed).
  std::vector<float> response;
  /// FeatureClass of feature points (None elsewhere); isFeature 1 where the dual threshold holds.
  std::vector<std::uint8_t> featureClass, isFeature;
  double meanSpacing = 0; ///< used h, input unit
  /// Thresholds actually applied, in the units of `gradient` and |response|.
  double usedGradientThreshold = 0, usedResponseThreshold = 0;
};

/// Smallest accepted point count.
constexpr std::size_t kMinFeaturePoints = 10;

/// Detects corner, edge and boundary points of a point set (e.g. mesh vertices) by the dual
/// threshold on the gradient of a multi-scale confidence and on its structure tensor.
///
/// @param points   input points (any unit and placement; duplicates allowed)
/// @param options  see FeatureOptions
/// @return per-point confidence, gradient, tensor eigenvalues, response and classes
/// @throws um::Error  fewer than kMinFeaturePoints points, a NaN/Inf coordinate, no scale or a
///                    non-positive one, all points coincident, a negative or non-finite
///                    meanSpacing or gradientScale option
/// @throws um::Aborted when options.progress returns false
///
/// \bug Absolute mode with the thesis' k = 0.04 and T_M = 25 detects no point at all: R <= 0
///      for every tensor when k > 1/27 (see step 6 above); it is kept verbatim, not "fixed".
///      The Relative defaults are calibrated on densely sampled synthetic buildings
///      (Testing/). Edge+corner precision / recall: grid 1.00 / 0.98; jitter 0.1 h + noise
///      0.05 h 0.99 / 0.84; jitter 0.2 h + noise 0.05 h 0.95 / 0.68; jitter 0.3 h + noise 0.1 h
///      ~0.67 / 0.05 and jitter 0.5 h 0.11 / 0.01: on irregular sampling the confidence of flat
///      areas (few points per sphere at scales 1-2) is as noisy as at creases, the median
///      rule lifts T_R and the default scales fail; scales {2,3,4} recover 0.96 (within 3
///      spacings) / 0.74 on jitter 0.5 h, with a feature band twice as wide. Airborne scans
///      (city3d) are that irregular: use wider scales there (visual check on ahn3_02533.ply:
///      default scales give scattered points, {2,3,4} the outline and every sawtooth roof
///      step; on its Poisson mesh the default scales already find both, {2,3,4} picks up
///      Poisson bumps). Wider scales hold more than maxCachedNeighbours neighbours, so the
///      searches are repeated (~3.5x the CPU time). Under noise many Edge points of
///      a crease read as Corner (noise lifts e0; corner precision 0.90 clean, ~0.35 noisy).
///      The median rule assumes features are fewer than half the points. On untrimmed Poisson
///      meshes the invented blob surfaces are detected too. Feature bands are about two
///      sample rows wide on each side of a crease with the default scales.
FeatureResult computeStructureTensorFeatures(
  const std::vector<Vec3>& points, const FeatureOptions& options = FeatureOptions());
} // namespace um
