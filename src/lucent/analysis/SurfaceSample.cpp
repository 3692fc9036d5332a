#include "lucent/analysis/SurfaceSample.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "lucent/core/Random.h"

namespace lucent::analysis {
namespace {

constexpr double kSamplesPerVoxel = 8;

std::uint64_t SampleThreshold(std::uint64_t pointCount) {
    if (pointCount <= kMaxSurfaceSamples) return std::numeric_limits<std::uint64_t>::max();
    return std::numeric_limits<std::uint64_t>::max() / pointCount * kMaxSurfaceSamples;
}

// Points per voxel of side h (21 bits per axis from the sample's minimum), counted in an
// open-addressing table: linear time, no sort. voxelOf[i] is point i's slot.
struct VoxelCounts {
    std::vector<std::uint64_t> key;    // kEmpty where unused
    std::vector<std::uint32_t> count;
    std::vector<std::uint32_t> voxelOf;
    std::size_t occupied = 0;
};
constexpr std::uint64_t kEmpty = ~std::uint64_t(0);

VoxelCounts CountVoxels(const SurfaceSample& s, const Eigen::Vector3f& lo, double h) {
    VoxelCounts v;
    const std::size_t n = s.Size();
    std::size_t slots = 1024;
    while (slots < 2 * n) slots *= 2;
    v.key.assign(slots, kEmpty), v.count.assign(slots, 0), v.voxelOf.resize(n);
    const double inv = 1.0 / h;
    constexpr double kMaxCell = double((1u << 21) - 1);
    for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t key = 0;
        for (int d = 0; d < 3; ++d) {
            const double c = std::clamp(std::floor(double(s.position[i][d] - lo[d]) * inv), 0.0, kMaxCell);
            key |= std::uint64_t(c) << (21 * d);
        }
        std::size_t slot = std::size_t(Mix64(key)) & (slots - 1);
        while (v.key[slot] != key && v.key[slot] != kEmpty) slot = (slot + 1) & (slots - 1);
        if (v.key[slot] == kEmpty) v.key[slot] = key, ++v.occupied;
        ++v.count[slot];
        v.voxelOf[i] = std::uint32_t(slot);
    }
    return v;
}

}  // namespace

bool InSurfaceSample(std::uint64_t id, std::uint64_t pointCount) {
    return HashIndex(kSurfaceSampleSeed, id) <= SampleThreshold(pointCount);
}

SurfaceSample CollectSurfaceSample(const PointCloud& cloud, std::uint64_t firstId, std::uint64_t pointCount) {
    SurfaceSample s;
    s.origin = cloud.origin;
    if (!cloud.HasNormals()) return s;
    if (pointCount == 0) pointCount = cloud.Size();
    const std::uint64_t threshold = SampleThreshold(pointCount);
    const std::uint64_t key = StreamKey(kSurfaceSampleSeed, 0);
    // The members, found in parallel by contiguous chunks and joined in chunk order, so
    // the sample's order is the ids' whatever the thread count.
    const std::size_t size = cloud.Size();
    const int chunks = std::max(1, std::min(omp_get_max_threads(), int(size / 65536) + 1));
    std::vector<std::vector<std::size_t>> members(static_cast<std::size_t>(chunks));
    const double fraction = std::min(1.0, double(kMaxSurfaceSamples) / double(std::max<std::uint64_t>(pointCount, 1)));
#pragma omp parallel for num_threads(chunks) schedule(static, 1)
    for (int c = 0; c < chunks; ++c) {
        const std::size_t begin = size * std::size_t(c) / std::size_t(chunks), end = size * std::size_t(c + 1) / std::size_t(chunks);
        auto& mine = members[std::size_t(c)];
        mine.reserve(std::size_t(1.1 * fraction * double(end - begin)) + 64);
        for (std::size_t i = begin; i < end; ++i)
            if (HashWithKey(key, firstId + i) <= threshold) mine.push_back(i);
    }
    std::size_t total = 0;
    for (const auto& m : members) total += m.size();
    s.position.reserve(total), s.normal.reserve(total);
    for (const auto& m : members)
        for (const std::size_t i : m) {
            const Eigen::Vector3f p = cloud.Local(i), n(cloud.nx[i], cloud.ny[i], cloud.nz[i]);
            const float len = n.norm();
            if (!p.allFinite() || !(len > 0.5f) || !std::isfinite(len)) continue;
            s.position.push_back(p), s.normal.push_back(n / len);
        }
    return s;
}

void WeighSurfaceSample(SurfaceSample& s) {
    const std::size_t n = s.Size();
    if (n == 0) return;

    Eigen::Vector3f lo = s.position[0], hi = s.position[0];
    for (const auto& p : s.position) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const double extent = std::max(double((hi - lo).maxCoeff()), 1e-9);
    // A first count at 1/256 of the extent, then the side that gives ~8 samples per
    // occupied voxel if the occupied voxels lie on surfaces (count ~ 1/side^2).
    const double h0 = extent / 256;
    const double occupied0 = double(CountVoxels(s, lo, h0).occupied);
    s.voxelSize = std::clamp(h0 * std::sqrt(kSamplesPerVoxel * occupied0 / double(n)), h0 / 4, extent / 8);
    const VoxelCounts voxels = CountVoxels(s, lo, s.voxelSize);
    s.weight.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.weight[i] = 1.0f / float(voxels.count[voxels.voxelOf[i]]);
    s.totalWeight = double(voxels.occupied);
}

SurfaceSample SampleSurface(const PointCloud& cloud, std::uint64_t firstId, std::uint64_t pointCount) {
    SurfaceSample s = CollectSurfaceSample(cloud, firstId, pointCount);
    WeighSurfaceSample(s);
    return s;
}

}  // namespace lucent::analysis
