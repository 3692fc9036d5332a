// The up direction and the named lights through the whole pipeline: a Y-up LAS scan with
// no colour, every real scan's up, and the paper's figures made with the names
// (Fig. 5a: the eye between two floors; Fig. 8: a roof from above and from below;
// Fig. 9b's walls, one family at a time).
#include <cmath>
#include <filesystem>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "lucent/core/Random.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::pipelines {
namespace {

namespace fs = std::filesystem;

double Degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / 3.14159265358979323846;
}

// Mean luminance of the pixels something was drawn on (the background is black and
// every surface keeps at least k_a of its colour, so drawn pixels are not black).
double MeanDrawnLuminance(const ImageRGB& image, int x0 = 0, int x1 = -1, int y0 = 0, int y1 = -1) {
    if (x1 < 0) x1 = image.width;
    if (y1 < 0) y1 = image.height;
    double sum = 0;
    int count = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            const Eigen::Vector3f c = image.At(x, y);
            const double l = 0.2126 * c.x() + 0.7152 * c.y() + 0.0722 * c.z();
            if (l > 0) sum += l, ++count;
        }
    return count ? sum / count : 0;
}

// A white parallelogram corner + s u + t v, s, t uniform, with its normal.
void AddPatch(PointCloud& c, std::size_t points, Eigen::Vector3f corner, Eigen::Vector3f u, Eigen::Vector3f v,
              std::uint64_t seed) {
    Rng rng(seed);
    const Eigen::Vector3f n = u.cross(v).normalized();
    for (std::size_t i = 0; i < points; ++i) {
        const Eigen::Vector3f p = corner + rng.Uniform(0.f, 1.f) * u + rng.Uniform(0.f, 1.f) * v;
        c.x.push_back(p.x()), c.y.push_back(p.y()), c.z.push_back(p.z());
        c.nx.push_back(n.x()), c.ny.push_back(n.y()), c.nz.push_back(n.z());
        c.rgba.push_back(PackRgb(255, 255, 255));
    }
}

RenderRequest Small(Eigen::Vector3d eye, Eigen::Vector3d lookAt, const std::string& light) {
    RenderRequest r;
    r.width = r.height = 128, r.repeat = 16;
    r.eye = eye, r.lookAt = lookAt;
    r.light = *shading::ParseLight(light, shading::LightSpace::View, Eigen::Vector3d::UnitZ());
    return r;
}

TEST(UpAuto, AYUpLasScanWithoutColourStandsUpAndIsNotBlack) {
    scene::SceneOptions o;
    o.kind = scene::SceneKind::Building, o.points = 150000, o.seed = 5;
    auto building = scene::GenerateScene(o);
    ASSERT_TRUE(building);
    const Eigen::Matrix3f toYUp = Eigen::AngleAxisf(-float(M_PI) / 2, Eigen::Vector3f::UnitX()).toRotationMatrix();
    for (std::size_t i = 0; i < building->Size(); ++i) {
        const Eigen::Vector3f p = toYUp * building->Local(i);
        building->x[i] = p.x(), building->y[i] = p.y(), building->z[i] = p.z();
    }
    building->rgba.assign(building->Size(), PackRgb(0, 0, 0));  // the black case of the issue
    building->attributes.emplace_back("intensity", ScalarType::UInt16, building->Size());
    const fs::path las = fs::temp_directory_path() / "lucent_yup_building.las";
    ASSERT_TRUE(io::WritePointCloud(*building, las));
    auto read = io::ReadPointCloud(las);
    ASSERT_TRUE(read) << read.error();
    fs::remove(las);
    ASSERT_FALSE(read->HasNormals());

    RenderRequest r;
    r.width = r.height = 256, r.repeat = 16;
    std::string note;
    JobControl job;
    job.note = [&](std::string_view n) { if (n.starts_with("up ")) note = std::string(n); };
    auto result = RenderCloud(std::move(*read), r, job);
    ASSERT_TRUE(result) << result.error();
    EXPECT_EQ(result->report.up, Eigen::Vector3d(0, 1, 0)) << note;
    EXPECT_EQ(note.substr(0, 12), "up +Y (auto:") << note;
    EXPECT_EQ(result->report.camera.up, Eigen::Vector3d(0, 1, 0));
    EXPECT_GT(MeanDrawnLuminance(result->image), 0.2);  // grey, shaded: not black
    // The world light "top" follows the chosen up.
    EXPECT_EQ(result->report.resolved.up, Eigen::Vector3d(0, 1, 0));
}

TEST(UpAuto, AGivenUpWinsAndNoShadingKeepsTheConvention) {
    PointCloud c;
    AddPatch(c, 20000, {-5, -5, 0}, {10, 0, 0}, {0, 10, 0}, 1);
    RenderRequest r = Small({3, -9, 6}, {0, 0, 0}, "front");
    r.eye.reset(), r.lookAt.reset();
    r.up = Eigen::Vector3d(0, 2, 0);
    auto given = RenderCloud(c, r);
    ASSERT_TRUE(given);
    EXPECT_EQ(given->report.up, Eigen::Vector3d(0, 1, 0));
    PointCloud bare = c;
    bare.nx.clear(), bare.ny.clear(), bare.nz.clear();
    r.up.reset(), r.shading = false;
    std::string note;
    JobControl job;
    job.note = [&](std::string_view n) { if (n.starts_with("up ")) note = std::string(n); };
    auto conventional = RenderCloud(bare, r, job);
    ASSERT_TRUE(conventional);
    EXPECT_EQ(conventional->report.up, Eigen::Vector3d(0, 0, 1));
    EXPECT_NE(note.find("+Z convention"), std::string::npos) << note;
    EXPECT_FALSE(conventional->report.estimatedNormals);  // no normal pass just to find up
}

// Every real scan of at least 1,000 points, with the up established by looking at it:
//   pcl_office1_kinect  -Y: a Kinect frame (y down); its preview.png shows the office
//                       upright with -Y up. One wall family faces the camera, so the data
//                       give no answer and the depth-camera convention decides.
//   pcl_room_scan       +Z: a floor at z = -1.3 and a ceiling at 1.65; tables (z -0.2)
//                       and chairs (-0.6) crowd toward the lower plane (a z histogram).
//   everything else     +Z: aerial and terrestrial LAS and PTS (ground below; the default
//                       renders show them upright), the lion statue on its plinth (its
//                       base slopes 4 degrees; within 5 of the convention, so +Z exactly).
// Every one comes out exactly on its axis.
TEST(UpAuto, EveryRealScanStandsTheWayItWasScanned) {
    const fs::path root = LUCENT_SHARED_DATA_DIR;
    if (!fs::exists(root)) GTEST_SKIP() << root << " absent (shared data not checked out)";
    int checked = 0;
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
        const std::string ext = entry.path().extension().string();
        if (!entry.is_regular_file() || ext == ".txt" || ext == ".png" || ext == ".md" || ext == ".laz") continue;
        auto cloud = io::ReadPointCloud(entry.path());
        if (!cloud || cloud->Size() < 1000) continue;
        const bool kinect = entry.path().string().find("pcl_office1_kinect") != std::string::npos;
        const Eigen::Vector3d truth = kinect ? Eigen::Vector3d(0, -1, 0) : Eigen::Vector3d(0, 0, 1);
        RenderRequest r;
        r.width = r.height = 64, r.repeat = 4, r.opacity.reset();
        std::string note;
        JobControl job;
        job.note = [&](std::string_view n) { if (n.starts_with("up ")) note = std::string(n); };
        auto result = RenderCloud(std::move(*cloud), r, job);
        ASSERT_TRUE(result) << entry.path() << ": " << result.error();
        EXPECT_EQ(result->report.up, truth) << entry.path() << ": " << note;
        ++checked;
    }
    EXPECT_GE(checked, 10);
}

// Fig. 5a: the eye between two floors. ceilings lights the upper floor's underside
// (the top of the image), floors the lower floor (the bottom).
TEST(NamedLights, Fig5aTheEyeBetweenTwoFloors) {
    PointCloud c;
    AddPatch(c, 60000, {-10, -2, 0}, {20, 0, 0}, {0, 20, 0}, 1);
    AddPatch(c, 60000, {-10, -2, 3}, {20, 0, 0}, {0, 20, 0}, 2);
    for (const std::string light : {"ceilings", "floors"}) {
        auto result = RenderCloud(c, Small({0, 0, 1.5}, {0, 10, 1.5}, light));
        ASSERT_TRUE(result) << result.error();
        const double upper = MeanDrawnLuminance(result->image, 0, 128, 0, 56);
        const double lower = MeanDrawnLuminance(result->image, 0, 128, 72, 128);
        if (light == "ceilings") EXPECT_GT(upper, 2 * lower) << upper << " vs " << lower;
        else EXPECT_GT(lower, 2 * upper) << lower << " vs " << upper;
    }
}

// Fig. 8: under floors, a gable roof seen from above is lit, from below nearly gone.
TEST(NamedLights, Fig8TheRoofFromAboveAndFromBelow) {
    PointCloud c;
    AddPatch(c, 40000, {-5, -4, 0}, {10, 0, 0}, {0, 4, 2}, 1);   // the south slope, up to the ridge
    AddPatch(c, 40000, {-5, 4, 0}, {0, -4, 2}, {10, 0, 0}, 2);   // the north slope
    AddPatch(c, 40000, {-5, -4, -3}, {10, 0, 0}, {0, 8, 0}, 3);  // a floor below, for up
    PointCloud roof = c;
    roof.Resize(80000);
    const auto render = [&](Eigen::Vector3d eye) {
        // The light is resolved on the whole scene; the roof alone is then measured.
        auto scene = RenderCloud(c, Small(eye, {0, 0, 1}, "floors"));
        EXPECT_TRUE(scene);
        RenderRequest r = Small(eye, {0, 0, 1}, "front");
        r.up = Eigen::Vector3d::UnitZ();
        r.light = {scene->report.lightWorld, shading::LightSpace::World, ""};
        return MeanDrawnLuminance(RenderCloud(roof, r)->image);
    };
    const double above = render({0, -12, 12}), below = render({0, -12, -10});
    EXPECT_GT(above, 2.5 * below) << above << " vs " << below;
}

// Fig. 9b's walls, by family: walls-1 lights the larger family's faces toward the eye at
// least twice as bright as the other family's.
TEST(NamedLights, WallsOneLightsItsFamilyTwiceAsBrightAsTheOther) {
    PointCloud a, b, floor;
    AddPatch(a, 60000, {0, 0, 0}, {6, 0, 0}, {0, 0, 3}, 1);   // along x: normal +-y, the larger family
    AddPatch(b, 30000, {0, 0, 0}, {0, 0, 3}, {0, 4, 0}, 2);   // along y: normal +-x
    AddPatch(floor, 60000, {0, 0, 0}, {6, 0, 0}, {0, 4, 0}, 3);
    PointCloud all = a;
    all.Append(b), all.Append(floor);
    const Eigen::Vector3d eye(9, -8, 5), at(2, 1, 1.5);
    auto scene = RenderCloud(all, Small(eye, at, "walls-1"));
    ASSERT_TRUE(scene) << scene.error();
    EXPECT_LT(Degrees(scene->report.lightWorld, Eigen::Vector3d(0, -1, 0)), 1.0);  // toward the eye
    RenderRequest r = Small(eye, at, "front");
    r.up = Eigen::Vector3d::UnitZ();
    r.light = {scene->report.lightWorld, shading::LightSpace::World, ""};
    const double lit = MeanDrawnLuminance(RenderCloud(a, r)->image), other = MeanDrawnLuminance(RenderCloud(b, r)->image);
    EXPECT_GT(lit, 2 * other) << lit << " vs " << other;
}

}  // namespace
}  // namespace lucent::pipelines
