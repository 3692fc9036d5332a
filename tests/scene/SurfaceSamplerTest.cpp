#include "lucent/scene/SurfaceSampler.h"

#include <cmath>

#include <gtest/gtest.h>

namespace lucent::scene {
namespace {

SceneDescription Square(double sizeM) {
    SceneDescription scene;
    scene.name = "square";
    Material m;
    m.rgba = PackRgb(10, 20, 30);
    scene.surfaces.push_back(Quad({0, 0, 0}, {sizeM, 0, 0}, {0, sizeM, 0}, Eigen::Vector3d::UnitZ(), m));
    return scene;
}

TEST(Surface, QuadOrientsItsNormalTowardsTheFacingSide) {
    const Material m;
    const Surface up = Quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, m);
    const Surface down = Quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}, m);
    EXPECT_EQ(up.Normal(), Eigen::Vector3d(0, 0, 1));
    EXPECT_EQ(down.Normal(), Eigen::Vector3d(0, 0, -1));
    EXPECT_DOUBLE_EQ(Triangle({0, 0, 0}, {2, 0, 0}, {0, 0, 3}, {0, -1, 0}, m).Area(), 3.0);
}

TEST(SurfaceSampler, TrianglePointsStayInsideAndCentreOnTheCentroid) {
    SceneDescription scene;
    scene.name = "triangle";
    scene.surfaces.push_back(Triangle({0, 0, 0}, {3, 0, 0}, {0, 3, 0}, {0, 0, 1}, Material{}));
    SampleOptions options;
    options.points = 200'000;
    auto cloud = SampleSurfaces(scene, options);
    ASSERT_TRUE(cloud) << cloud.error();
    double sx = 0, sy = 0;
    for (std::size_t i = 0; i < cloud->Size(); ++i) {
        ASSERT_GE(cloud->x[i], 0.f);
        ASSERT_GE(cloud->y[i], 0.f);
        ASSERT_LE(cloud->x[i] + cloud->y[i], 3.0f + 1e-5f);
        sx += cloud->x[i], sy += cloud->y[i];
    }
    // Uniform over the triangle: the mean is the centroid (1, 1); its standard error
    // here is about 0.0016.
    EXPECT_NEAR(sx / double(cloud->Size()), 1.0, 0.01);
    EXPECT_NEAR(sy / double(cloud->Size()), 1.0, 0.01);
}

TEST(SurfaceSampler, SplitsPointsBetweenSurfacesByArea) {
    SceneDescription scene = Square(1.0);
    Material other;
    other.part = Part::Roof;
    scene.surfaces.push_back(Quad({0, 0, 1}, {3, 0, 0}, {0, 1, 0}, {0, 0, 1}, other));  // 3x the area
    SampleOptions options;
    options.points = 400'000;
    auto cloud = SampleSurfaces(scene, options);
    ASSERT_TRUE(cloud) << cloud.error();
    const auto& part = cloud->FindAttribute(kPartAttribute)->As<std::uint8_t>();
    const double roofShare = double(std::count(part.begin(), part.end(), std::uint8_t(Part::Roof))) / double(part.size());
    EXPECT_NEAR(roofShare, 0.75, 0.005);  // standard error 0.0007
}

// With one station at height h above a plane and a tiny full-density radius, density at
// horizontal distance r goes as floor + R^2 / (h^2 + r^2).
TEST(SurfaceSampler, DensityFallsOffAsTheInverseSquareOfTheStationDistance) {
    SceneDescription scene = Square(20.0);
    const double h = 2.0, radius = 1.0, floorWeight = 0.01;
    scene.density.stationsM = {{10.0, 10.0, h}};
    scene.density.fullDensityRadiusM = radius;
    scene.density.floorWeight = floorWeight;
    SampleOptions options;
    options.points = 1'000'000;
    auto cloud = SampleSurfaces(scene, options);
    ASSERT_TRUE(cloud) << cloud.error();
    // Count points in 0.5 m x 0.5 m cells centred at r = 0, 3 and 8 m east of the station.
    const double rs[] = {0.0, 3.0, 8.0};
    double counts[3] = {0, 0, 0};
    for (std::size_t i = 0; i < cloud->Size(); ++i)
        for (int k = 0; k < 3; ++k)
            if (std::abs(cloud->x[i] - (10.0 + rs[k])) < 0.25 && std::abs(cloud->y[i] - 10.0) < 0.25) ++counts[k];
    const auto expected = [&](double r) { return floorWeight + std::min(1.0, radius * radius / (h * h + r * r)); };
    ASSERT_GT(counts[2], 300);
    EXPECT_NEAR(counts[1] / counts[0], expected(3.0) / expected(0.0), 0.08 * expected(3.0) / expected(0.0));
    EXPECT_NEAR(counts[2] / counts[0], expected(8.0) / expected(0.0), 0.12 * expected(8.0) / expected(0.0));
    EXPECT_GT(counts[0], 2.5 * counts[1]);  // expected ratio 3.0
}

TEST(SurfaceSampler, StationsCloserThanTheFullDensityRadiusGiveUniformDensity) {
    SceneDescription scene = Square(2.0);
    scene.density.stationsM = {{1.0, 1.0, 0.5}};
    scene.density.fullDensityRadiusM = 5.0;  // every point of the square is within 5 m
    scene.density.floorWeight = 0.0;
    SampleOptions options;
    options.points = 100'000;
    auto cloud = SampleSurfaces(scene, options);
    ASSERT_TRUE(cloud) << cloud.error();
    std::size_t nearCorner = 0;
    for (std::size_t i = 0; i < cloud->Size(); ++i) nearCorner += cloud->x[i] < 1.0 && cloud->y[i] < 1.0;
    EXPECT_NEAR(double(nearCorner) / double(cloud->Size()), 0.25, 0.006);
}

TEST(SurfaceSampler, RejectsZeroPoints) {
    SampleOptions options;
    options.points = 0;
    auto cloud = SampleSurfaces(Square(1.0), options);
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "square: point count must be positive, got 0");
}

TEST(SurfaceSampler, RejectsNegativeNoise) {
    SampleOptions options;
    options.points = 10;
    options.noiseSigmaM = -0.5;
    auto cloud = SampleSurfaces(Square(1.0), options);
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "square: noise sigma must be a non-negative number of metres, got -0.5");
}

TEST(SurfaceSampler, RejectsADegenerateSurface) {
    SceneDescription scene = Square(1.0);
    scene.surfaces.push_back(Quad({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 0, 1}, Material{}));
    SampleOptions options;
    options.points = 10;
    auto cloud = SampleSurfaces(scene, options);
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "square: surface 1 has no area");
}

}  // namespace
}  // namespace lucent::scene
