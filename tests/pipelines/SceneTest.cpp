#include "lucent/pipelines/Scene.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lucent/io/PlyWriter.h"

namespace lucent::pipelines {
namespace {

// n points on a line, colour and intensity from the point index by the given functions.
template <class Rgb, class Intensity>
std::filesystem::path WriteInput(const std::string& name, std::size_t n, Rgb rgb, Intensity intensity) {
    PointCloud c;
    c.attributes.emplace_back("intensity", ScalarType::UInt16, n);
    for (std::size_t i = 0; i < n; ++i) {
        c.x.push_back(float(i)), c.y.push_back(0.f), c.z.push_back(0.f);
        c.rgba.push_back(rgb(i));
        c.attributes.back().Set(i, intensity(i));
    }
    const auto path = std::filesystem::path(::testing::TempDir()) / name;
    EXPECT_TRUE(io::WritePly(c, path));
    return path;
}

struct Loaded {
    Scene scene;
    std::vector<std::string> warnings;
};

Loaded Load(std::vector<std::filesystem::path> paths, std::optional<ColourMode> colour = {}) {
    Loaded out;
    io::ReadOptions options;
    options.warn = [&](std::string_view w) { out.warnings.emplace_back(w); };
    auto scene = LoadScene(paths, options, colour);
    EXPECT_TRUE(scene) << scene.error();
    if (scene) out.scene = std::move(*scene);
    return out;
}

auto Black = [](std::size_t) { return PackRgb(0, 0, 0); };
auto Ramp = [](std::size_t i) { return double(100 + i); };
auto Bright = [](std::size_t) { return 65535.0; };

// The LAS scan: RGB written as zeros, intensity the only colour.
TEST(LoadScene, AllZeroRgbFallsBackToIntensityWithOneWarningNamingTheFile) {
    const auto path = WriteInput("zero-rgb.ply", 100, Black, Ramp);
    Loaded l = Load({path});
    EXPECT_FALSE(l.scene.cloud.HasColour());  // treated as absent
    EXPECT_EQ(DefaultColourMode(l.scene.cloud), ColourMode::Intensity);
    ASSERT_EQ(l.warnings.size(), 1u);
    EXPECT_EQ(l.warnings[0], path.string() + ": rgb is (0,0,0) at every point: colouring by intensity (--color to choose)");
}

TEST(LoadScene, ConstantIntensityWithoutColourFallsBackToGrey) {
    const auto path = WriteInput("bright.ply", 100, Black, Bright);
    Loaded l = Load({path});
    EXPECT_EQ(DefaultColourMode(l.scene.cloud), ColourMode::Uniform);
    EXPECT_EQ(l.scene.cloud.FindAttribute("intensity"), nullptr);
    ASSERT_EQ(l.warnings.size(), 1u);
    EXPECT_EQ(l.warnings[0], path.string() + ": rgb is (0,0,0) at every point and intensity is 65535 at every point: "
                             "colouring by uniform grey (--color to choose)");
}

TEST(LoadScene, AGivenColourModeKeepsEveryColumn) {
    const auto path = WriteInput("zero-rgb-given.ply", 100, Black, Bright);
    Loaded l = Load({path}, ColourMode::Rgb);
    EXPECT_TRUE(l.scene.cloud.HasColour());
    EXPECT_NE(l.scene.cloud.FindAttribute("intensity"), nullptr);
    EXPECT_TRUE(l.warnings.empty());
}

TEST(LoadScene, GreyscaleColourIsKept) {
    const auto path = WriteInput("greyscale.ply", 100, [](std::size_t i) {
        const auto g = std::uint8_t(2 * i);
        return PackRgb(g, g, g);
    }, Bright);
    Loaded l = Load({path});
    ASSERT_TRUE(l.scene.cloud.HasColour());
    EXPECT_EQ(l.scene.cloud.rgba[10], PackRgb(20, 20, 20));
    EXPECT_EQ(DefaultColourMode(l.scene.cloud), ColourMode::Rgb);
    EXPECT_TRUE(l.warnings.empty());
}

// Each input is judged before it is appended: a coloured scan and an intensity-only one
// together keep the colour of the first and get the intensity ramp for the second (not
// the mid grey Append fills in, nor black).
TEST(LoadScene, InputsThatDifferAreEachColouredByTheirOwnDefault) {
    const auto coloured = WriteInput("coloured.ply", 100, [](std::size_t i) { return PackRgb(std::uint8_t(i), 50, 10); }, Bright);
    const auto intensityOnly = WriteInput("intensity-only.ply", 100, Black, Ramp);
    const auto nothing = WriteInput("nothing.ply", 100, Black, Bright);
    Loaded l = Load({coloured, intensityOnly, nothing});
    const PointCloud& c = l.scene.cloud;
    ASSERT_EQ(c.Size(), 300u);
    EXPECT_EQ(DefaultColourMode(c), ColourMode::Rgb);
    EXPECT_EQ(c.rgba[5], PackRgb(5, 50, 10));                  // its own colour
    EXPECT_EQ(Red(c.rgba[100]), 0);                            // the ramp's dark end...
    EXPECT_EQ(Red(c.rgba[199]), 255);                          // ...and its bright end
    EXPECT_EQ(Green(c.rgba[150]), Red(c.rgba[150]));           // grey
    EXPECT_EQ(c.rgba[250], PackRgb(200, 200, 200));            // uniform grey
    EXPECT_EQ(l.warnings.size(), 2u);                          // one per input set aside
}

// Constant within each input but different between them: still nothing to see in
// either (a merged statistic would take 0 and 65535 as a range).
TEST(LoadScene, ConstantsThatDifferBetweenInputsAreStillConstants) {
    const auto dark = WriteInput("dark.ply", 50, Black, [](std::size_t) { return 0.0; });
    const auto bright = WriteInput("bright2.ply", 50, Black, Bright);
    Loaded l = Load({dark, bright});
    EXPECT_EQ(DefaultColourMode(l.scene.cloud), ColourMode::Uniform);
}

TEST(FieldsToRender, AskForWhatTheColourModeAndOpacityGroupsUse) {
    RenderRequest r;
    io::PointFields f = FieldsToRender(r);  // default colour rules: rgb, else intensity
    EXPECT_TRUE(f.colour && f.intensity && f.normals);
    EXPECT_FALSE(f.classification || f.returns || f.gpsTime || f.userData || f.pointSource || f.scanAngle || f.nir);
    r.colour = ColourMode::Class;
    f = FieldsToRender(r);
    EXPECT_TRUE(f.classification && f.normals);
    EXPECT_FALSE(f.colour || f.intensity);
    r.colour = ColourMode::Height;
    f = FieldsToRender(r);
    EXPECT_FALSE(f.colour || f.intensity || f.classification);
    EXPECT_TRUE(FieldsToRender(r, /*viewer=*/true).classification);  // the viewer's class table
    r.colour = ColourMode::Intensity;
    r.opacityBy = OpacityByAttribute{"user_data", {{3, 0.5}}};
    f = FieldsToRender(r);
    EXPECT_TRUE(f.intensity && f.userData);
    EXPECT_FALSE(f.colour || f.gpsTime);
    r.opacityBy->attribute = "part";  // not a LAS column: everything
    f = FieldsToRender(r);
    EXPECT_TRUE(f.colour && f.gpsTime && f.pointSource && f.nir && f.returns);
}

}  // namespace
}  // namespace lucent::pipelines
