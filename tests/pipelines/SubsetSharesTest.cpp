// A render split by subset, as the MPI ranks run it: the shares' sums added up give
// RenderCloud's image bit for bit, with normals estimated or read, opacity control,
// overlays, any number of shares (more than L_R too) and any order of adding.
#include "lucent/pipelines/SubsetShares.h"

#include <cstring>

#include <gtest/gtest.h>

#include "lucent/core/Random.h"

namespace lucent::pipelines {
namespace {

// A 4 x 2 x 1 box surface with duplicated points of other colours (exact depth ties).
PointCloud TiedBox(std::size_t n, bool normals) {
    PointCloud c;
    c.origin = {500000.0, 4200000.0, 30.0};
    Rng rng(7);
    for (std::size_t i = 0; i < n; ++i) {
        const int axis = int(i % 6) / 2;
        float p[3] = {4 * rng.Uniform(0.f, 1.f), 2 * rng.Uniform(0.f, 1.f), rng.Uniform(0.f, 1.f)};
        const float size[3] = {4, 2, 1};
        p[axis] = i % 2 ? size[axis] : 0.f;
        const int copies = i % 7 == 0 ? 2 : 1;
        for (int k = 0; k < copies; ++k) {
            c.x.push_back(p[0]), c.y.push_back(p[1]), c.z.push_back(p[2]);
            c.rgba.push_back(k ? PackRgb(30, 60, 220) : PackRgb(200, 150, 100));
            if (normals)
                c.nx.push_back(axis == 0 ? 1.f : 0.f), c.ny.push_back(axis == 1 ? 1.f : 0.f),
                    c.nz.push_back(axis == 2 ? 1.f : 0.f);
        }
    }
    return c;
}

bool SameBits(const ImageRGB& a, const ImageRGB& b) {
    return a.width == b.width && a.height == b.height && std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * 4) == 0;
}

ImageRGB ImageOfParts(const PointCloud& cloud, const RenderRequest& r, int parts, bool reverse) {
    spbr::SubsetSums total(r.width, r.height, r.repeat);
    RenderReport report;
    std::size_t draws = 0;
    for (int k = 0; k < parts; ++k) {
        const int part = reverse ? parts - 1 - k : k;
        auto share = RenderShare(cloud, r, EvenShare(r.repeat, part, parts));
        EXPECT_TRUE(share.has_value()) << share.error();
        if (!share) return {};
        EXPECT_TRUE(total.Add(share->sums).has_value());
        draws += share->report.draws;
        if (part == 0) report = share->report;
    }
    EXPECT_EQ(total.SubsetsDrawn(), r.repeat);
    auto whole = RenderCloud(cloud, r);
    EXPECT_TRUE(whole.has_value());
    if (whole) {
        EXPECT_EQ(draws, whole->report.draws);
    }
    return ImageOfShares(total, r, report);
}

TEST(SubsetShares, EvenShareCoversTheSubsetsInOrder) {
    for (const int parts : {1, 2, 3, 7, 100, 130}) {
        int next = 0;
        for (int p = 0; p < parts; ++p) {
            const SubsetShare s = EvenShare(100, p, parts);
            EXPECT_EQ(s.begin, next);
            EXPECT_GE(s.end - s.begin, 100 / parts);
            EXPECT_LE(s.end - s.begin, 100 / parts + 1);
            next = s.end;
        }
        EXPECT_EQ(next, 100);
    }
    EXPECT_EQ(EvenShare(100, 0, 3).end, 34);
    EXPECT_EQ(EvenShare(100, 2, 3).begin, 67);
}

struct Case {
    const char* name;
    bool normals, ortho;
    int parts, repeat;
};

class SplitBySubset : public ::testing::TestWithParam<Case> {};

TEST_P(SplitBySubset, SharesAddUpToTheWholeImage) {
    const Case& c = GetParam();
    const PointCloud cloud = TiedBox(40000, c.normals);
    RenderRequest r;
    r.width = 96, r.height = 72, r.repeat = c.repeat, r.threads = 2;
    if (c.ortho) r.orthographic = true, r.scaleBar = true;  // the overlay is drawn once, on the sum
    auto whole = RenderCloud(cloud, r);
    ASSERT_TRUE(whole.has_value()) << whole.error();
    EXPECT_TRUE(SameBits(ImageOfParts(cloud, r, c.parts, false), whole->image));
    EXPECT_TRUE(SameBits(ImageOfParts(cloud, r, c.parts, true), whole->image));
}

INSTANTIATE_TEST_SUITE_P(Cases, SplitBySubset,
                         ::testing::Values(Case{"OneShare", true, false, 1, 40}, Case{"TwoShares", true, false, 2, 40},
                                           Case{"ThreeSharesNormalsEstimated", false, false, 3, 40},
                                           Case{"ThreeSharesOrthoScaleBar", true, true, 3, 41},
                                           Case{"MoreSharesThanSubsets", false, false, 5, 3}),
                         [](const ::testing::TestParamInfo<Case>& p) { return p.param.name; });

TEST(SubsetShares, AnEmptyShareHasZeroSums) {
    RenderRequest r;
    r.width = 8, r.height = 6, r.repeat = 2;
    auto share = RenderShare(TiedBox(100, true), r, EvenShare(2, 2, 3));
    ASSERT_TRUE(share.has_value());
    EXPECT_EQ(share->sums.SubsetsDrawn(), 0);
    EXPECT_EQ(share->report.draws, 0u);
    for (const std::uint32_t v : share->sums.values) ASSERT_EQ(v, 0u);
}

TEST(SubsetShares, RefusesTheGpuBackEnd) {
    RenderRequest r;
    r.backend = Backend::Gpu;
    EXPECT_EQ(RenderShare(TiedBox(100, true), r, {0, 0}).error(),
              "backend: a render split by subset runs on the CPU back end");
}

}  // namespace
}  // namespace lucent::pipelines
