#include "lucent/viewer/ViewState.h"

#include <fstream>

#include <gtest/gtest.h>

namespace lucent::viewer {
namespace {

std::filesystem::path Temp(const char* name) { return std::filesystem::path(::testing::TempDir()) / name; }

TEST(ViewState, SavedViewReadsBackFieldForField) {
    ViewState v;
    v.camera.eye = {1.5, -2.25, 3}, v.camera.lookAt = {0.125, 0, -1}, v.camera.up = {0, 1, 0};
    v.camera.fovYDegrees = 33, v.camera.orthographic = true, v.camera.orthoHeight = 7.5;
    v.request.light = {Eigen::Vector3d(0.1, 0.2, 0.9).normalized(), shading::LightSpace::World, ""};
    v.request.kd = 0.6f, v.request.ka = 0.2f, v.request.repeat = 250, v.request.opacity = 0.3;
    v.request.pointSizePx = 2.5, v.request.shading = false, v.request.background = {1, 0.5f, 0.25f};
    v.request.seed = 99;
    v.request.inputOpacity = {0.1, 0.8};
    v.request.opacityBy = pipelines::OpacityByAttribute{"class", {{2, 0.5}, {7, 0}}};
    const auto path = Temp("view.json");
    ASSERT_TRUE(SaveView(v, path));
    auto back = LoadView(path, ViewState{});
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->camera.eye, v.camera.eye);
    EXPECT_EQ(back->camera.lookAt, v.camera.lookAt);
    EXPECT_EQ(back->camera.up, v.camera.up);
    EXPECT_EQ(back->camera.fovYDegrees, 33);
    EXPECT_TRUE(back->camera.orthographic);
    EXPECT_EQ(back->camera.orthoHeight, 7.5);
    EXPECT_LT((back->request.light.direction - v.request.light.direction).norm(), 1e-8);
    EXPECT_EQ(back->request.light.space, shading::LightSpace::World);
    EXPECT_FLOAT_EQ(back->request.kd, 0.6f);
    EXPECT_FLOAT_EQ(back->request.ka, 0.2f);
    EXPECT_EQ(back->request.repeat, 250);
    ASSERT_TRUE(back->request.opacity);
    EXPECT_DOUBLE_EQ(*back->request.opacity, 0.3);
    EXPECT_DOUBLE_EQ(back->request.pointSizePx.value_or(0), 2.5);
    EXPECT_FALSE(back->request.shading);
    EXPECT_EQ(back->request.background, v.request.background);
    EXPECT_EQ(back->request.seed, 99u);
    EXPECT_EQ(back->request.inputOpacity, v.request.inputOpacity);
    EXPECT_EQ(back->request.opacityBy, v.request.opacityBy);
}

TEST(ViewState, BadFilesGiveOneLineErrorsNamingTheFile) {
    const auto path = Temp("bad-view.json");
    {
        std::ofstream(path) << "{ not json";
    }
    auto r = LoadView(path, ViewState{});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), path.string() + ": not a JSON object");
    {
        std::ofstream(path) << R"({"eye": [1, 2]})";
    }
    r = LoadView(path, ViewState{});
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("wrong type"), std::string::npos);
    {
        std::ofstream(path) << R"({"kd": 1.5})";
    }
    r = LoadView(path, ViewState{});
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("kd: must lie in [0, 1]"), std::string::npos) << r.error();
    EXPECT_FALSE(LoadView(Temp("missing.json"), ViewState{}));
}

}  // namespace
}  // namespace lucent::viewer
