#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "TestFiles.h"
#include "lucent/io/PfmFile.h"
#include "lucent/io/PngFile.h"

namespace lucent::io {
namespace {

ImageRGB Gradient(int w, int h) {
    ImageRGB image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* p = image.rgb.data() + (std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3;
            p[0] = float(x) / float(w - 1), p[1] = float(y) / float(h - 1), p[2] = float(x + y) * 0.37f - 1.f;
        }
    return image;
}

TEST(PngFile, RoundTripsPixelsAndTextChunks) {
    const auto dir = test::TestDir();
    const ImageRGB image = Gradient(37, 21);
    const PngText text = {{"lucent.repetitions", "100"}, {"lucent.camera", "eye=1,2,3 fov=45"}, {"Empty", ""}};
    ASSERT_TRUE(WritePng(image, dir / "a.png", text));
    auto back = ReadPng(dir / "a.png");
    ASSERT_TRUE(back) << back.error();
    ASSERT_EQ(back->image.width, 37);
    ASSERT_EQ(back->image.height, 21);
    for (std::size_t i = 0; i < image.rgb.size(); ++i) {
        const float expected = std::round(std::clamp(image.rgb[i], 0.f, 1.f) * 255.f) / 255.f;
        ASSERT_EQ(back->image.rgb[i], expected) << i;
    }
    EXPECT_EQ(back->text, text);
    EXPECT_EQ(test::FilesIn(dir), (std::vector<std::string>{"a.png"}));
}

TEST(PngFile, MapsValuesLinearlyWithClampAndRound) {
    const auto dir = test::TestDir();
    ImageRGB image(6, 1);
    image.rgb = {0.5f, 0.2f, -1.f, 2.f, 1.f, 0.f, 0.001f, 0.002f, 0.998f, NAN, INFINITY, 0.25f,
                 0.75f, 0.1f, 0.9f, 0.3f, 0.6f, 0.7f};
    ASSERT_TRUE(WritePng(image, dir / "v.png"));
    auto back = ReadPng(dir / "v.png");
    ASSERT_TRUE(back) << back.error();
    const int expected[] = {128, 51, 0, 255, 255, 0, 0, 1, 254, 0, 255, 64, 191, 26, 230, 77, 153, 179};
    for (std::size_t i = 0; i < 18; ++i) EXPECT_EQ(std::lround(back->image.rgb[i] * 255.f), expected[i]) << i;
}

TEST(PngFile, ErrorsNameTheFile) {
    const auto dir = test::TestDir();
    test::WriteBytes(dir / "not.png", "GIF89a");
    auto r = ReadPng(dir / "not.png");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), (dir / "not.png").string() + ": not a png file (bad signature)");

    ASSERT_TRUE(WritePng(Gradient(8, 8), dir / "cut.png"));
    const std::string bytes = test::ReadBytes(dir / "cut.png");
    test::WriteBytes(dir / "cut.png", bytes.substr(0, bytes.size() / 2));
    r = ReadPng(dir / "cut.png");
    ASSERT_FALSE(r);
    EXPECT_TRUE(r.error().starts_with((dir / "cut.png").string() + ": bad png (")) << r.error();

    auto w = WritePng(Gradient(2, 2), dir / "k.png", {{"", "x"}});
    ASSERT_FALSE(w);
    EXPECT_EQ(w.error(), (dir / "k.png").string() + ": png text key '' must be 1-79 printable characters");
    EXPECT_FALSE(WritePng(ImageRGB{}, dir / "e.png"));
    EXPECT_EQ(test::FilesIn(dir), (std::vector<std::string>{"cut.png", "not.png"}));
}

TEST(PfmFile, RoundTripsLinearValuesExactly) {
    const auto dir = test::TestDir();
    ImageRGB image = Gradient(13, 7);
    image.rgb[5] = 1e6f, image.rgb[6] = -3.25f, image.rgb[7] = 1e-20f;
    ASSERT_TRUE(WritePfm(image, dir / "a.pfm"));
    auto back = ReadPfm(dir / "a.pfm");
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->width, 13);
    EXPECT_EQ(back->height, 7);
    EXPECT_EQ(back->rgb, image.rgb);
}

TEST(PfmFile, StoresTheTopRowLast) {
    const auto dir = test::TestDir();
    ImageRGB image(1, 2);
    image.rgb = {1, 2, 3, 4, 5, 6};  // row 0 (top) = 1 2 3, row 1 (bottom) = 4 5 6
    ASSERT_TRUE(WritePfm(image, dir / "o.pfm"));
    const std::string bytes = test::ReadBytes(dir / "o.pfm");
    const std::string header = "PF\n1 2\n-1.0\n";
    ASSERT_EQ(bytes.size(), header.size() + 24);
    EXPECT_EQ(bytes.substr(0, header.size()), header);
    float values[6];
    std::memcpy(values, bytes.data() + header.size(), 24);  // the test machine is little endian
    EXPECT_EQ(std::vector<float>(values, values + 6), (std::vector<float>{4, 5, 6, 1, 2, 3}));
}

TEST(PfmFile, ReadsBigEndianAndGreyscaleMaps) {
    const auto dir = test::TestDir();
    std::string bytes = "Pf\n2 1\n1.0\n";
    for (float v : {0.5f, 2.f}) {
        char b[4];
        std::memcpy(b, &v, 4);
        std::reverse(b, b + 4);
        bytes.append(b, 4);
    }
    test::WriteBytes(dir / "g.pfm", bytes);
    auto image = ReadPfm(dir / "g.pfm");
    ASSERT_TRUE(image) << image.error();
    EXPECT_EQ(image->rgb, (std::vector<float>{0.5f, 0.5f, 0.5f, 2, 2, 2}));
}

TEST(PfmFile, TruncatedOrHostileHeadersAreClearErrors) {
    const auto dir = test::TestDir();
    test::WriteBytes(dir / "t.pfm", "PF\n4 3\n-1.0\n" + std::string(100, '\0'));
    auto r = ReadPfm(dir / "t.pfm");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), (dir / "t.pfm").string() + ": header promises 4x3 pixels, file ends after 8");
    test::WriteBytes(dir / "h.pfm", "PF\n100000000 100000000\n-1.0\n");
    r = ReadPfm(dir / "h.pfm");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), (dir / "h.pfm").string() + ": header promises 100000000x100000000 pixels, file ends after 0");
    test::WriteBytes(dir / "m.pfm", "P6\n1 1\n255\n");
    r = ReadPfm(dir / "m.pfm");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), (dir / "m.pfm").string() + ": not a pfm file (missing \"PF\" magic)");
    test::WriteBytes(dir / "s.pfm", "PF\n-1 1\n-1.0\n");
    r = ReadPfm(dir / "s.pfm");
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error(), (dir / "s.pfm").string() + ": bad pfm size '-1 1'");
}

}  // namespace
}  // namespace lucent::io
