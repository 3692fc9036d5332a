// The out-of-core render's group paths: the spill of drawn points (SplatSpill) gives each
// group the splat buffer spbr::BuildSplatBuffer builds for it, splat for splat, from a
// file or from memory; and the render gives the in-core image bit for bit whether its
// groups read the spill or parse the input again (no temporary folder).
#include "lucent/pipelines/SplatSpill.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "lucent/core/Random.h"
#include "lucent/io/PlyWriter.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/pipelines/OutOfCoreRender.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::pipelines {
namespace {

// A file in the test temporary folder named for this process too, so that two test runs
// at once (two worktrees' ctest) do not write over each other's input.
std::filesystem::path ProcessTempPath(const std::string& name) {
    return std::filesystem::path(::testing::TempDir()) / (std::to_string(::getpid()) + "_" + name);
}


constexpr int kRepeat = 16;
constexpr std::uint64_t kSeed = 3;

PointCloud Building(std::size_t points) {
    scene::SceneOptions o;
    o.points = points;
    o.normals = true;
    auto cloud = scene::GenerateScene(o);
    EXPECT_TRUE(cloud.has_value());
    return cloud ? std::move(*cloud) : PointCloud{};
}

// Every multiplicity from 0 (not drawn) to L_R (every subset), and a few above it.
std::vector<std::uint16_t> Multiplicities(std::size_t n) {
    std::vector<std::uint16_t> m(n);
    for (std::size_t i = 0; i < n; ++i) m[i] = std::uint16_t(HashIndex(11, i) % (kRepeat + 3));
    return m;
}

Result<void> Write(SplatSpill& spill, const PointCloud& cloud, std::span<const std::uint16_t> m, std::size_t blockPoints) {
    for (std::size_t first = 0; first < cloud.Size(); first += blockPoints) {
        const std::size_t n = std::min(blockPoints, cloud.Size() - first);
        PointCloud block;
        block.origin = cloud.origin;
        block.x.assign(cloud.x.begin() + first, cloud.x.begin() + first + n);
        block.y.assign(cloud.y.begin() + first, cloud.y.begin() + first + n);
        block.z.assign(cloud.z.begin() + first, cloud.z.begin() + first + n);
        block.rgba.assign(cloud.rgba.begin() + first, cloud.rgba.begin() + first + n);
        block.nx.assign(cloud.nx.begin() + first, cloud.nx.begin() + first + n);
        block.ny.assign(cloud.ny.begin() + first, cloud.ny.begin() + first + n);
        block.nz.assign(cloud.nz.begin() + first, cloud.nz.begin() + first + n);
        LUCENT_TRY(spill.Add(block, first, m, true, 2));
    }
    return spill.Finish();
}

void ExpectSameBuffer(const spbr::SplatBuffer& a, const spbr::SplatBuffer& b, const std::string& what) {
    ASSERT_EQ(a.splats.size(), b.splats.size()) << what;
    EXPECT_EQ(0, std::memcmp(a.splats.data(), b.splats.data(), a.splats.size() * sizeof(spbr::Splat))) << what;
    EXPECT_EQ(a.subsetBegin, b.subsetBegin) << what;
    EXPECT_EQ(a.subsetEnd, b.subsetEnd) << what;
    EXPECT_EQ(a.hasNormals, b.hasNormals) << what;
    ASSERT_EQ(a.groups.size(), b.groups.size()) << what;
    for (std::size_t g = 0; g < a.groups.size(); ++g) {
        EXPECT_EQ(a.groups[g].multiplicity, b.groups[g].multiplicity) << what;
        EXPECT_EQ(a.groups[g].bucketStart, b.groups[g].bucketStart) << what << ", group " << g;
    }
}

TEST(SplatSpill, EachGroupLoadsTheBufferBuildSplatBufferBuildsForIt) {
    const PointCloud cloud = Building(60000);
    const std::vector<std::uint16_t> m = Multiplicities(cloud.Size());
    const Bounds box = ComputeBounds(cloud);
    SplatSpill spill(m, kRepeat, kSeed, 2);
    std::size_t drawn = 0;
    for (const std::uint16_t v : m) drawn += v > 0;
    EXPECT_EQ(spill.Points(), drawn);
    auto file = io::TemporaryFile::Create(::testing::TempDir());
    ASSERT_TRUE(file.has_value()) << file.error();
    // Tiny write buffers (64 splats a bucket): many flushes, in odd-sized blocks.
    ASSERT_TRUE(spill.Open(std::move(*file), 1).has_value());
    auto written = Write(spill, cloud, m, 7001);
    ASSERT_TRUE(written.has_value()) << written.error();
    for (const auto& [b, e] : std::vector<std::pair<int, int>>{{0, 5}, {5, 11}, {11, 16}, {15, 16}, {0, 16}}) {
        auto loaded = spill.Load(b, e, box, cloud.origin, true, 2);
        ASSERT_TRUE(loaded.has_value()) << loaded.error();
        spbr::SplatBufferPart part;
        part.mortonBounds = box;
        part.subsetBegin = b, part.subsetEnd = e;
        const spbr::SplatBuffer built = spbr::BuildSplatBuffer(cloud, m, kRepeat, kSeed, {}, part);
        EXPECT_EQ(loaded->splats.size(), spill.PointsIn(b, e));
        ExpectSameBuffer(*loaded, built, "subsets " + std::to_string(b) + "-" + std::to_string(e));
    }
}

TEST(SplatSpill, InMemoryItMovesTheWholeBufferOut) {
    const PointCloud cloud = Building(20000);
    const std::vector<std::uint16_t> m = Multiplicities(cloud.Size());
    SplatSpill spill(m, kRepeat, kSeed, 2);
    spill.OpenInMemory();
    ASSERT_TRUE(Write(spill, cloud, m, 3000).has_value());
    spbr::SplatBufferPart part;
    part.mortonBounds = ComputeBounds(cloud);
    auto loaded = spill.Load(0, kRepeat, *part.mortonBounds, cloud.origin, true, 2);
    ASSERT_TRUE(loaded.has_value()) << loaded.error();
    ExpectSameBuffer(*loaded, spbr::BuildSplatBuffer(cloud, m, kRepeat, kSeed, {}, part), "in memory");
}

// A rank's share of the subsets, its draws arriving from three sources (ranks) in blocks,
// out of id order as the MPI exchange may deliver them: the buffer BuildSplatBuffer
// builds for that share, splat for splat. Every point has a twin at the same place in
// another colour (Morton ties, which only the id order breaks), most of them from another
// source. A point the share does not draw is an error.
TEST(SplatSpill, DrawsFromSeveralSourcesLandWhereOnePassPutsThem) {
    PointCloud cloud = Building(15000);
    {
        PointCloud twins = cloud;
        for (std::uint32_t& c : twins.rgba) c ^= 0x00FFFFFFu;
        cloud.Append(twins);
    }
    std::vector<std::uint16_t> m = Multiplicities(cloud.Size());
    for (std::size_t i = 0; i < 15000; ++i) m[15000 + i] = m[i];  // a twin in the same bucket whenever f agrees
    const Bounds box = ComputeBounds(cloud);
    const SubsetShare share{5, 11};
    SplatSpill spill(m, kRepeat, kSeed, 2, share);
    spill.OpenInMemory();
    const std::vector<std::uint64_t> idStarts{0, 9000, 9001, cloud.Size()};  // uneven, one of a single point
    spill.PlaceBySource(m, idStarts, 2);
    // Each source's draws in id order, in blocks of 700; the sources take turns.
    std::vector<std::vector<std::uint64_t>> ids(3);
    std::vector<std::vector<spbr::Splat>> splats(3);
    for (std::size_t s = 0; s < 3; ++s)
        for (std::uint64_t id = idStarts[s]; id < idStarts[s + 1]; ++id) {
            const int mi = std::min<int>(m[id], kRepeat);
            if (mi == 0 || !DrawnIn(mi, int(spbr::FirstSubsetOf(kSeed, id, kRepeat)), kRepeat, share.begin, share.end)) continue;
            const float n[3] = {cloud.nx[id], cloud.ny[id], cloud.nz[id]};
            ids[s].push_back(id);
            splats[s].push_back(spbr::MakeSplat(cloud.x[id], cloud.y[id], cloud.z[id], cloud.rgba[id], n, id));
        }
    // The last source's blocks first, then the first source's and the middle one's in turn:
    // twins from a later source arrive before their earlier-id twins.
    const auto deliver = [&](int s, std::size_t at) {
        const std::size_t n = ids[std::size_t(s)].size();
        if (at >= n) return false;
        const std::size_t count = std::min<std::size_t>(700, n - at);
        auto added = spill.AddFrom(s, std::span(ids[std::size_t(s)]).subspan(at, count),
                                   std::span(splats[std::size_t(s)]).subspan(at, count), m);
        EXPECT_TRUE(added.has_value()) << added.error();
        return true;
    };
    for (std::size_t at = 0; deliver(2, at); at += 700) {
    }
    for (std::size_t at = 0; deliver(0, at) | deliver(1, at); at += 700) {
    }
    ASSERT_TRUE(spill.Finish().has_value());
    auto loaded = spill.Load(share.begin, share.end, box, cloud.origin, true, 2);
    ASSERT_TRUE(loaded.has_value()) << loaded.error();
    spbr::SplatBufferPart part;
    part.mortonBounds = box;
    part.subsetBegin = share.begin, part.subsetEnd = share.end;
    ExpectSameBuffer(*loaded, spbr::BuildSplatBuffer(cloud, m, kRepeat, kSeed, {}, part), "three sources");

    SplatSpill other(m, kRepeat, kSeed, 1, share);
    other.OpenInMemory();
    other.PlaceBySource(m, idStarts, 1);
    std::uint64_t notDrawn = 0;
    while (m[notDrawn] != 0) ++notDrawn;
    const spbr::Splat any{};
    auto refused = other.AddFrom(0, std::span(&notDrawn, 1), std::span(&any, 1), m);
    ASSERT_FALSE(refused.has_value());
    EXPECT_NE(refused.error().find("does not draw"), std::string::npos) << refused.error();
}

TEST(SplatSpill, AnInputThatChangedBetweenPassesIsAnError) {
    const PointCloud cloud = Building(5000);
    std::vector<std::uint16_t> m(cloud.Size(), 1);
    SplatSpill spill(m, kRepeat, kSeed, 1);
    auto file = io::TemporaryFile::Create(::testing::TempDir());
    ASSERT_TRUE(file.has_value());
    ASSERT_TRUE(spill.Open(std::move(*file), 1 << 20).has_value());
    PointCloud half = cloud;  // the first half only: Finish finds buckets short
    half.Resize(cloud.Size() / 2);
    ASSERT_TRUE(spill.Add(half, 0, m, true, 1).has_value());
    auto finished = spill.Finish();
    ASSERT_FALSE(finished.has_value());
    EXPECT_NE(finished.error().find("fewer points"), std::string::npos) << finished.error();
    // More points than the multiplicities know of.
    SplatSpill other(m, kRepeat, kSeed, 1);
    other.OpenInMemory();
    auto added = other.Add(cloud, 1, m, true, 1);
    ASSERT_FALSE(added.has_value());
    EXPECT_NE(added.error().find("more points"), std::string::npos) << added.error();
}

// The small render both tests compare with, and the in-core render of `path` (as
// `lucent render` reads it: from the file, not the cloud written).
RenderRequest SmallRequest() {
    RenderRequest r;
    r.width = 160, r.height = 120, r.repeat = kRepeat, r.threads = 2;
    return r;
}
Result<RenderResult> InCoreRenderOf(const std::filesystem::path& path, const RenderRequest& r) {
    auto cloud = io::ReadPointCloud(path);
    if (!cloud) return Fail(cloud.error());
    return RenderCloud(std::move(*cloud), r);
}

bool SameBits(const ImageRGB& a, const ImageRGB& b) {
    return a.width == b.width && a.height == b.height && std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * 4) == 0;
}

// The out-of-core render of `path` within `budget`, its groups read from the spill and
// then from the input again (no temporary folder): several groups, the in-core image.
void ExpectInCoreImageInGroups(const std::filesystem::path& path, const RenderRequest& r, const RenderResult& inCore,
                               std::uint64_t budget) {
    const std::filesystem::path input[1] = {path};
    for (const bool spill : {true, false}) {
        auto plan = PlanRenderMemory(input, r, budget, true);
        ASSERT_TRUE(plan.has_value()) << plan.error();
        if (spill) plan->tempFolder = ::testing::TempDir();
        std::string notes;
        JobControl job;
        job.note = [&](std::string_view note) { notes += std::string(note) + "\n"; };
        auto outOfCore = RenderOutOfCore(path, r, *plan, job);
        ASSERT_TRUE(outOfCore.has_value()) << outOfCore.error();
        EXPECT_TRUE(SameBits(inCore.image, outOfCore->image)) << (spill ? "spill" : "input") << "\n" << notes;
        EXPECT_EQ(outOfCore->report.points, inCore.report.points);
        EXPECT_EQ(outOfCore->report.clippedPoints, inCore.report.clippedPoints);
        EXPECT_EQ(outOfCore->report.draws, inCore.report.draws);
        EXPECT_EQ(notes.find("kept in a temporary file") != std::string::npos, spill) << notes;
        EXPECT_EQ(notes.find("1 group of") == std::string::npos, true) << "expected several groups:\n" << notes;
    }
}

TEST(OutOfCoreRender, GroupsFromTheSpillOrFromTheInputGiveTheInCoreImage) {
    const auto path = ProcessTempPath("ooc_groups.ply");
    ASSERT_TRUE(io::WritePly(Building(200000), path).has_value());
    const RenderRequest r = SmallRequest();
    auto inCore = InCoreRenderOf(path, r);
    ASSERT_TRUE(inCore.has_value()) << inCore.error();
    ExpectInCoreImageInGroups(path, r, *inCore, std::uint64_t(38) << 20);
    std::filesystem::remove(path);
}

TEST(OutOfCoreRender, PointsLeftOutAsNotFiniteGiveTheInCoreImageToo) {
    // The header's count is then not the finite points': the samples are drawn again.
    PointCloud cloud = Building(120000);
    for (std::size_t i = 0; i < cloud.Size(); i += 997) cloud.y[i] = std::numeric_limits<float>::quiet_NaN();
    const auto path = ProcessTempPath("ooc_not_finite.ply");
    ASSERT_TRUE(io::WritePly(cloud, path).has_value());
    const RenderRequest r = SmallRequest();
    auto inCore = InCoreRenderOf(path, r);
    ASSERT_TRUE(inCore.has_value()) << inCore.error();
    const std::filesystem::path input[1] = {path};
    auto plan = PlanRenderMemory(input, r, std::uint64_t(36) << 20, true);
    ASSERT_TRUE(plan.has_value()) << plan.error();
    plan->tempFolder = ::testing::TempDir();
    std::vector<std::string> warnings;
    JobControl job;
    job.warn = [&](std::string_view w) { warnings.emplace_back(w); };
    auto outOfCore = RenderOutOfCore(path, r, *plan, job);
    ASSERT_TRUE(outOfCore.has_value()) << outOfCore.error();
    EXPECT_EQ(outOfCore->report.points, inCore->report.points);
    EXPECT_LT(outOfCore->report.points, cloud.Size());
    // Said as the in-core render says it.
    const std::string said = "dropped " + std::to_string(cloud.Size() - outOfCore->report.points) +
                             " points with NaN or infinite coordinates";
    EXPECT_NE(std::find(warnings.begin(), warnings.end(), said), warnings.end()) << said;
    EXPECT_TRUE(SameBits(inCore->image, outOfCore->image));
    std::filesystem::remove(path);
}

TEST(OutOfCoreRender, AClipAndAColourRampGiveTheInCoreImageFromTheSpillOrTheInput) {
    // Points left out as not finite before the clip: the kept points' draws go by their
    // finite ids, their samples and percentiles by their place among the kept.
    PointCloud cloud = Building(150000);
    for (std::size_t i = 0; i < cloud.Size(); i += 1013) cloud.x[i] = std::numeric_limits<float>::infinity();
    const auto path = ProcessTempPath("ooc_clip.ply");
    ASSERT_TRUE(io::WritePly(cloud, path).has_value());
    RenderRequest r = SmallRequest();
    r.colour = ColourMode::Height;
    ClipSlab storey;
    storey.offset = 0.5, storey.thickness = 7;
    r.clip.slabs.push_back(storey);
    ClipSection cut;
    cut.normal = Eigen::Vector3d(1, 0.3, 0), cut.offset = 17;
    r.clip.sections.push_back(cut);
    auto inCore = InCoreRenderOf(path, r);
    ASSERT_TRUE(inCore.has_value()) << inCore.error();
    EXPECT_GT(inCore->report.clippedPoints, cloud.Size() / 10);
    ExpectInCoreImageInGroups(path, r, *inCore, std::uint64_t(37) << 20);
    std::filesystem::remove(path);
}

TEST(OutOfCoreRender, TilesAfterOneThatNeededAWiderHaloStartWithIt) {
    // A building with a sparse scatter of points through its whole length: the sparse
    // cells' 16 nearest reach past a one-cell halo in every tile. Once the first tile has
    // grown its halo, the tiles left are planned again with it: one pass more than the
    // tiles, where each tile used to need two. The image stays the in-core one.
    PointCloud cloud = Building(150000);
    const Bounds b = ComputeBounds(cloud);
    const std::size_t sparse = 3000, dense = cloud.Size();
    cloud.Resize(dense + sparse);
    for (std::size_t i = 0; i < sparse; ++i) {
        const auto at = [&](int axis, int salt) {
            const double u = double(HashIndex(std::uint64_t(salt), i) % 1000000) / 1e6;
            return float(b.min[axis] + u * (b.max[axis] - b.min[axis]));
        };
        cloud.x[dense + i] = at(0, 21), cloud.y[dense + i] = at(1, 22), cloud.z[dense + i] = at(2, 23);
        cloud.nx[dense + i] = 0, cloud.ny[dense + i] = 0, cloud.nz[dense + i] = 1;
    }
    const auto path = ProcessTempPath("ooc_sparse_halo.ply");
    ASSERT_TRUE(io::WritePly(cloud, path).has_value());
    const RenderRequest r = SmallRequest();
    auto inCore = InCoreRenderOf(path, r);
    ASSERT_TRUE(inCore.has_value()) << inCore.error();
    const std::filesystem::path input[1] = {path};
    auto plan = PlanRenderMemory(input, r, std::uint64_t(38) << 20, true);
    ASSERT_TRUE(plan.has_value()) << plan.error();
    plan->tempFolder = ::testing::TempDir();
    std::string notes;
    JobControl job;
    job.note = [&](std::string_view note) { notes += std::string(note) + "\n"; };
    auto outOfCore = RenderOutOfCore(path, r, *plan, job);
    ASSERT_TRUE(outOfCore.has_value()) << outOfCore.error();
    EXPECT_TRUE(SameBits(inCore->image, outOfCore->image)) << notes;
    int tiles = 0, passes = 0;
    const std::size_t at = notes.find("density in ");
    ASSERT_NE(at, std::string::npos) << notes;
    ASSERT_EQ(std::sscanf(notes.c_str() + at, "density in %d tiles (%d passes)", &tiles, &passes), 2) << notes;
    EXPECT_GE(tiles, 3) << notes;
    EXPECT_EQ(passes, tiles + 1) << notes;
    std::filesystem::remove(path);
}

}  // namespace
}  // namespace lucent::pipelines
