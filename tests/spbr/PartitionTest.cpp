// A cloud rendered in parts gives the image of the whole, bit for bit: split the L_R
// subsets into two ranges, build each range's buffer from only the points drawn in it
// (keeping their whole-cloud ids and the whole cloud's Morton box), render each, add
// the integer sums and resolve. The scene is built to make any dependence on the
// partition show: exact depth ties (duplicated points of different colours, a flat
// floor seen from straight above), multiplicities up to 6 from opacity control, and
// fractional point sizes (so the size draws matter).
#include <cstring>

#include <gtest/gtest.h>

#include "../render_cpu/TestScenes.h"
#include "lucent/render_cpu/StochasticRenderer.h"
#include "lucent/spbr/OpacityControl.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/spbr/SubsetSums.h"

namespace lucent::spbr {
namespace {

constexpr int kRepeat = 24;
constexpr std::uint64_t kSeed = 11;

PointCloud TieScene() {
    PointCloud c;
    render_cpu::testing::AddHorizontalRect(c, 30000, -4, 4, -4, 4, 0, PackRgb(200, 40, 40), 1);
    render_cpu::testing::AddHorizontalRect(c, 8000, -2, 2, -2, 2, 1, PackRgb(40, 200, 40), 2, true);
    // Every tenth floor point again, in another colour: ties at equal depth everywhere.
    const std::size_t floor = 30000;
    for (std::size_t i = 0; i < floor; i += 10) {
        c.x.push_back(c.x[i]), c.y.push_back(c.y[i]), c.z.push_back(c.z[i]);
        c.rgba.push_back(PackRgb(40, 40, 220));
        c.nx.push_back(0), c.ny.push_back(0), c.nz.push_back(1);
    }
    return c;
}

std::vector<std::uint16_t> Multiplicities(const PointCloud& cloud, double crossSection) {
    OpacityOptions o;
    o.opacity = 0.6, o.crossSection = crossSection, o.repeat = kRepeat, o.seed = kSeed;
    auto m = MultiplicitiesForOpacity(EstimateAreaPerPoint(cloud), o);
    EXPECT_TRUE(m.has_value());
    return {m->perPoint.begin(), m->perPoint.end()};
}

FrameSettings Frame(bool orthographic) {
    FrameSettings f;
    if (orthographic) {
        f.camera = render_cpu::testing::TopDownOrtho(10, 120);
    } else {
        f.camera.eye = {3, -7, 6}, f.camera.lookAt = {0, 0, 0.5}, f.camera.up = {0, 0, 1};
        f.camera.width = 150, f.camera.height = 110;
    }
    f.crossSection = DefaultCrossSection(f.camera, orthographic ? 1.6 : 2.3);  // mean m of about 3 in both
    f.seed = 5;
    return f;
}

SubsetSums SumsOf(const SplatBuffer& buffer, const FrameSettings& f) {
    render_cpu::StochasticRenderer renderer(buffer);
    renderer.Begin(f);
    renderer.RenderSubsets(0, kRepeat);
    return renderer.Sums();
}

bool SameBits(const ImageRGB& a, const ImageRGB& b) {
    return a.width == b.width && a.height == b.height && std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * 4) == 0;
}

// Whether the point with global id `id` and multiplicity m is drawn in [begin, end).
bool DrawnIn(std::uint64_t id, int m, int begin, int end) {
    const int f = int(FirstSubsetOf(kSeed, id, kRepeat));
    for (int t = 0; t < m; ++t)
        if (int((f + t) % kRepeat) >= begin && int((f + t) % kRepeat) < end) return true;
    return false;
}

// The whole cloud and its image, for one view (the parameter: orthographic or not).
class Partition : public ::testing::TestWithParam<bool> {
protected:
    void SetUp() override {
        f = Frame(GetParam());
        m = Multiplicities(cloud, f.crossSection);
        whole = BuildSplatBuffer(cloud, m, kRepeat, kSeed);
        render_cpu::StochasticRenderer renderer(whole);
        expected = renderer.Render(f);
        wholeSums = renderer.Sums();
    }
    const PointCloud cloud = TieScene();
    FrameSettings f;
    std::vector<std::uint16_t> m;
    SplatBuffer whole;
    ImageRGB expected;
    SubsetSums wholeSums;
};

TEST_P(Partition, TwoSubsetRangesAddUpToTheWholeImage) {
    // The sums resolve to the renderer's own image.
    EXPECT_TRUE(SameBits(Resolve(wholeSums, f.shading.background), expected));

    for (const int split : {1, 9, 23}) {
        SCOPED_TRACE(split);
        SplatBufferPart firstPart, secondPart;
        firstPart.subsetBegin = 0, firstPart.subsetEnd = split;
        secondPart.subsetBegin = split, secondPart.subsetEnd = kRepeat;
        const SplatBuffer first = BuildSplatBuffer(cloud, m, kRepeat, kSeed, {}, firstPart);
        const SplatBuffer second = BuildSplatBuffer(cloud, m, kRepeat, kSeed, {}, secondPart);
        EXPECT_LT(first.splats.size(), whole.splats.size());
        EXPECT_LT(second.splats.size(), whole.splats.size());
        EXPECT_EQ(first.DrawCount() + second.DrawCount(), whole.DrawCount());
        EXPECT_GT(first.splats.size() + second.splats.size(), whole.splats.size());  // m > 1: in both
        SubsetSums sums = SumsOf(first, f);
        EXPECT_EQ(sums.SubsetsDrawn(), split);
        ASSERT_TRUE(sums.Add(SumsOf(second, f)).has_value());
        EXPECT_EQ(sums.SubsetsDrawn(), kRepeat);
        EXPECT_TRUE(SameBits(Resolve(sums, f.shading.background), expected));
    }
}

// The parts as separate clouds, as out-of-core groups or MPI ranks would hold them: only
// the points drawn in the range, their whole-cloud ids, the whole cloud's Morton box.
TEST_P(Partition, PartsHeldAsSeparateCloudsGiveTheWholeImage) {
    const Bounds box = ComputeBounds(cloud);
    SubsetSums total(f.camera.width, f.camera.height, kRepeat);
    const int ranges[][2] = {{0, 7}, {7, 8}, {8, kRepeat}};
    for (const auto& [begin, end] : ranges) {
        PointCloud part;
        part.origin = cloud.origin;
        std::vector<std::uint64_t> ids;
        std::vector<std::uint16_t> partM;
        for (std::size_t i = 0; i < cloud.Size(); ++i) {
            if (m[i] == 0 || !DrawnIn(i, m[i], begin, end)) continue;
            part.x.push_back(cloud.x[i]), part.y.push_back(cloud.y[i]), part.z.push_back(cloud.z[i]);
            part.rgba.push_back(cloud.rgba[i]);
            part.nx.push_back(cloud.nx[i]), part.ny.push_back(cloud.ny[i]), part.nz.push_back(cloud.nz[i]);
            ids.push_back(i), partM.push_back(m[i]);
        }
        SplatBufferPart layout;
        layout.ids = ids, layout.mortonBounds = box, layout.subsetBegin = begin, layout.subsetEnd = end;
        const SplatBuffer buffer = BuildSplatBuffer(part, partM, kRepeat, kSeed, {}, layout);
        EXPECT_EQ(buffer.splats.size(), part.Size());
        ASSERT_TRUE(total.Add(SumsOf(buffer, f)).has_value());
    }
    EXPECT_TRUE(SameBits(Resolve(total, f.shading.background), expected));
}

INSTANTIATE_TEST_SUITE_P(Views, Partition, ::testing::Values(true, false),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "Orthographic" : "Perspective"; });

TEST(SubsetSums, RefuseToAddOverlappingSubsetsOrOtherSizes) {
    SubsetSums a(4, 3, 10), b(4, 3, 10), c(5, 3, 10);
    a.drawn[2] = true, b.drawn[2] = true;
    a.values[0] = 7;
    EXPECT_FALSE(a.Add(b).has_value());
    EXPECT_FALSE(a.Add(c).has_value());
    EXPECT_EQ(a.values[0], 7u);
    b.drawn[2] = false, b.drawn[3] = true, b.values[0] = 5;
    ASSERT_TRUE(a.Add(b).has_value());
    EXPECT_EQ(a.values[0], 12u);
    EXPECT_EQ(a.SubsetsDrawn(), 2);
}

// Resolve: (sum + uncovered x background) / subsets drawn.
TEST(SubsetSums, ResolveAveragesWithTheBackgroundWhereUncovered) {
    SubsetSums s(2, 1, 4);
    s.drawn = {true, true, true, true};
    s.values = {65535, 0, 0, 2, 0, 0, 0, 0};  // pixel 0: red in 2 of 4 subsets; pixel 1: none
    const ImageRGB img = Resolve(s, Eigen::Vector3f(0, 0, 1));
    EXPECT_FLOAT_EQ(img.At(0, 0).x(), 0.25f);
    EXPECT_FLOAT_EQ(img.At(0, 0).z(), 0.5f);
    EXPECT_FLOAT_EQ(img.At(1, 0).z(), 1.f);
    const ImageRGB none = Resolve(SubsetSums(2, 1, 4), Eigen::Vector3f(0.5f, 0, 0));
    EXPECT_FLOAT_EQ(none.At(1, 0).x(), 0.5f);
}

// A part of a cloud whose ids start at an offset draws its points in the subsets the
// whole cloud draws them in.
TEST(SplatBufferPart, PointsKeepTheirSubsetsUnderAnIdOffset) {
    const PointCloud cloud = TieScene();
    const std::size_t half = cloud.Size() / 2;
    PointCloud tail;
    for (std::size_t i = half; i < cloud.Size(); ++i) {
        tail.x.push_back(cloud.x[i]), tail.y.push_back(cloud.y[i]), tail.z.push_back(cloud.z[i]);
        tail.rgba.push_back(cloud.rgba[i]);
    }
    SplatBufferPart offset;
    offset.firstId = half;
    const SplatBuffer part = BuildSplatBuffer(tail, {}, kRepeat, kSeed, {}, offset);
    std::size_t checked = 0;
    for (int j = 0; j < kRepeat; ++j)
        part.ForEachRangeOfSubset(j, [&](std::size_t b, std::size_t e) {
            for (std::size_t k = b; k < e; ++k) ++checked;
        });
    ASSERT_EQ(checked, tail.Size());
    // Bucket sizes match the whole cloud's counts of ids >= half per first subset.
    std::vector<std::size_t> expected(kRepeat, 0);
    for (std::size_t i = half; i < cloud.Size(); ++i) ++expected[FirstSubsetOf(kSeed, i, kRepeat)];
    for (int j = 0; j < kRepeat; ++j)
        EXPECT_EQ(part.groups[0].bucketStart[std::size_t(j) + 1] - part.groups[0].bucketStart[std::size_t(j)],
                  expected[std::size_t(j)]);
}

}  // namespace
}  // namespace lucent::spbr
