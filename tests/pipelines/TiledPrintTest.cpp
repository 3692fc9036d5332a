// A print in tiles is the one image it stands for, byte for byte: the tiles are windows
// of one camera with one s and one set of multiplicities. Forced at small sizes with
// small tiles (and tiles that do not divide the image).
#include "lucent/pipelines/TiledPrint.h"

#include <gtest/gtest.h>

#include "lucent/io/PngFile.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::pipelines {
namespace {

PointCloud Building(std::size_t points) {
    scene::SceneOptions o;
    o.kind = scene::SceneKind::Building, o.points = points, o.seed = 9, o.normals = true;
    return *scene::GenerateScene(o);
}

std::filesystem::path Temp(const std::string& name) { return std::filesystem::path(::testing::TempDir()) / name; }

// The untiled image's PNG pixels, against the print's.
void ExpectTiledEqualsUntiled(RenderRequest r, int tile, const std::string& name) {
    auto whole = RenderCloud(Building(40000), r);
    ASSERT_TRUE(whole) << whole.error();
    ASSERT_TRUE(io::WritePng(whole->image, Temp(name + "_whole.png")));
    r.tileSize = tile;
    auto print = RenderTiledPrint(Building(40000), r, Temp(name + "_tiled.png"));
    ASSERT_TRUE(print) << print.error();
    EXPECT_EQ(print->tilesX, (r.width + tile - 1) / tile);
    EXPECT_EQ(print->render.crossSection, whole->report.crossSection);
    const auto a = io::ReadPng(Temp(name + "_whole.png")), b = io::ReadPng(Temp(name + "_tiled.png"));
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->image.rgb.size(), b->image.rgb.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a->image.rgb.size(); ++i) differ += a->image.rgb[i] != b->image.rgb[i];
    EXPECT_EQ(differ, 0u);
    double sum = 0;
    for (const float v : a->image.rgb) sum += v;
    EXPECT_GT(sum, 1000.0);  // the building is in the picture
}

TEST(TiledPrint, PerspectiveTilesEqualTheWholeImage) {
    RenderRequest r;
    r.width = 203, r.height = 141, r.repeat = 16;
    ExpectTiledEqualsUntiled(r, 48, "perspective");
}

TEST(TiledPrint, OrthographicTilesWithAPhotoEqualTheWholeImage) {
    RenderRequest r;
    r.width = 160, r.height = 120, r.repeat = 12, r.orthographic = true, r.pointSizePx = 2.5;
    ImageRGB photo(37, 23);
    for (std::size_t i = 0; i < photo.rgb.size(); ++i) photo.rgb[i] = float((i * 97) % 256) / 255.f;
    ASSERT_TRUE(io::WritePng(photo, Temp("print_photo.png")));
    r.bgImage = Temp("print_photo.png"), r.bgDim = 0.2;
    ExpectTiledEqualsUntiled(r, 33, "ortho_photo");
}

TEST(TiledPrint, TheScaleBarCrossesTilesAsOnTheWholeImage) {
    // 10 px type at this size: the bar (x 10..60, y 121..131) and its labels cross the
    // tile borders at x = 40 and y = 120.
    RenderRequest r;
    r.width = 203, r.height = 141, r.repeat = 8, r.orthographic = true, r.scaleBar = true, r.metresPerPixel = 0.08;
    ExpectTiledEqualsUntiled(r, 40, "scale_bar");
}

TEST(TiledPrint, PointsAreSizedOnThePreview) {
    // A 3000 x 2000 print is sized on its 1024 x 683 preview: the s of that render.
    PointCloud building = Building(40000);
    RenderRequest preview;
    preview.width = 1024, preview.height = 683;
    RenderRequest print = preview;
    print.width = 3000, print.height = 2000, print.tileSize = 1024;
    auto cloud = PrepareCloud(building, preview);
    ASSERT_TRUE(cloud);
    auto a = PrepareRender(*cloud, preview), b = PrepareRender(*cloud, print);
    ASSERT_TRUE(a && b);
    EXPECT_EQ(PreviewCamera(print, b->report.camera).height, 683);
    EXPECT_DOUBLE_EQ(b->report.pointSizePx, a->report.pointSizePx);
    EXPECT_NEAR(b->report.crossSection, a->report.crossSection, 1e-12 * a->report.crossSection);
    EXPECT_EQ(b->buffer.DrawCount(), a->buffer.DrawCount());  // the same multiplicities
}

TEST(TiledPrint, ALargerPrintIsTheWholeImageOfItsCrossSection) {
    // Past 1024 px the print's s comes from the preview; the untiled image given that s
    // (as the print's own command line gives it) is the print, pixel for pixel.
    RenderRequest r;
    r.width = 1300, r.height = 500, r.repeat = 6, r.tileSize = 512;
    auto print = RenderTiledPrint(Building(40000), r, Temp("wide_tiled.png"));
    ASSERT_TRUE(print) << print.error();
    RenderRequest whole = r;
    whole.tileSize.reset();
    whole.crossSection = print->render.crossSection;
    auto image = RenderCloud(Building(40000), whole);
    ASSERT_TRUE(image) << image.error();
    ASSERT_TRUE(io::WritePng(image->image, Temp("wide_whole.png")));
    const auto a = io::ReadPng(Temp("wide_whole.png")), b = io::ReadPng(Temp("wide_tiled.png"));
    ASSERT_TRUE(a && b);
    EXPECT_TRUE(a->image.rgb == b->image.rgb);
}

TEST(TiledPrint, RefusesWhatItCannotDo) {
    RenderRequest r;
    r.width = 40000, r.height = 30000;
    auto tooBig = Validate(r);
    ASSERT_FALSE(tooBig);
    EXPECT_NE(tooBig.error().find("larger prints render in tiles, tile_size"), std::string::npos);
    r.tileSize = 2048;
    EXPECT_TRUE(Validate(r));
    r.tileSize = 8;
    EXPECT_EQ(Validate(r).error(), "tile_size: must lie in [16, 8192], got 8");
    r.tileSize = 64;
    EXPECT_EQ(RenderCloud(Building(1000), r).error().rfind("tile_size: a tiled print streams to a PNG file", 0), 0u);
}

}  // namespace
}  // namespace lucent::pipelines
