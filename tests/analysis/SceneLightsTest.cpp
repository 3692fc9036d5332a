#include <string>

#include <gtest/gtest.h>

#include "TestClouds.h"
#include "lucent/analysis/SceneLights.h"
#include "lucent/shading/Light.h"

namespace lucent::analysis {
namespace {

// Orientations of a small scene by hand: floors, two wall families, two gable slopes.
SceneOrientations Scene(int walls) {
    SceneOrientations o;
    o.up = Eigen::Vector3d::UnitZ();
    const auto add = [&](Eigen::Vector3d n, double f, SurfaceKind k) {
        DominantDirection d;
        d.normal = n.normalized(), d.fraction = f, d.kind = k;
        o.directions.push_back(d);
    };
    add({0, 0, 1}, 0.4, SurfaceKind::Horizontal);
    if (walls > 0) add({0, 1, 0}, 0.25, SurfaceKind::Vertical);
    if (walls > 1) add({1, 0, 0}, 0.2, SurfaceKind::Vertical);
    add({0, -1, 2}, 0.08, SurfaceKind::Oblique);
    add({0, 1, 2}, 0.07, SurfaceKind::Oblique);
    return o;
}

camera::Camera CameraAt(Eigen::Vector3d eye) {
    camera::Camera c;
    c.eye = eye, c.lookAt = Eigen::Vector3d::Zero(), c.up = Eigen::Vector3d::UnitZ();
    return c;
}

TEST(SceneLights, NamesBecomeWorldDirectionsForTheCamera) {
    const SceneOrientations o = Scene(2);
    const camera::Camera c = CameraAt({10, -20, 5});  // sees the -y faces and the +x faces
    EXPECT_EQ(*ResolveSceneLight("floors", o, c), Eigen::Vector3d(0, 0, 1));
    EXPECT_EQ(*ResolveSceneLight("ceilings", o, c), Eigen::Vector3d(0, 0, -1));
    EXPECT_EQ(*ResolveSceneLight("top", o, c), Eigen::Vector3d(0, 0, 1));
    EXPECT_EQ(*ResolveSceneLight("walls-1", o, c), Eigen::Vector3d(0, -1, 0));  // toward the eye
    EXPECT_EQ(*ResolveSceneLight("walls-2", o, c), Eigen::Vector3d(1, 0, 0));
    EXPECT_TRUE(ResolveSceneLight("walls", o, c)->isApprox(Eigen::Vector3d(1, -1, 0).normalized()));
    EXPECT_TRUE(ResolveSceneLight("roof", o, c)->isApprox(Eigen::Vector3d(0, 0, 1)));  // both slopes alike
    EXPECT_EQ(*ResolveSceneLight("dir:1", o, c), o.directions[1].normal);
    // The eye on the other side: walls-1 turns with it.
    EXPECT_EQ(*ResolveSceneLight("walls-1", o, CameraAt({10, 20, 5})), Eigen::Vector3d(0, 1, 0));
}

TEST(SceneLights, SayWhatTheScanLacks) {
    const camera::Camera c = CameraAt({10, -20, 5});
    EXPECT_EQ(ResolveSceneLight("walls-2", Scene(1), c).error(), "light: walls-2 needs 2 wall directions; the scan has 1");
    EXPECT_EQ(ResolveSceneLight("walls", Scene(0), c).error(), "light: walls needs a wall (vertical) direction; the scan has none");
    EXPECT_EQ(ResolveSceneLight("dir:9", Scene(2), c).error(),
              "light: dir:9 does not exist; the scan has 5 directions (dir:0 to dir:4)");
}

TEST(SceneLights, AreParsedAsNamesBeforeViewPresets) {
    // walls-1 would otherwise read as the view presets "walls" + "1".
    for (const char* name : {"floors", "ceilings", "walls", "walls-1", "walls-2", "roof", "dir:0", "dir:12"}) {
        auto light = shading::ParseLight(name, shading::LightSpace::View, Eigen::Vector3d::UnitZ());
        ASSERT_TRUE(light) << name;
        EXPECT_EQ(light->sceneName, name);
        EXPECT_EQ(light->space, shading::LightSpace::World);  // world whatever --light-space says
        EXPECT_EQ(shading::FormatLight(*light, Eigen::Vector3d::UnitZ()), name);
    }
    EXPECT_FALSE(shading::ParseLight("dir:", shading::LightSpace::View, Eigen::Vector3d::UnitZ()));
    EXPECT_FALSE(shading::ParseLight("dir:x", shading::LightSpace::View, Eigen::Vector3d::UnitZ()));
    EXPECT_EQ(shading::ParseLight("front-left", shading::LightSpace::View, Eigen::Vector3d::UnitZ())->sceneName, "");
    EXPECT_TRUE(SceneLightNeedsOrientations("walls-1"));
    EXPECT_FALSE(SceneLightNeedsOrientations("floors"));
    EXPECT_FALSE(SceneLightNeedsOrientations("front"));
}

}  // namespace
}  // namespace lucent::analysis
