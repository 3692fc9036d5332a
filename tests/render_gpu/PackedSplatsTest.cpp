#include "lucent/render_gpu/PackedSplats.h"

#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "../render_cpu/TestScenes.h"
#include "lucent/core/Random.h"

namespace lucent::render_gpu {
namespace {

TEST(PackedSplats, OctahedralNormalsRoundTripWithinATenthOfAMilliradian) {
    Rng rng(7);
    const auto g = [&] { return float(rng.Gauss()); };
    double worst = 0;
    for (int i = 0; i < 100000; ++i) {
        const Eigen::Vector3f n = Eigen::Vector3f{g(), g(), g()}.normalized();
        const auto e = OctEncode(n);
        const Eigen::Vector3f back = OctDecode(e[0], e[1]);
        const Eigen::Vector3d a = n.cast<double>(), b = back.cast<double>();
        worst = std::max(worst, std::atan2(a.cross(b).norm(), a.dot(b)));
    }
    EXPECT_LT(worst, 1e-4);
    for (const Eigen::Vector3f& axis : {Eigen::Vector3f(0, 0, -1), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, -1, 0)}) {
        const auto e = OctEncode(axis);
        EXPECT_GT(OctDecode(e[0], e[1]).dot(axis), 0.99999f);
    }
}

TEST(PackedSplats, PositionsDecodeWithinHalfAStepOfTheirChunkBox) {
    PointCloud cloud;
    render_cpu::testing::AddHorizontalRect(cloud, 50000, -50, 50, -20, 20, 3, PackRgb(1, 2, 3), 3);
    render_cpu::testing::AddHorizontalRect(cloud, 50000, 0, 1, 0, 1, -7, PackRgb(4, 5, 6), 4);
    const spbr::SplatBuffer buffer = spbr::BuildSplatBuffer(cloud, {}, 10, 1);
    const PackedSplats packed = PackSplats(buffer);
    ASSERT_EQ(packed.splats.size(), buffer.splats.size());
    EXPECT_EQ(packed.chunks.size(), (buffer.splats.size() + kChunkPoints - 1) / kChunkPoints);
    EXPECT_EQ(packed.drawKeys.size(), buffer.splats.size());
    EXPECT_EQ(packed.MemoryBytes(), packed.splats.size() * 20 + packed.chunks.size() * 32);
    double worst = 0, maxStep = 0;
    for (std::size_t i = 0; i < buffer.splats.size(); ++i) {
        const auto& s = buffer.splats[i];
        const Eigen::Vector3f p = DecodePosition(packed, i);
        const ChunkBox& box = packed.chunks[i >> kChunkShift];
        for (int d = 0; d < 3; ++d) {
            const double err = std::abs(double(p[d]) - double((&s.x)[d]));
            EXPECT_LE(err, 0.5 * box.step[d] + 1e-5) << "splat " << i << " axis " << d;
            worst = std::max(worst, err);
            maxStep = std::max(maxStep, double(box.step[d]));
        }
        EXPECT_EQ(packed.splats[i].rgba, s.rgba);
        EXPECT_EQ(packed.splats[i].position[3], 1);
    }
    // Morton-ordered chunks are much smaller than the cloud (100 m / 65535 = 1.5 mm).
    EXPECT_LT(worst, 100.0 / 65535.0);
}

}  // namespace
}  // namespace lucent::render_gpu
