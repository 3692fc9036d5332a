#include "lucent/pipelines/Export.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "lucent/io/PngFile.h"

namespace lucent::pipelines {
namespace {

std::filesystem::path FreshDir(const char* name) {
    const auto dir = std::filesystem::path(::testing::TempDir()) / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

TEST(Export, FreshNameTakesTheFirstFreeNumber) {
    const auto dir = FreshDir("fresh-name");
    EXPECT_EQ(FreshName(dir, "shot", ".png"), dir / "shot-0000.png");
    std::ofstream(dir / "shot-0000.png") << "x";
    std::ofstream(dir / "shot-0001.png") << "x";
    std::filesystem::create_directory(dir / "sweep-0000");
    EXPECT_EQ(FreshName(dir, "shot", ".png"), dir / "shot-0002.png");
    EXPECT_EQ(FreshName(dir, "sweep", ""), dir / "sweep-0001");
    EXPECT_EQ(FreshName(dir, "other", ".png"), dir / "other-0000.png");
}

TEST(Export, SweepDirectionsTurnInEqualStepsAboutTheAxis) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 2) / 3;
    const Eigen::Vector3d start = Eigen::Vector3d(0, 0.6, 0.8);
    const auto lights = SweepDirections(start, axis, 8);
    ASSERT_EQ(lights.size(), 8u);
    EXPECT_EQ(lights[0], start);
    // About the axis: the component along it stays, the rest turns by 45 degrees a frame.
    const Eigen::Vector3d startAcross = start - start.dot(axis) * axis;
    for (std::size_t f = 0; f < lights.size(); ++f) {
        const Eigen::Vector3d& l = lights[f];
        EXPECT_NEAR(l.norm(), 1.0, 1e-12) << f;
        EXPECT_NEAR(l.dot(axis), start.dot(axis), 1e-12) << f;
        const Eigen::Vector3d a = lights[f] - l.dot(axis) * axis;
        const Eigen::Vector3d b = lights[(f + 1) % lights.size()] - lights[(f + 1) % lights.size()].dot(axis) * axis;
        EXPECT_NEAR(std::acos(a.normalized().dot(b.normalized())), std::numbers::pi / 4, 1e-9) << f;
        // Counter-clockwise seen from the tip of the axis.
        EXPECT_GT(a.cross(b).dot(axis), 0) << f;
        EXPECT_NEAR(std::acos(std::clamp(startAcross.normalized().dot(a.normalized()), -1.0, 1.0)),
                    std::numbers::pi / 4 * double(f <= 4 ? f : 8 - f), 1e-9)
            << f;
    }
    // A world-space light turns about the (normalised) up, a view-space one about y.
    EXPECT_EQ(SweepAxis(shading::LightSpace::World, {0, 0, 2}), Eigen::Vector3d(0, 0, 1));
    EXPECT_EQ(SweepAxis(shading::LightSpace::View, {0, 0, 2}), Eigen::Vector3d(0, 1, 0));
}

TEST(Export, LightSweepWritesOneFramePerLightAndTheFfmpegLine) {
    const auto dir = FreshDir("sweep");
    const auto lights = SweepDirections(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 1, 0), 4);
    std::vector<Eigen::Vector3d> seen;
    auto files = WriteLightSweep(dir, lights, [&](const Eigen::Vector3d& light) {
        seen.push_back(light);
        ImageRGB image(3, 2);
        image.rgb[0] = float(seen.size()) / 4;  // each frame differs
        return image;
    });
    ASSERT_TRUE(files) << files.error();
    EXPECT_EQ(seen, lights);
    EXPECT_EQ(files->folder, dir / "lucent-sweep-0000");
    // The video beside the frames, where Debian's ffmpeg is installed.
    if (std::system("command -v ffmpeg > /dev/null") == 0) {
        EXPECT_EQ(files->video, dir / "lucent-sweep-0000.mp4");
        EXPECT_TRUE(std::filesystem::exists(files->video));
    } else {
        EXPECT_TRUE(files->video.empty());
    }
    for (int f = 0; f < 4; ++f) {
        auto png = io::ReadPng(files->folder / ("frame-000" + std::to_string(f) + ".png"));
        ASSERT_TRUE(png) << png.error();
        EXPECT_EQ(png->image.width, 3);
        EXPECT_FLOAT_EQ(png->image.rgb[0], std::round(255.f * float(f + 1) / 4) / 255);
    }
    const std::string folder = files->folder.string();
    EXPECT_EQ(files->ffmpeg, "ffmpeg -framerate 24 -i " + folder + "/frame-%04d.png -pix_fmt yuv420p -c:v libx264 " +
                                 folder + ".mp4");
    // A second sweep goes to a new folder.
    auto again = WriteLightSweep(dir, lights, [](const Eigen::Vector3d&) { return ImageRGB(1, 1); });
    ASSERT_TRUE(again);
    EXPECT_EQ(again->folder, dir / "lucent-sweep-0001");
}

TEST(Export, ScreenshotKeepsTheCommandAndTakesAFreshName) {
    const auto dir = FreshDir("shots");
    auto first = WriteScreenshot(ImageRGB(2, 2), dir, "lucent render a.ply -o view.png");
    auto second = WriteScreenshot(ImageRGB(2, 2), dir, "x");
    ASSERT_TRUE(first && second);
    EXPECT_EQ(*first, dir / "lucent-shot-0000.png");
    EXPECT_EQ(*second, dir / "lucent-shot-0001.png");
    auto png = io::ReadPng(*first);
    ASSERT_TRUE(png) << png.error();
    ASSERT_EQ(png->text.size(), 1u);
    EXPECT_EQ(png->text[0].first, "lucent:command");
    EXPECT_EQ(png->text[0].second, "lucent render a.ply -o view.png");
}

}  // namespace
}  // namespace lucent::pipelines
