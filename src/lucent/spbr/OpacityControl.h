#pragma once
// Opacity control by point density (the paper's Eq. 1).
//
// A surface patch of area S holding n points, drawn in L_R subsets with points of
// cross-section s, is covered in a given pixel with probability
//     alpha = 1 - (1 - s/S)^(n/L_R)                                    (Eq. 1)
// because each subset holds n/L_R of the points and each lands on the pixel with
// probability s/S. Drawing every point in m distinct subsets multiplies the per-subset
// count by m. Where the patch is large compared with one point (s << S, the case Eq. 1
// describes) this is alpha = 1 - exp(-m s / (L_R a)), with a = S/n the surface area per
// point. So a target opacity A needs
//     m = -L_R ln(1 - A) a / s.
//
// Where s and a come from: s is the render's world-space cross-section (one pixel's
// area at the look-at distance by default, see DefaultCrossSection); a is estimated per
// point as pi R^2 / N, with N the points within a radius R that holds about 64 of them,
// which is unbiased for 1/density on a sampled surface (one estimate per cell of a grid
// R wide, shared by its points; relative noise about 1/8), and where fewer than 16 lie
// within R (sparse parts of a scan) as pi r_16^2 / 16 from the 16 nearest. Using
// the density where the point is matters: scans are much denser near the scanner, and
// one global factor (as the original SPBR tool uses) leaves near regions too opaque.
//
// m is rounded at random to floor(m) or ceil(m) (a draw keyed on the point's global id,
// so a part of a cloud rounds as the whole would) so that its expectation is exact
// (m < 1 thins the cloud, m > 1 duplicates by drawing in more subsets), and capped at
// L_R: a point cannot be in more subsets than there are.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "lucent/camera/Camera.h"
#include "lucent/core/Cancel.h"
#include "lucent/core/LargeVector.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Progress.h"
#include "lucent/core/Result.h"
#include "lucent/index/NeighbourGrid.h"

namespace lucent::spbr {

// Surface area per point, pi R^2 / N, for every point, with R chosen to hold about
// `neighbours` points where the cloud is typical (N counts those within R; where N < 16,
// pi r_16^2 / 16 from the 16 nearest instead). Points with non-finite coordinates get 0.
// `cancel` is polled between stages (DefaultRadius and the grid builds check it between
// their passes) and once per 1024 grid cells; once it is seen the call returns early,
// and the values are then unspecified: callers check the token (IsCancelled).
// The values live in LargeVector memory: at 100M points this is 400 MB, taken from the
// pages the grid build just freed rather than fresh ones.
LargeVector<float> EstimateAreaPerPoint(const PointCloud& cloud, int neighbours = 64, int threads = 0,
                                        const ProgressFn& progress = {}, const CancelToken* cancel = nullptr);

// EstimateAreaPerPoint in steps, for a cloud seen in parts (tiles with halos): the
// counting radius R from the 20-neighbour radius and the cloud's largest extent, and
// the estimate of one cell of a grid of side R shared by the cell's points.
double AreaRadius(double r20, double extent, int neighbours = 64);
struct CellAreaEstimate {
    float area = 0;
    // Where the sparse fallback ran: the distance to the 16th nearest other point (the
    // neighbourhood the estimate read), +inf when the grid held fewer; 0 where the
    // count within R decided (the 27 cells around the cell).
    double nearest = 0;
};
CellAreaEstimate EstimateCellArea(const index::NeighbourGrid& grid, const PointCloud& cloud, std::size_t cell,
                                  double radius, std::vector<index::Neighbour>& found);
// The area of every cell of the grid (EstimateCellArea's), into cellArea (one per cell).
// Returns false when `cancel` was seen (the values are then incomplete).
bool EstimateCellAreas(const index::NeighbourGrid& grid, const PointCloud& cloud, double radius,
                       std::span<float> cellArea, int threads = 0, const ProgressFn& progress = {},
                       const CancelToken* cancel = nullptr);

struct OpacityOptions {
    double opacity = 0.5;       // target alpha in (0, 1) of a surface seen face-on
    double crossSection = 0;    // s, world units squared
    int repeat = 100;           // L_R
    std::uint64_t seed = 1;
    std::uint64_t firstId = 0;  // global id of the first point (the rounding draw is keyed on it)
    std::span<const std::uint64_t> ids;  // not empty: the global id of each point instead (a clipped cloud's)
};

struct Multiplicities {
    LargeVector<std::uint16_t> perPoint;  // in [0, L_R]; pages recycled from the density grid
    std::size_t capped = 0;               // points that wanted more than L_R subsets
    double mean = 0;                      // mean of the unrounded m
};

// m for every point from its area per point; errors on an opacity outside (0, 1).
Result<Multiplicities> MultiplicitiesForOpacity(std::span<const float> areaPerPoint, const OpacityOptions& options);

// --point-size auto. A point needs more than L_R subsets (m > L_R) exactly when
// a > s / -ln(1 - A): even drawn in every subset it stays below the target, whatever
// L_R, because one point per subset gives alpha = 1 - exp(-s / a) at most. Sparse scans
// then show holes that only a larger s (a larger point) closes. The choice is the
// smallest side on kPointSizeLadderPx (pixels at the look-at distance) for which such
// short points carry at most maxShortFraction of the visible surface area, counted as
// the sum of their areas per point (not their number: a scan's sparse parts hold few
// points but much area), each claim capped at the area an 8 px point can close.
// Visible: projected inside the image (and in front of the eye).
inline constexpr std::array<double, 8> kPointSizeLadderPx{1, 1.25, 1.5, 2, 3, 4, 6, 8};

struct PointSizeChoice {
    double pointSizePx = 1;
    bool reached = true;  // false: even the ladder's largest side leaves more short area
    // Per rung, the fraction of the visible area carried by short points (0 when there
    // is no visible area).
    std::array<double, kPointSizeLadderPx.size()> shortAreaFraction{};
};

// One pass over the points (the area estimate is the caller's, reused). Areas are summed
// as integers (units of 1/4096 of the area a 1-pixel point can fill), so the sums do not
// depend on the thread count and parts of a cloud could add theirs exactly.
PointSizeChoice ChoosePointSize(const PointCloud& cloud, std::span<const float> areaPerPoint,
                                const camera::Camera& camera, double opacity, double maxShortFraction = 0.01,
                                int threads = 0);

// The same with a target per group of points (as MultiplicitiesForGroups takes them):
// point i counts with the opacity of group groupOfPoint[i] (groupOfPoint empty: every
// point in group 0), on an area estimated among its group's points; points of a hidden
// group (0) or of one at its natural density (unset) reach for no target and do not count.
PointSizeChoice ChoosePointSize(const PointCloud& cloud, std::span<const float> areaPerPoint,
                                std::span<const std::uint16_t> groupOfPoint,
                                std::span<const std::optional<double>> groupOpacity, const camera::Camera& camera,
                                double maxShortFraction = 0.01, int threads = 0);

// ChoosePointSize in two steps, for a cloud seen in parts (out of core, or one part
// per process): each part's integer area sums, added, then the choice from the total.
struct PointSizeTally {
    std::array<std::uint64_t, kPointSizeLadderPx.size() + 1> area{};  // per number of rungs a point is short at
    void Add(const PointSizeTally& other);
};
PointSizeTally TallyPointSizes(const PointCloud& cloud, std::span<const float> areaPerPoint,
                               std::span<const std::uint16_t> groupOfPoint,
                               std::span<const std::optional<double>> groupOpacity, const camera::Camera& camera,
                               int threads = 0);
PointSizeChoice ChoosePointSize(const PointSizeTally& tally, double maxShortFraction = 0.01);

// A target per group of points (per input, per class): point i takes the target of
// group groupOfPoint[i], an opacity in (0, 1) reached from its area per point as above,
// 0 to leave it out of every subset (m = 0), or unset to keep the scan's own density
// (m = 1). options.opacity is not used. The area of a point matters only in a group
// with an opacity, and must then be estimated among that group's points alone; it may
// be empty when no group has one.
Result<Multiplicities> MultiplicitiesForGroups(std::span<const float> areaPerPoint,
                                               std::span<const std::uint16_t> groupOfPoint,
                                               std::span<const std::optional<double>> groupOpacity,
                                               const OpacityOptions& options);

// Eq. 1 itself, for tests and tools.
double SpbrOpacity(double crossSection, double surfaceArea, double points, int repeat);

}  // namespace lucent::spbr
