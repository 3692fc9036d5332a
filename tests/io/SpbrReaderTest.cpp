#include "lucent/io/SpbrReader.h"

#include "lucent/io/ReadPointCloud.h"

#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "TestFiles.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

std::span<const std::uint8_t> Bytes(std::string_view s) { return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}; }

std::string Record(float x, float y, float z, float nx, float ny, float nz, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    std::string out(27, '\0');
    const float v[6] = {x, y, z, nx, ny, nz};
    std::memcpy(out.data(), v, 24);
    out[24] = char(r), out[25] = char(g), out[26] = char(b);
    return out;
}

using test::Warnings;

TEST(SpbrReader, MapsHeaderDirectivesToSettings) {
    const std::string text =
        "#/SPBR_ASCII_Data\n#/RepeatLevel 100\n#/ImageResolution 1024\n#/BGColorRGBByte 0 0 32\n"
        "#/ColorRGB 1 0.5 0\n#/Shading 0\n#/LambertShading 0.7 0.3\n#/CameraPosition 0 0 12\n#/LookAt 1 2 3\n"
        "#/ViewAngle 45\n#/OrthogonalCamera\n#/NumParticles 2\n#/EndHeader\n"
        "1 2 3 0 0 1 255 0 0\n4 5 6 0 1 0 0 255 0\n";
    auto file = DecodeSpbr(Bytes(text), "a.spbr", {});
    ASSERT_TRUE(file) << file.error();
    const SpbrSettings& s = file->settings;
    EXPECT_EQ(s.repeatLevel, 100);
    EXPECT_EQ(s.imageResolutionPx, 1024);
    EXPECT_EQ(s.background, (SpbrSettings::Rgb{0, 0, 32}));
    EXPECT_EQ(s.forcedColour, (SpbrSettings::Rgb{255, 128, 0}));
    EXPECT_EQ(s.shading, false);
    ASSERT_TRUE(s.lambert);
    EXPECT_FLOAT_EQ(s.lambert->kd, 0.7f);
    EXPECT_EQ(s.cameraPosition, Eigen::Vector3d(0, 0, 12));
    EXPECT_EQ(s.lookAt, Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(s.viewAngleDeg, 45.0);
    EXPECT_EQ(s.orthographic, true);
    const PointCloud& c = file->cloud;
    ASSERT_EQ(c.Size(), 2u);
    EXPECT_EQ(c.World(1), Eigen::Vector3d(4, 5, 6));
    EXPECT_EQ(c.ny[1], 1.f);
    EXPECT_EQ(c.rgba[1], PackRgb(0, 255, 0));
}

TEST(SpbrReader, ReadsAsciiLinesWithoutColourOrNormals) {
    auto six = DecodeSpbr(Bytes("#/SPBR_ASCII_Data\n1 2 3 0 0 1\n"), "a.spbr", {});
    ASSERT_TRUE(six) << six.error();
    EXPECT_TRUE(six->cloud.HasNormals());
    EXPECT_FALSE(six->cloud.HasColour());
    auto three = DecodeSpbr(Bytes("#/SPBR_ASCII_Data\n1 2 3\n"), "a.spbr", {});
    ASSERT_TRUE(three) << three.error();
    EXPECT_FALSE(three->cloud.HasNormals());
}

TEST(SpbrReader, AppliesOriginBaseVectorsAndReversedNormals) {
    // e1 = y axis, e2 = -x axis, so e3 = z: a quarter turn about z, then the origin.
    const std::string text =
        "#/SPBR_ASCII_Data\n#/Origin 500000 4000000 10\n#/BaseVector 0 1 0 -1 0 0\n#/ReverseNormals 1\n"
        "1 0 0 1 0 0\n";
    auto file = DecodeSpbr(Bytes(text), "a.spbr", {});
    ASSERT_TRUE(file) << file.error();
    const Eigen::Vector3d w = file->cloud.World(0);
    EXPECT_NEAR(w.x(), 500000, 1e-9);
    EXPECT_NEAR(w.y(), 4000001, 1e-9);
    EXPECT_NEAR(w.z(), 10, 1e-9);
    EXPECT_FLOAT_EQ(file->cloud.ny[0], -1.f);  // turned to +y, then reversed
}

TEST(SpbrReader, ReadsBinaryRecords) {
    const std::string text = "#/SPBR_Binary_Data\n#/RepeatLevel 10\n#/NumParticles 2\n#/EndHeader\n" +
                             Record(1, 2, 3, 0, 0, 1, 10, 20, 30) + Record(-1, -2, -3, 1, 0, 0, 40, 50, 60);
    auto file = DecodeSpbr(Bytes(text), "b.spbr", {});
    ASSERT_TRUE(file) << file.error();
    ASSERT_EQ(file->cloud.Size(), 2u);
    EXPECT_EQ(file->settings.repeatLevel, 10);
    EXPECT_EQ(file->cloud.World(1), Eigen::Vector3d(-1, -2, -3));
    EXPECT_EQ(file->cloud.nx[1], 1.f);
    EXPECT_EQ(file->cloud.rgba[0], PackRgb(10, 20, 30));
}

TEST(SpbrReader, WarnsWhenNumParticlesDisagreesWithTheRecords) {
    Warnings w;
    const std::string text = "#/SPBR_Binary_Data\n#/NumParticles 1000000000000\n#/EndHeader\n" +
                             Record(1, 2, 3, 0, 0, 1, 10, 20, 30) + "xyz";
    auto file = DecodeSpbr(Bytes(text), "b.spbr", w.Options());
    ASSERT_TRUE(file) << file.error();
    EXPECT_EQ(file->cloud.Size(), 1u);
    ASSERT_EQ(w.seen.size(), 1u);
    EXPECT_EQ(w.seen[0], "b.spbr: #/NumParticles says 1000000000000, the file holds 1 records and a partial one; using 1");
}

TEST(SpbrReader, WarnsAboutUnknownDirectives) {
    Warnings w;
    auto file = DecodeSpbr(Bytes("#/SPBR_ASCII_Data\n#/Sparkle 3\n#/PointSize 2\n1 2 3\n"), "a.spbr", w.Options());
    ASSERT_TRUE(file) << file.error();
    ASSERT_EQ(w.seen.size(), 2u);
    EXPECT_EQ(w.seen[0], "a.spbr:2: #/Sparkle: unknown directive; ignored");
    EXPECT_EQ(w.seen[1], "a.spbr:3: #/PointSize is for SPBR's viewer; ignored");
}

TEST(SpbrReader, RejectsFilesWithoutTheMarker) {
    auto file = DecodeSpbr(Bytes("1 2 3\n"), "a.spbr", {});
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error(), "a.spbr: not an SPBR file (the first line must be #/SPBR_ASCII_Data or #/SPBR_Binary_Data)");
}

TEST(SpbrReader, RejectsDirectivesWithTooFewNumbers) {
    auto file = DecodeSpbr(Bytes("#/SPBR_ASCII_Data\n#/LambertShading 0.5\n"), "a.spbr", {});
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error(), "a.spbr:2: #/LambertShading needs 2 numbers, got 1");
}

TEST(SpbrReader, RejectsDirectivesWithNonNumbers) {
    auto file = DecodeSpbr(Bytes("#/SPBR_ASCII_Data\n#/RepeatLevel many\n"), "a.spbr", {});
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error(), "a.spbr:2: #/RepeatLevel: 'many' is not a number");
}

TEST(SpbrReader, RejectsOutOfRangeRepeatLevels) {
    auto file = DecodeSpbr(Bytes("#/SPBR_ASCII_Data\n#/RepeatLevel 0\n"), "a.spbr", {});
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error(), "a.spbr:2: #/RepeatLevel: 0 is outside 1..1000000");
}

TEST(SpbrReader, RejectsParallelBaseVectors) {
    auto file = DecodeSpbr(Bytes("#/SPBR_ASCII_Data\n#/BaseVector 1 0 0 2 0 0\n"), "a.spbr", {});
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error(), "a.spbr:2: #/BaseVector: the two vectors are parallel or zero");
}

TEST(SpbrReader, RejectsAsciiLinesWithOddFieldCounts) {
    auto file = DecodeSpbr(Bytes("#/SPBR_ASCII_Data\n1 2 3 4\n"), "a.spbr", {});
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error(), "a.spbr:2: expected 3, 6 or 9 fields, got 4");
}

TEST(SpbrReader, RejectsAsciiLinesUnlikeTheFirst) {
    auto file = DecodeSpbr(Bytes("#/SPBR_ASCII_Data\n1 2 3\n1 2 3 0 0 1\n"), "a.spbr", {});
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error(), "a.spbr:3: expected 3 fields like the first point, got 6");
}

TEST(SpbrReader, RejectsBinaryWithoutEndHeader) {
    auto file = DecodeSpbr(Bytes("#/SPBR_Binary_Data\n#/NumParticles 1\n"), "b.spbr", {});
    ASSERT_FALSE(file);
    EXPECT_EQ(file.error(), "b.spbr: binary SPBR header has no #/EndHeader");
}

TEST(SpbrWriter, RoundTripsUtmCoordinatesNormalsColourAndSettings) {
    PointCloud cloud;
    cloud.origin = {512345.0, 4123456.0, 100.0};
    cloud.x = {0.789f, -1.25f}, cloud.y = {0.5f, 2.f}, cloud.z = {0.f, 3.f};
    cloud.nx = {0.f, 1.f}, cloud.ny = {0.f, 0.f}, cloud.nz = {1.f, 0.f};
    cloud.rgba = {PackRgb(1, 2, 3), PackRgb(250, 251, 252)};
    SpbrSettings settings;
    settings.repeatLevel = 50;
    settings.background = SpbrSettings::Rgb{255, 255, 255};
    settings.lambert = SpbrSettings::Lambert{0.5f, 0.5f};
    settings.cameraPosition = Eigen::Vector3d(512345.5, 4123456.5, 200.0);
    const fs::path path = fs::path(::testing::TempDir()) / "roundtrip.spbr";
    ASSERT_TRUE(WriteSpbrFile(cloud, settings, path, {}));
    auto back = ReadSpbrFile(path, {});
    ASSERT_TRUE(back) << back.error();
    ASSERT_EQ(back->cloud.Size(), 2u);
    EXPECT_EQ(back->cloud.origin, cloud.origin);
    EXPECT_EQ(back->cloud.x, cloud.x);
    EXPECT_EQ(back->cloud.nx, cloud.nx);
    EXPECT_EQ(back->cloud.rgba, cloud.rgba);
    EXPECT_EQ(back->settings.repeatLevel, 50);
    EXPECT_EQ(back->settings.background, settings.background);
    EXPECT_EQ(back->settings.cameraPosition, settings.cameraPosition);
    EXPECT_FLOAT_EQ(back->settings.lambert->ka, 0.5f);
}

}  // namespace
}  // namespace lucent::io

namespace lucent::io {
namespace {

TEST(ReadPointCloud, ReadsAndWritesLasAndSpbrByExtension) {
    PointCloud cloud;
    cloud.origin = {637000.0, 849000.0, 400.0};
    cloud.x = {1.25f, -3.5f}, cloud.y = {0.f, 2.f}, cloud.z = {10.f, 20.f};
    cloud.rgba = {PackRgb(255, 0, 0), PackRgb(0, 0, 255)};
    for (const char* name : {"t.las", "t.spbr", "T.LAS"}) {
        SCOPED_TRACE(name);
        const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / name;
        ASSERT_TRUE(WritePointCloud(cloud, path));
        auto back = ReadPointCloud(path);
        ASSERT_TRUE(back) << back.error();
        ASSERT_EQ(back->Size(), 2u);
        EXPECT_NEAR(back->World(1).x(), 636996.5, 1e-4);
        EXPECT_EQ(back->rgba, cloud.rgba);
    }
}

}  // namespace
}  // namespace lucent::io
