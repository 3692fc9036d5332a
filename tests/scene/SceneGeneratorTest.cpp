#include "lucent/scene/SceneGenerator.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

namespace lucent::scene {
namespace {

PointCloud Generate(SceneKind kind, std::size_t points, std::uint64_t seed = 7, bool normals = false,
                    int threads = 0, std::optional<double> noise = std::nullopt) {
    SceneOptions options;
    options.kind = kind;
    options.points = points;
    options.seed = seed;
    options.normals = normals;
    options.threads = threads;
    options.noiseSigmaM = noise;
    auto cloud = GenerateScene(options);
    LUCENT_CHECK(cloud.has_value());
    return std::move(cloud).value();
}

const std::vector<std::uint8_t>& Parts(const PointCloud& cloud) {
    const Attribute* part = cloud.FindAttribute(kPartAttribute);
    LUCENT_CHECK(part && part->Type() == ScalarType::UInt8);
    return part->As<std::uint8_t>();
}

// Whether p lies on surface s (within float rounding of coordinates up to ~20 m).
bool OnSurface(const Surface& s, const Eigen::Vector3d& p) {
    const Eigen::Vector3d r = p - s.corner;
    if (std::abs(r.dot(s.Normal())) > 2e-5) return false;
    Eigen::Matrix2d gram;
    gram << s.edgeU.dot(s.edgeU), s.edgeU.dot(s.edgeV), s.edgeU.dot(s.edgeV), s.edgeV.dot(s.edgeV);
    const Eigen::Vector2d ab = gram.inverse() * Eigen::Vector2d(s.edgeU.dot(r), s.edgeV.dot(r));
    const double eps = 1e-5;
    if (ab.x() < -eps || ab.y() < -eps || ab.x() > 1 + eps || ab.y() > 1 + eps) return false;
    return s.shape == Shape::Parallelogram || ab.x() + ab.y() <= 1 + eps;
}

class EveryScene : public ::testing::TestWithParam<SceneKind> {};

TEST_P(EveryScene, GeneratesExactlyTheRequestedNumberOfPoints) {
    for (std::size_t n : {std::size_t(1), std::size_t(12345), kChunkPoints, kChunkPoints + 1, 3 * kChunkPoints - 7}) {
        const PointCloud cloud = Generate(GetParam(), n);
        EXPECT_EQ(cloud.Size(), n);
        EXPECT_TRUE(cloud.Validate());
        EXPECT_EQ(cloud.rgba.size(), n);
        EXPECT_EQ(Parts(cloud).size(), n);
    }
}

TEST_P(EveryScene, UsesTheDefaultPointCountWhenNoneIsGiven) {
    if (GetParam() == SceneKind::Building) GTEST_SKIP() << "2M points: covered by the cube and the plane";
    SceneOptions options;
    options.kind = GetParam();
    auto cloud = GenerateScene(options);
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), DefaultPointCount(GetParam()));
}

TEST_P(EveryScene, EveryPointLiesOnADescribedSurfaceAndCarriesItsNormal) {
    const SceneDescription scene = Describe(GetParam());
    const PointCloud cloud = Generate(GetParam(), 20'000, 3, /*normals=*/true, 0, /*noise=*/0.0);
    ASSERT_TRUE(cloud.HasNormals());
    const auto& part = Parts(cloud);
    for (std::size_t i = 0; i < cloud.Size(); ++i) {
        const Eigen::Vector3d p = cloud.Local(i).cast<double>();
        const Eigen::Vector3d n(cloud.nx[i], cloud.ny[i], cloud.nz[i]);
        ASSERT_NEAR(n.norm(), 1.0, 1e-6) << "point " << i;
        const bool found = std::any_of(scene.surfaces.begin(), scene.surfaces.end(), [&](const Surface& s) {
            return std::uint8_t(s.material.part) == part[i] && (s.Normal() - n).norm() < 1e-6 && OnSurface(s, p);
        });
        ASSERT_TRUE(found) << "point " << i << " at " << p.transpose() << " normal " << n.transpose();
    }
}

TEST_P(EveryScene, SameSeedGivesIdenticalCloudsOnOneAndTwoThreads) {
    const std::size_t n = 3 * kChunkPoints + 100;
    const PointCloud one = Generate(GetParam(), n, 42, true, 1);
    const PointCloud two = Generate(GetParam(), n, 42, true, 2);
    EXPECT_EQ(one.x, two.x);
    EXPECT_EQ(one.y, two.y);
    EXPECT_EQ(one.z, two.z);
    EXPECT_EQ(one.rgba, two.rgba);
    EXPECT_EQ(one.nx, two.nx);
    EXPECT_EQ(one.ny, two.ny);
    EXPECT_EQ(one.nz, two.nz);
    EXPECT_EQ(Parts(one), Parts(two));
}

TEST_P(EveryScene, DifferentSeedsGiveDifferentClouds) {
    const PointCloud a = Generate(GetParam(), 1000, 1);
    const PointCloud b = Generate(GetParam(), 1000, 2);
    std::size_t same = 0;
    for (std::size_t i = 0; i < a.Size(); ++i) same += a.x[i] == b.x[i] && a.y[i] == b.y[i];
    EXPECT_EQ(same, 0u);
}

TEST_P(EveryScene, WritesNormalsOnlyWhenAsked) {
    EXPECT_FALSE(Generate(GetParam(), 100).HasNormals());
    EXPECT_TRUE(Generate(GetParam(), 100, 7, true).HasNormals());
}

INSTANTIATE_TEST_SUITE_P(Scenes, EveryScene, ::testing::Values(SceneKind::Cube, SceneKind::Building, SceneKind::Plane),
                         [](const auto& testInfo) { return std::string(Name(testInfo.param)); });

TEST(PlaneScene, FillsItsSquareAtZeroWithOneColourAndNormalUp) {
    const PointCloud cloud = Generate(SceneKind::Plane, 100'000, 7, true);
    const Bounds b = ComputeBounds(cloud);
    EXPECT_GE(b.min.x(), -5.f);
    EXPECT_LE(b.max.x(), 5.f);
    EXPECT_GE(b.min.y(), -5.f);
    EXPECT_LE(b.max.y(), 5.f);
    EXPECT_LT(b.min.x(), -4.99f);
    EXPECT_GT(b.max.x(), 4.99f);
    EXPECT_EQ(b.min.z(), 0.f);
    EXPECT_EQ(b.max.z(), 0.f);
    for (std::size_t i = 0; i < cloud.Size(); ++i) {
        ASSERT_EQ(cloud.rgba[i], cloud.rgba[0]);
        ASSERT_EQ(cloud.nz[i], 1.f);
    }
}

TEST(PlaneScene, IsUniformOverItsQuadrants) {
    const PointCloud cloud = Generate(SceneKind::Plane, 400'000);
    std::size_t counts[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < cloud.Size(); ++i) ++counts[(cloud.x[i] >= 0) + 2 * (cloud.y[i] >= 0)];
    for (std::size_t c : counts) EXPECT_NEAR(double(c), 100'000.0, 1'500.0);  // sd ~ 274
}

TEST(PlaneScene, NoiseSigmaMatchesTheZSpread) {
    for (double sigma : {0.002, 0.01, 0.05}) {
        const PointCloud cloud = Generate(SceneKind::Plane, 200'000, 11, false, 0, sigma);
        double sum = 0, sumSquares = 0;
        for (float z : cloud.z) sum += z, sumSquares += double(z) * z;
        const double n = double(cloud.Size()), mean = sum / n;
        const double sd = std::sqrt(sumSquares / n - mean * mean);
        EXPECT_NEAR(sd, sigma, 0.02 * sigma) << "sigma " << sigma;  // standard error 0.16%
        EXPECT_NEAR(mean, 0.0, 0.01 * sigma);
    }
}

TEST(PlaneScene, HasNoNoiseByDefault) {
    EXPECT_EQ(DefaultNoiseSigmaM(SceneKind::Plane), 0.0);
    EXPECT_EQ(DefaultNoiseSigmaM(SceneKind::Building), 0.005);
}

TEST(CubeScene, FillsTheUnitCubeCentredOnTheOrigin) {
    const PointCloud cloud = Generate(SceneKind::Cube, 100'000);
    const Bounds b = ComputeBounds(cloud);
    for (int a = 0; a < 3; ++a) {
        EXPECT_GE(b.min[a], -0.5f);
        EXPECT_LT(b.min[a], -0.499f);
        EXPECT_LE(b.max[a], 0.5f);
        EXPECT_GT(b.max[a], 0.499f);
    }
}

TEST(CubeScene, HasAnInternalHorizontalPlateAVerticalWallAndABoxInDistinctColours) {
    const PointCloud cloud = Generate(SceneKind::Cube, 100'000, 7, true);
    const auto& part = Parts(cloud);
    std::map<std::uint8_t, std::uint32_t> colourOfPart;
    std::map<std::uint8_t, std::size_t> count;
    for (std::size_t i = 0; i < cloud.Size(); ++i) {
        ++count[part[i]];
        colourOfPart[part[i]] = cloud.rgba[i];
        if (part[i] == std::uint8_t(Part::CubePlate)) {
            ASSERT_EQ(cloud.z[i], 0.f);
            ASSERT_EQ(cloud.nz[i], 1.f);
        }
        if (part[i] == std::uint8_t(Part::CubeWall)) {
            ASSERT_EQ(cloud.x[i], 0.f);
            ASSERT_LE(cloud.z[i], 0.f);
        }
    }
    // Areas: shell 6, plate 1, wall 0.5, box 0.64 m^2 of 8.14.
    EXPECT_NEAR(double(count[std::uint8_t(Part::CubeShell)]) / 100'000.0, 6.0 / 8.14, 0.01);
    EXPECT_NEAR(double(count[std::uint8_t(Part::CubePlate)]) / 100'000.0, 1.0 / 8.14, 0.01);
    EXPECT_NEAR(double(count[std::uint8_t(Part::CubeWall)]) / 100'000.0, 0.5 / 8.14, 0.01);
    EXPECT_NEAR(double(count[std::uint8_t(Part::CubeInnerBox)]) / 100'000.0, 0.64 / 8.14, 0.01);
    std::set<std::uint32_t> colours;
    for (auto [p, c] : colourOfPart) colours.insert(c);
    EXPECT_EQ(colours.size(), 4u);
}

TEST(BuildingScene, SpansItsFootprintAndRidgeHeight) {
    const PointCloud cloud = Generate(SceneKind::Building, 200'000, 7, false, 0, 0.0);
    const Bounds b = ComputeBounds(cloud);
    // The roof overhangs the 20 m x 12 m walls by 0.3 m at the gables and 0.5 m at the
    // eaves; the chimney tops out at 9.5 m, the ground floor is at 0.
    EXPECT_NEAR(b.min.x(), -0.3f, 0.01f);
    EXPECT_NEAR(b.max.x(), 20.3f, 0.01f);
    EXPECT_NEAR(b.min.y(), -0.5f, 0.01f);
    EXPECT_NEAR(b.max.y(), 12.5f, 0.01f);
    EXPECT_EQ(b.min.z(), 0.f);
    EXPECT_NEAR(b.max.z(), 9.5f, 0.01f);
}

TEST(BuildingScene, HasPointsOnFloorsWallsRoofAndStairs) {
    const PointCloud cloud = Generate(SceneKind::Building, 200'000, 7, true);
    const auto& part = Parts(cloud);
    std::map<Part, std::size_t> count;
    for (std::size_t i = 0; i < cloud.Size(); ++i) ++count[Part(part[i])];
    for (Part p : {Part::Floor, Part::Ceiling, Part::OuterWall, Part::InnerWall, Part::Roof})
        EXPECT_GT(count[p], 10'000u) << int(p);
    EXPECT_GT(count[Part::Stairs], 500u);  // about 15 of 2,300 m^2
    std::size_t known = 0;
    for (Part p : {Part::Floor, Part::Ceiling, Part::OuterWall, Part::InnerWall, Part::Roof, Part::Stairs})
        known += count[p];
    EXPECT_EQ(known, cloud.Size());
}

TEST(BuildingScene, StairTreadsClimbFromTheGroundFloorToTheUpperFloor) {
    const PointCloud cloud = Generate(SceneKind::Building, 400'000, 7, true, 0, 0.0);
    const auto& part = Parts(cloud);
    std::set<float> treadHeights;
    for (std::size_t i = 0; i < cloud.Size(); ++i)
        if (part[i] == std::uint8_t(Part::Stairs) && cloud.nz[i] == 1.f) treadHeights.insert(cloud.z[i]);
    ASSERT_EQ(treadHeights.size(), 15u);
    EXPECT_NEAR(*treadHeights.begin(), 0.1875f, 1e-5f);
    EXPECT_NEAR(*treadHeights.rbegin(), 2.8125f, 1e-5f);
}

TEST(BuildingScene, IsDenserNearAScannerStationThanFarFromAll) {
    // Two 1 m x 1 m patches of the ground floor (z = 0): under the living-room station
    // and in the far corner of the south-east room. Their density ratio must follow the
    // documented weight, floor + sum min(1, (R / d)^2), at the patch centres.
    const ScanDensity density = DescribeBuilding().density;
    const auto weight = [&](const Eigen::Vector3d& p) {
        double w = density.floorWeight;
        for (const auto& s : density.stationsM)
            w += std::min(1.0, density.fullDensityRadiusM * density.fullDensityRadiusM / (p - s).squaredNorm());
        return w;
    };
    const Eigen::Vector3d nearCentre(4.15, 3.6, 0.0), farCentre(19.1, 0.9, 0.0);
    const double expectedRatio = weight(nearCentre) / weight(farCentre);
    ASSERT_GT(expectedRatio, 2.0);

    const PointCloud cloud = Generate(SceneKind::Building, 1'000'000, 7, false, 0, 0.0);
    const auto& part = Parts(cloud);
    const auto inPatch = [&](std::size_t i, const Eigen::Vector3d& c) {
        return std::abs(cloud.x[i] - float(c.x())) < 0.5f && std::abs(cloud.y[i] - float(c.y())) < 0.5f;
    };
    double nearCount = 0, farCount = 0;
    for (std::size_t i = 0; i < cloud.Size(); ++i) {
        if (part[i] != std::uint8_t(Part::Floor) || cloud.z[i] != 0.f) continue;
        nearCount += inPatch(i, nearCentre);
        farCount += inPatch(i, farCentre);
    }
    ASSERT_GT(farCount, 100);
    // The weight varies over a patch, so allow 15% (counting noise alone is ~6%).
    EXPECT_NEAR(nearCount / farCount, expectedRatio, 0.15 * expectedRatio) << nearCount << " vs " << farCount;
}

TEST(SceneKind, ParsesNamesAndRejectsUnknownOnes) {
    EXPECT_EQ(*ParseSceneKind("building"), SceneKind::Building);
    EXPECT_EQ(*ParseSceneKind("cube"), SceneKind::Cube);
    EXPECT_EQ(*ParseSceneKind("plane"), SceneKind::Plane);
    auto bad = ParseSceneKind("castle");
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error(), "unknown scene 'castle' (expected cube, building or plane)");
}

TEST(GenerateScene, RejectsZeroPointsAndNegativeNoise) {
    SceneOptions options;
    options.kind = SceneKind::Cube;
    options.points = 0;
    auto zero = GenerateScene(options);
    ASSERT_FALSE(zero);
    EXPECT_EQ(zero.error(), "cube: point count must be positive, got 0");
    options.points = 10;
    options.noiseSigmaM = -0.01;
    auto negative = GenerateScene(options);
    ASSERT_FALSE(negative);
    EXPECT_EQ(negative.error(), "cube: noise sigma must be a non-negative number of metres, got -0.01");
}

}  // namespace
}  // namespace lucent::scene
