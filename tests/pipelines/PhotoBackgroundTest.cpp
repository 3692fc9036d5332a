// The photo behind a render: the fit rules on photos whose pixels are known, a pixel no
// point reaches showing the fitted and dimmed photo unchanged, and the photo's errors.
#include "lucent/pipelines/PhotoBackground.h"

#include <gtest/gtest.h>

#include "lucent/io/PngFile.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/render_cpu/StochasticRenderer.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::pipelines {
namespace {

// A w x h photo whose pixel (x, y) is (10x + 1, 10y + 2, 7), distinct everywhere.
io::PhotoRGB8 Numbered(int w, int h) {
    io::PhotoRGB8 p;
    p.width = w, p.height = h;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) p.rgb.insert(p.rgb.end(), {std::uint8_t(10 * x + 1), std::uint8_t(10 * y + 2), 7});
    return p;
}

Eigen::Vector3d Byte(const io::PhotoRGB8& p, int x, int y) {
    const std::uint8_t* v = &p.rgb[(std::size_t(y) * std::size_t(p.width) + std::size_t(x)) * 3];
    return {double(v[0]), double(v[1]), double(v[2])};
}

void ExpectPixel(const ImageRGB& image, int x, int y, const Eigen::Vector3d& expected) {
    for (int ch = 0; ch < 3; ++ch) EXPECT_FLOAT_EQ(image.At(x, y)[ch], float(expected[ch])) << x << "," << y << " ch " << ch;
}

const Eigen::Vector3f kFill(0.1f, 0.2f, 0.3f);

TEST(PhotoBackground, APhotoAtTheImageSizeIsTakenPixelForPixelAndDimmed) {
    const io::PhotoRGB8 photo = Numbered(6, 4);
    for (const BackgroundFit fit : {BackgroundFit::Cover, BackgroundFit::Contain, BackgroundFit::Stretch}) {
        const ImageRGB bg = PhotoBackground(photo, fit, 0.25, kFill, 6, 4).Region(0, 0, 6, 4);
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 6; ++x) ExpectPixel(bg, x, y, Byte(photo, x, y) * 0.75 / 255.0);
    }
}

TEST(PhotoBackground, CoverCropsTheExcessAndCentres) {
    // 8 x 4 onto 4 x 4: the scale that covers is 1, so columns 2..5 show, unscaled.
    const io::PhotoRGB8 photo = Numbered(8, 4);
    const ImageRGB bg = PhotoBackground(photo, BackgroundFit::Cover, 0, kFill, 4, 4).Region(0, 0, 4, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) ExpectPixel(bg, x, y, Byte(photo, x + 2, y) / 255.0);
}

TEST(PhotoBackground, ContainFitsInsideWithBarsOfTheBackground) {
    // 8 x 4 into 4 x 4: scaled by 1/2 to 4 x 2, rows 1 and 2; each pixel the mean of 2 x 2.
    const io::PhotoRGB8 photo = Numbered(8, 4);
    const ImageRGB bg = PhotoBackground(photo, BackgroundFit::Contain, 0, kFill, 4, 4).Region(0, 0, 4, 4);
    for (int x = 0; x < 4; ++x) {
        ExpectPixel(bg, x, 0, kFill.cast<double>());
        ExpectPixel(bg, x, 3, kFill.cast<double>());
        for (int y = 1; y <= 2; ++y) {
            const int px = 2 * x, py = 2 * (y - 1);
            const Eigen::Vector3d mean =
                (Byte(photo, px, py) + Byte(photo, px + 1, py) + Byte(photo, px, py + 1) + Byte(photo, px + 1, py + 1)) / 4;
            ExpectPixel(bg, x, y, mean / 255.0);
        }
    }
}

TEST(PhotoBackground, StretchScalesEachAxisOnItsOwn) {
    // 8 x 4 onto 4 x 4: x halved (2 samples a pixel), y unchanged.
    const io::PhotoRGB8 photo = Numbered(8, 4);
    const ImageRGB bg = PhotoBackground(photo, BackgroundFit::Stretch, 0, kFill, 4, 4).Region(0, 0, 4, 4);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) ExpectPixel(bg, x, y, (Byte(photo, 2 * x, y) + Byte(photo, 2 * x + 1, y)) / 2 / 255.0);
}

TEST(PhotoBackground, ARegionIsThatPartOfTheWholeFit) {
    const io::PhotoRGB8 photo = Numbered(13, 7);
    const PhotoBackground bg(photo, BackgroundFit::Cover, 0.1, kFill, 31, 17);
    const ImageRGB whole = bg.Region(0, 0, 31, 17), part = bg.Region(9, 5, 12, 8);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 12; ++x) EXPECT_EQ(part.At(x, y), whole.At(x + 9, y + 5));
}

TEST(PhotoBackground, ParsesTheFitRulesAndNamesTheField) {
    EXPECT_EQ(*ParseBackgroundFit("contain"), BackgroundFit::Contain);
    EXPECT_EQ(Name(*ParseBackgroundFit("stretch")), "stretch");
    auto bad = ParseBackgroundFit("fill");
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error(), "bg_fit: expected cover, contain or stretch, got 'fill'");
}

PointCloud Building(std::size_t points) {
    scene::SceneOptions o;
    o.kind = scene::SceneKind::Building, o.points = points, o.seed = 5, o.normals = true;
    return *scene::GenerateScene(o);
}

// A photo the size of the image, pixel (x, y) a hash of its place.
std::filesystem::path WriteNoisePhoto(int w, int h, const std::string& name) {
    ImageRGB photo(w, h);
    for (std::size_t i = 0; i < photo.rgb.size(); ++i) photo.rgb[i] = float((i * 2654435761u >> 7) % 256) / 255.f;
    const auto path = std::filesystem::path(::testing::TempDir()) / name;
    EXPECT_TRUE(io::WritePng(photo, path));
    return path;
}

TEST(PhotoBackground, APixelNoPointReachesShowsThePhotoFittedAndDimmed) {
    RenderRequest r;
    r.width = 96, r.height = 64, r.repeat = 16;
    r.bgImage = WriteNoisePhoto(96, 64, "noise.png");
    r.bgFit = BackgroundFit::Stretch, r.bgDim = 0.3;
    auto cloud = PrepareCloud(Building(30000), r);
    ASSERT_TRUE(cloud) << cloud.error();
    auto prepared = PrepareRender(*cloud, r);
    ASSERT_TRUE(prepared) << prepared.error();
    ASSERT_TRUE(prepared->frame.backgroundImage);
    render_cpu::StochasticRenderer renderer(prepared->buffer);
    const ImageRGB image = renderer.Render(prepared->frame);
    const spbr::SubsetSums sums = renderer.Sums();
    ASSERT_EQ(sums.weights.size(), std::size_t(96 * 64));
    const io::PhotoRGB8 photo = *io::ReadPhoto(r.bgImage);
    std::size_t empty = 0, covered = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 96; ++x) {
            const std::size_t px = std::size_t(y) * 96 + std::size_t(x);
            if (sums.values[px * 4 + 3] != 0) {
                ++covered;
                continue;
            }
            ++empty;
            ExpectPixel(image, x, y, Byte(photo, x, y) * 0.7 / 255.0);
        }
    EXPECT_GT(empty, 500u);    // the sky around the building
    EXPECT_GT(covered, 500u);  // and the building
}

TEST(PhotoBackground, AUniformPhotoRendersAsTheUniformBackground) {
    // Eq. 6 summed as K * C_org and K, then resolved per pixel, against the uniform path's
    // K * C_org + (1 - K) * C_bg summed: the same image but for 16-bit rounding.
    RenderRequest r;
    r.width = 80, r.height = 60, r.repeat = 12, r.background = {0.2f, 0.6f, 0.4f};
    ImageRGB photo(80, 60);
    for (std::size_t i = 0; i < photo.rgb.size(); i += 3) photo.rgb[i] = 51 / 255.f, photo.rgb[i + 1] = 153 / 255.f, photo.rgb[i + 2] = 102 / 255.f;
    const auto path = std::filesystem::path(::testing::TempDir()) / "uniform.png";
    ASSERT_TRUE(io::WritePng(photo, path));
    auto plain = RenderCloud(Building(30000), r);
    r.bgImage = path;
    auto over = RenderCloud(Building(30000), r);
    ASSERT_TRUE(plain && over);
    double worst = 0;
    for (std::size_t i = 0; i < plain->image.rgb.size(); ++i)
        worst = std::max(worst, double(std::abs(plain->image.rgb[i] - over->image.rgb[i])));
    EXPECT_LT(worst, 2e-5);
}

TEST(PhotoBackground, ABadPhotoFailsBeforeTheCloudIsPrepared) {
    RenderRequest r;
    r.width = 32, r.height = 32;
    r.bgImage = std::filesystem::path(::testing::TempDir()) / "missing_photo.jpg";
    bool progressed = false;
    JobControl job;
    job.progress = [&](std::string_view, double) { progressed = true; };
    auto result = RenderCloud(Building(20000), r, job);
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error().rfind("bg_image: ", 0), 0u) << result.error();
    EXPECT_NE(result.error().find("missing_photo.jpg"), std::string::npos);
    EXPECT_FALSE(progressed);
}

TEST(PhotoBackground, TheGpuBackEndIsRefused) {
    RenderRequest r;
    r.bgImage = "photo.jpg", r.backend = Backend::Gpu;
    auto valid = Validate(r);
    ASSERT_FALSE(valid);
    EXPECT_EQ(valid.error(), "bg_image: the GPU back end draws no photo background yet; use the CPU back end");
}

}  // namespace
}  // namespace lucent::pipelines
