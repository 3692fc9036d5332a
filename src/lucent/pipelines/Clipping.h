#pragma once
// Clip boxes, slabs and section planes (RenderRequest::clip): the part of a scan a
// figure shows, as CloudCompare's and Potree's clipping tools cut it.
//
// Kept = (inside any box, or no box given) and (inside every slab) and (on the kept
// side of every section plane); `invert` keeps the rest instead. Every test is in the
// cloud's world frame (origin + offset, in double), so a box typed from `lucent info`'s
// UTM bounds cuts where it says.
//
// Removed points are taken out of the cloud before anything else reads it (normals,
// density, up, framing), so they contribute nothing; the kept points keep their global
// ids (PreparedCloud::globalIds), so their SPBR subsets, rounding draws and splat sizes
// are those of the whole cloud's render.
//
// Text forms (the CLI's tokens, and the equivalent command's):
//   box      xmin,ymin,zmin,xmax,ymax,zmax
//   slab     AXIS:OFFSET:THICKNESS or nx,ny,nz:OFFSET:THICKNESS (AXIS: x, y or z), keeps
//            OFFSET <= n.p <= OFFSET + THICKNESS: with z, z:0:3 is the storey from z = 0 to 3
//   section  nx,ny,nz:OFFSET (or AXIS:OFFSET), keeps n.p <= OFFSET
// n is used as given: with a unit n, OFFSET and THICKNESS are distances.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"

namespace lucent::pipelines {

struct ClipBox {
    Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();  // world
    bool operator==(const ClipBox&) const = default;
};

struct ClipSlab {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    double offset = 0, thickness = 0;
    bool operator==(const ClipSlab&) const = default;
};

struct ClipSection {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    double offset = 0;
    bool operator==(const ClipSection&) const = default;
};

struct ClipRegion {
    std::vector<ClipBox> boxes;        // clip_box
    std::vector<ClipSlab> slabs;       // clip_slab
    std::vector<ClipSection> sections; // section
    bool invert = false;               // clip_invert
    bool Active() const { return !boxes.empty() || !slabs.empty() || !sections.empty(); }
    bool operator==(const ClipRegion&) const = default;
};

// Errors name the field: "clip_box: ...", "clip_slab: ...", "section: ...".
Result<ClipBox> ParseClipBox(std::string_view text);
Result<ClipSlab> ParseClipSlab(std::string_view text);
Result<ClipSection> ParseSection(std::string_view text);
std::string FormatClipBox(const ClipBox& box);
std::string FormatClipSlab(const ClipSlab& slab);
std::string FormatSection(const ClipSection& section);

// Finite numbers, min <= max, non-zero normals, thickness >= 0; invert only with a clip.
Result<void> ValidateClip(const ClipRegion& clip);

// The region's options as the CLI writes them (" --clip-box ... --clip-invert"); "" when
// not active.
std::string ClipOptions(const ClipRegion& clip);

// Whether the world point p is kept.
bool KeepsPoint(const ClipRegion& clip, const Eigen::Vector3d& p);

// One flag per point of `cloud`: kept (1) or not (0). Parallel over the points.
std::vector<char> KeptMask(const PointCloud& cloud, const ClipRegion& clip, int threads = 0);

// Takes the points whose flag is 0 out of `cloud` (every column follows, order kept) and
// moves `rangeEnds` (ascending, e.g. where each input ends) down by the points removed
// before them. `ids`: the global ids of the cloud's points (empty: point i has id i),
// replaced by those of the points kept. Returns how many points were kept.
std::size_t KeepPoints(PointCloud& cloud, std::span<const char> keep, std::span<std::size_t> rangeEnds,
                       std::vector<std::uint64_t>& ids);

// The same into `kept` (another cloud), leaving `cloud` as it is: a copy of the kept
// points only.
std::size_t CopyKeptPoints(const PointCloud& cloud, std::span<const char> keep, PointCloud& kept,
                           std::span<std::size_t> rangeEnds, std::vector<std::uint64_t>& ids);

// KeptMask and KeepPoints on a cloud whose point i has global id i (after
// DropNonFinitePoints): `ids` gets the kept points' ids, or stays empty when every point
// is kept. Fails ("clip_box: ...", naming the first option given) when none is.
Result<std::size_t> ClipCloud(PointCloud& cloud, const ClipRegion& clip, std::span<std::size_t> rangeEnds,
                              std::vector<std::uint64_t>& ids, int threads = 0);

// "clip_box: keeps none of the cloud's N points ...", naming the first option given.
std::string NothingKeptMessage(const ClipRegion& clip, std::size_t points);

}  // namespace lucent::pipelines
