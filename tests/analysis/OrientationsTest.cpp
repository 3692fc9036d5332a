#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "TestClouds.h"
#include "lucent/analysis/Orientations.h"
#include "lucent/core/Random.h"

namespace lucent::analysis {
namespace {

using testing::DegreesBetween;
using testing::Generated;
using testing::Rotate;

SceneOrientations Analyse(const PointCloud& cloud, UpConvention convention = {}) {
    OrientationOptions o;
    o.convention = convention;
    return AnalyseOrientations(SampleSurface(cloud), o);
}

const PointCloud& Building() {
    static const PointCloud cloud = Generated(scene::SceneKind::Building, 400000);
    return cloud;
}

TEST(SurfaceSample, KeepsAboutTheStatedNumberOfPointsChosenByGlobalId) {
    EXPECT_TRUE(InSurfaceSample(123, kMaxSurfaceSamples));  // small clouds: every point
    std::size_t kept = 0;
    const std::uint64_t n = 10 * kMaxSurfaceSamples;
    for (std::uint64_t id = 0; id < n; ++id) kept += InSurfaceSample(id, n);
    EXPECT_NEAR(double(kept), double(kMaxSurfaceSamples), 0.01 * double(kMaxSurfaceSamples));
    // A part of the cloud holding ids 1000.. samples exactly the whole cloud's members there.
    PointCloud whole = Building(), part;
    part.x.assign(whole.x.begin() + 1000, whole.x.end()), part.y.assign(whole.y.begin() + 1000, whole.y.end());
    part.z.assign(whole.z.begin() + 1000, whole.z.end()), part.nx.assign(whole.nx.begin() + 1000, whole.nx.end());
    part.ny.assign(whole.ny.begin() + 1000, whole.ny.end()), part.nz.assign(whole.nz.begin() + 1000, whole.nz.end());
    const SurfaceSample a = SampleSurface(whole, 0, 20 * whole.Size());
    const SurfaceSample b = SampleSurface(part, 1000, 20 * whole.Size());
    std::size_t inPart = 0;
    for (std::size_t i = 0; i < 1000; ++i) inPart += InSurfaceSample(i, 20 * whole.Size());
    ASSERT_EQ(a.Size(), b.Size() + inPart);
    EXPECT_EQ(a.position.back(), b.position.back());
}

TEST(Orientations, TheBuildingHasItsFloorsWallsAndRoofSlopes) {
    const SceneOrientations o = Analyse(Building());
    EXPECT_TRUE(o.upFromData) << o.upReason;
    EXPECT_EQ(o.up, Eigen::Vector3d::UnitZ()) << o.upReason;  // snapped exactly
    ASSERT_EQ(o.directions.size(), 5u);
    EXPECT_EQ(o.directions[0].kind, SurfaceKind::Horizontal);
    EXPECT_LT(DegreesBetween(o.directions[0].normal, Eigen::Vector3d::UnitZ()), 0.5);
    // Floor, ceiling under the slab, the slab's top, the upper ceiling (SceneGenerator.h).
    ASSERT_EQ(o.directions[0].planes.size(), 4u);
    const double levels[] = {0.0, 2.8, 3.0, 5.5};
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(o.directions[0].planes[std::size_t(k)].offset, levels[k], 0.02);
    // Two wall families along x and y, signed with their largest component positive.
    EXPECT_EQ(o.directions[1].kind, SurfaceKind::Vertical);
    EXPECT_EQ(o.directions[2].kind, SurfaceKind::Vertical);
    EXPECT_NEAR(std::abs(o.directions[1].normal.dot(o.directions[2].normal)), 0.0, 0.01);
    for (int k : {1, 2}) EXPECT_GT(o.directions[std::size_t(k)].normal.maxCoeff(), 0.99);
    // The outer walls' two faces (0.3 m thick) are separate planes: y = 0 and 0.3, x = 0 and 0.3.
    const DominantDirection& alongY = std::abs(o.directions[1].normal.y()) > 0.9 ? o.directions[1] : o.directions[2];
    EXPECT_NEAR(alongY.planes.front().offset, 0.0, 0.02);
    EXPECT_NEAR(alongY.planes[1].offset, 0.3, 0.02);
    EXPECT_NEAR(alongY.planes.back().offset, 12.0, 0.02);
    // The gable (1:2 pitch: 26.6 degrees), both slopes signed toward +up.
    for (int k : {3, 4}) {
        EXPECT_EQ(o.directions[std::size_t(k)].kind, SurfaceKind::Oblique);
        EXPECT_NEAR(DegreesBetween(o.directions[std::size_t(k)].normal, Eigen::Vector3d::UnitZ()), 26.57, 0.5);
    }
    // Fractions: ordered, within (0, 1], the five together most of the surface.
    double sum = 0;
    for (std::size_t k = 0; k < o.directions.size(); ++k) {
        if (k) {
            EXPECT_GE(o.directions[k - 1].fraction, o.directions[k].fraction);
        }
        sum += o.directions[k].fraction;
    }
    EXPECT_GT(sum, 0.9);
    EXPECT_LE(sum, 1.0 + 1e-6);  // float weights summed
}

// A floor 0.8 degrees off level under a level ceiling: one direction, and each is one
// plane (the floor's offsets spread over 14 cm along the shared axis).
TEST(Planes, APlaneSlightlyOffTheDirectionIsStillOnePlane) {
    PointCloud c;
    Rng rng(3);
    const float slope = std::tan(0.8f * float(M_PI) / 180);
    const Eigen::Vector3f tilted = Eigen::Vector3f(-slope, 0, 1).normalized();
    for (int i = 0; i < 60000; ++i) {
        const float x = rng.Uniform(0.f, 10.f), y = rng.Uniform(0.f, 10.f);
        const bool floor = i % 2 == 0;
        c.x.push_back(x), c.y.push_back(y), c.z.push_back(floor ? slope * x : 3.0f);
        c.nx.push_back(floor ? tilted.x() : 0), c.ny.push_back(0), c.nz.push_back(floor ? tilted.z() : 1);
    }
    const SceneOrientations o = Analyse(c);
    ASSERT_EQ(o.directions.size(), 1u);
    ASSERT_EQ(o.directions[0].planes.size(), 2u);
    EXPECT_NEAR(o.directions[0].planes[0].fraction, 0.5, 0.05);
    EXPECT_NEAR(o.directions[0].planes[1].fraction, 0.5, 0.05);
}

TEST(Orientations, AreDeterministic) {
    const SceneOrientations a = Analyse(Building()), b = Analyse(Building());
    ASSERT_EQ(a.directions.size(), b.directions.size());
    for (std::size_t k = 0; k < a.directions.size(); ++k) {
        EXPECT_EQ(a.directions[k].normal, b.directions[k].normal);
        EXPECT_EQ(a.directions[k].fraction, b.directions[k].fraction);
    }
}

TEST(UpDirection, FindsYUpAndYDownBuildings) {
    for (const float sign : {1.0f, -1.0f}) {
        PointCloud cloud = Building();
        // +Z to sign * Y: a quarter turn about x (and a half turn more for -Y).
        Rotate(cloud, Eigen::AngleAxisf(sign * -float(M_PI) / 2, Eigen::Vector3f::UnitX()).toRotationMatrix());
        const SceneOrientations o = Analyse(cloud);
        EXPECT_TRUE(o.upFromData) << o.upReason;
        EXPECT_EQ(o.up, Eigen::Vector3d(0, sign, 0)) << o.upReason;
    }
}

TEST(UpDirection, FindsATiltedBuildingsUpWithinTwoDegrees) {
    Rng rng(11);
    for (int trial = 0; trial < 3; ++trial) {
        const Eigen::Vector3f axis = Eigen::Vector3f(float(rng.Gauss()), float(rng.Gauss()), float(rng.Gauss())).normalized();
        const Eigen::Matrix3f r = Eigen::AngleAxisf(rng.Uniform(0.3f, 3.0f), axis).toRotationMatrix();
        PointCloud cloud = Building();
        Rotate(cloud, r);
        const SceneOrientations o = Analyse(cloud);
        const Eigen::Vector3d truth = (r * Eigen::Vector3f::UnitZ()).cast<double>();
        EXPECT_LT(DegreesBetween(o.up, truth), 2.0) << "trial " << trial << ": " << o.upReason;
    }
}

TEST(UpDirection, WithinFiveDegreesOfTheConventionItIsTheConvention) {
    for (const float degrees : {4.0f, 8.0f}) {
        PointCloud cloud = Building();
        const Eigen::Matrix3f tilt = Eigen::AngleAxisf(degrees * float(M_PI) / 180, Eigen::Vector3f::UnitY()).toRotationMatrix();
        Rotate(cloud, tilt);
        const SceneOrientations o = Analyse(cloud);
        if (degrees < 5) {
            EXPECT_EQ(o.up, Eigen::Vector3d::UnitZ()) << o.upReason;
            EXPECT_NE(o.upReason.find("from the +Z convention, taken as it"), std::string::npos) << o.upReason;
        } else {
            EXPECT_LT(DegreesBetween(o.up, (tilt * Eigen::Vector3f::UnitZ()).cast<double>()), 2.0) << o.upReason;
        }
    }
}

TEST(UpDirection, TheCubeAndAPlaneGiveNoClearAnswerAndTheConventionIsSaid) {
    const SceneOrientations cube = Analyse(Generated(scene::SceneKind::Cube, 200000));
    EXPECT_FALSE(cube.upFromData);
    EXPECT_EQ(cube.up, Eigen::Vector3d::UnitZ());
    EXPECT_NE(cube.upReason.find("no clear answer"), std::string::npos) << cube.upReason;
    EXPECT_NE(cube.upReason.find("+Z convention"), std::string::npos) << cube.upReason;

    PointCloud plane = Generated(scene::SceneKind::Plane, 50000);
    Rotate(plane, Eigen::AngleAxisf(float(M_PI) / 2, Eigen::Vector3f::UnitX()).toRotationMatrix());  // a wall now
    const SceneOrientations p = Analyse(plane, {Eigen::Vector3d(0, -1, 0), "the -Y convention of depth-camera images"});
    EXPECT_FALSE(p.upFromData);
    EXPECT_EQ(p.up, Eigen::Vector3d(0, -1, 0));
    EXPECT_NE(p.upReason.find("-Y convention"), std::string::npos) << p.upReason;
}

TEST(UpDirection, AHandfulOfPointsKeepsTheConvention) {
    PointCloud few = Generated(scene::SceneKind::Building, 900);
    Rotate(few, Eigen::AngleAxisf(-float(M_PI) / 2, Eigen::Vector3f::UnitX()).toRotationMatrix());
    const SceneOrientations o = Analyse(few);
    EXPECT_FALSE(o.upFromData);
    EXPECT_EQ(o.up, Eigen::Vector3d::UnitZ());
    EXPECT_NE(o.upReason.find("too few points with normals (900)"), std::string::npos) << o.upReason;
}

TEST(UpDirection, DepthCameraImagesAreYDownByConvention) {
    PointCloud c;
    c.depthCameraImage = true;
    EXPECT_EQ(ConventionalUp(c).up, Eigen::Vector3d(0, -1, 0));
    c.depthCameraImage = false;
    EXPECT_EQ(ConventionalUp(c).up, Eigen::Vector3d(0, 0, 1));
}

TEST(UpDirection, SnapsOnlyWithinTwoDegreesOfAnAxis) {
    const double t19 = std::tan(1.9 * M_PI / 180), t21 = std::tan(2.1 * M_PI / 180);
    EXPECT_EQ(SnapToAxis(Eigen::Vector3d(t19, -1, 0)), Eigen::Vector3d(0, -1, 0));
    EXPECT_NE(SnapToAxis(Eigen::Vector3d(t21, -1, 0)), Eigen::Vector3d(0, -1, 0));
    EXPECT_EQ(FormatDirection(Eigen::Vector3d(0, -1, 0)), "-Y");
    EXPECT_EQ(FormatDirection(Eigen::Vector3d(0.6, 0.8, 0)), "0.6000,0.8000,0.0000");
}

}  // namespace
}  // namespace lucent::analysis
