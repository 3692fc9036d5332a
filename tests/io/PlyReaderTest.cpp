#include "lucent/io/PlyReader.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "TestFiles.h"

namespace lucent::io {
namespace {

using test::Encoding;
using test::MakePly;
using test::TestElement;
using test::TestProperty;
using test::XyzVertices;

// Extreme and ordinary values of each type, exactly representable in it.
std::vector<double> SampleValues(ScalarType type) {
    switch (type) {
        case ScalarType::Int8: return {-128, -1, 0, 1, 127};
        case ScalarType::UInt8: return {0, 1, 128, 254, 255};
        case ScalarType::Int16: return {-32768, -1, 0, 300, 32767};
        case ScalarType::UInt16: return {0, 1, 257, 40000, 65535};
        case ScalarType::Int32: return {-2147483648.0, -1, 0, 123456789, 2147483647};
        case ScalarType::UInt32: return {0, 1, 65536, 3000000000.0, 4294967295.0};
        case ScalarType::Float32: return {-3.5, 0, 1.0 / 3.0, 1e-30, 3.4e38};
        case ScalarType::Float64: return {-1e300, 0, 0.1, 1.0 / 3.0, 123456789.123456789};
    }
    return {};
}

std::string Describe(ScalarType type, Encoding encoding) {
    return std::string(Name(type)) + " in " + std::string(test::EncodingName(encoding));
}

Result<PointCloud> ReadText(const std::filesystem::path& path, std::string_view bytes, const ReadOptions& options = {}) {
    test::WriteBytes(path, bytes);
    return ReadPly(path, options);
}

TEST(PlyReader, ReadsAttributesOfEveryTypeInEveryEncoding) {
    const auto dir = test::TestDir();
    for (ScalarType type : test::kTypes) {
        for (Encoding encoding : test::kEncodings) {
            const std::vector<double> values = SampleValues(type);
            TestElement vertex{"vertex", {{"x"}, {"y"}, {"z"}, {"value", type}}, {}};
            for (std::size_t i = 0; i < values.size(); ++i) vertex.rows.push_back({double(i), 0, 0, values[i]});
            auto cloud = ReadText(dir / "t.ply", MakePly(encoding, {vertex}));
            ASSERT_TRUE(cloud) << cloud.error();
            SCOPED_TRACE(Describe(type, encoding));
            ASSERT_EQ(cloud->Size(), values.size());
            const Attribute* a = cloud->FindAttribute("value");
            ASSERT_NE(a, nullptr);
            EXPECT_EQ(a->Type(), type);
            for (std::size_t i = 0; i < values.size(); ++i) {
                const double expected = type == ScalarType::Float32 ? double(float(values[i])) : values[i];
                EXPECT_EQ(a->Get(i), expected) << "value " << i;
                EXPECT_EQ(cloud->x[i], float(i));
            }
        }
    }
}

TEST(PlyReader, ReadsPositionsOfEveryTypeInEveryEncoding) {
    const auto dir = test::TestDir();
    for (ScalarType type : test::kTypes) {
        for (Encoding encoding : test::kEncodings) {
            SCOPED_TRACE(Describe(type, encoding));
            auto cloud = ReadText(dir / "t.ply", MakePly(encoding, {XyzVertices({{1, 2, 3}, {7, -0.0, 100}}, type)}));
            ASSERT_TRUE(cloud) << cloud.error();
            ASSERT_EQ(cloud->Size(), 2u);
            EXPECT_EQ(cloud->World(0), Eigen::Vector3d(1, 2, 3));
            EXPECT_EQ(cloud->World(1), Eigen::Vector3d(7, 0, 100));
            // Only float32 positions are taken as they are; others get the first point as origin.
            if (type == ScalarType::Float32) EXPECT_TRUE(cloud->origin.isZero());
            else EXPECT_EQ(cloud->origin, Eigen::Vector3d(1, 2, 3));
        }
    }
}

TEST(PlyReader, DoublePositionsKeepMillimetresAtUtmScale) {
    const auto dir = test::TestDir();
    // 1 km apart around a UTM coordinate: float32 alone would keep ~6 cm here.
    const std::vector<std::vector<double>> rows = {{512345.6789, 5412345.1234, 312.0005},
                                                   {513345.6781, 5411345.1239, 298.0001},
                                                   {512845.0003, 5412000.9997, 305.5555}};
    for (Encoding encoding : test::kEncodings) {
        SCOPED_TRACE(test::EncodingName(encoding));
        auto cloud = ReadText(dir / "utm.ply", MakePly(encoding, {XyzVertices(rows, ScalarType::Float64)}));
        ASSERT_TRUE(cloud) << cloud.error();
        EXPECT_EQ(cloud->origin, Eigen::Vector3d(512346, 5412345, 312));
        for (std::size_t i = 0; i < rows.size(); ++i)
            for (int a = 0; a < 3; ++a) EXPECT_NEAR(cloud->World(i)[a], rows[i][std::size_t(a)], 1e-4);
    }
}

TEST(PlyReader, ScalesUshortAndFloatColoursToEightBits) {
    const auto dir = test::TestDir();
    for (Encoding encoding : test::kEncodings) {
        SCOPED_TRACE(test::EncodingName(encoding));
        TestElement ushorts{"vertex",
                            {{"x"}, {"y"}, {"z"}, {"red", ScalarType::UInt16}, {"green", ScalarType::UInt16},
                             {"blue", ScalarType::UInt16}},
                            {{0, 0, 0, 65535, 0, 257}, {0, 0, 0, 32896, 128, 129}, {0, 0, 0, 65280, 385, 386}}};
        auto a = ReadText(dir / "u.ply", MakePly(encoding, {ushorts}));
        ASSERT_TRUE(a) << a.error();
        ASSERT_TRUE(a->HasColour());
        EXPECT_EQ(a->rgba[0], PackRgb(255, 0, 1));
        EXPECT_EQ(a->rgba[1], PackRgb(128, 0, 1));    // 128/257 rounds down, 129/257 up
        EXPECT_EQ(a->rgba[2], PackRgb(254, 1, 2));    // 385/257 = 1.498, 386/257 = 1.502

        TestElement floats{"vertex",
                           {{"x"}, {"y"}, {"z"}, {"red", ScalarType::Float32}, {"green", ScalarType::Float32},
                            {"blue", ScalarType::Float64}},
                           {{0, 0, 0, 1.0, 0.5, 0.0}, {0, 0, 0, 2.0, -1.0, 0.2}}};
        auto b = ReadText(dir / "f.ply", MakePly(encoding, {floats}));
        ASSERT_TRUE(b) << b.error();
        EXPECT_EQ(b->rgba[0], PackRgb(255, 128, 0));  // 0.5 * 255 = 127.5 rounds up
        EXPECT_EQ(b->rgba[1], PackRgb(255, 0, 51));   // clamped; 0.2 * 255 = 51
    }
}

TEST(PlyReader, AcceptsColourAliases) {
    const auto dir = test::TestDir();
    for (const char* prefix : {"", "diffuse_"}) {
        const std::string p(prefix);
        const bool shortNames = p.empty();
        TestElement vertex{"vertex",
                           {{"x"}, {"y"}, {"z"},
                            {shortNames ? "r" : p + "red", ScalarType::UInt8},
                            {shortNames ? "g" : p + "green", ScalarType::UInt8},
                            {shortNames ? "b" : p + "blue", ScalarType::UInt8}},
                           {{0, 0, 0, 10, 20, 30}}};
        auto cloud = ReadText(dir / "c.ply", MakePly(Encoding::Little, {vertex}));
        ASSERT_TRUE(cloud) << cloud.error();
        ASSERT_TRUE(cloud->HasColour()) << prefix;
        EXPECT_EQ(cloud->rgba[0], PackRgb(10, 20, 30));
        EXPECT_TRUE(cloud->attributes.empty());
    }
}

TEST(PlyReader, ReadsPropertiesInAnyOrderWithNormalsAndAlpha) {
    const auto dir = test::TestDir();
    for (Encoding encoding : test::kEncodings) {
        SCOPED_TRACE(test::EncodingName(encoding));
        TestElement vertex{"vertex",
                           {{"nz"}, {"blue", ScalarType::UInt8}, {"intensity", ScalarType::UInt16}, {"z", ScalarType::Float32},
                            {"ny"}, {"alpha", ScalarType::UInt8}, {"x"}, {"green", ScalarType::UInt8}, {"nx"},
                            {"red", ScalarType::UInt8}, {"y"}},
                           {{1, 30, 1000, 3, 0, 200, 1, 20, 0, 10, 2}, {0, 3, 7, 6, 1, 100, 4, 2, 0, 1, 5}}};
        auto cloud = ReadText(dir / "o.ply", MakePly(encoding, {vertex}));
        ASSERT_TRUE(cloud) << cloud.error();
        ASSERT_EQ(cloud->Size(), 2u);
        EXPECT_EQ(cloud->Local(0), Eigen::Vector3f(1, 2, 3));
        EXPECT_EQ(cloud->Local(1), Eigen::Vector3f(4, 5, 6));
        EXPECT_EQ(cloud->rgba[0], PackRgb(10, 20, 30));
        EXPECT_EQ(cloud->rgba[1], PackRgb(1, 2, 3));
        EXPECT_EQ(cloud->nz[0], 1.f);
        EXPECT_EQ(cloud->ny[1], 1.f);
        ASSERT_EQ(cloud->attributes.size(), 2u);
        EXPECT_EQ(cloud->attributes[0].name, "intensity");
        EXPECT_EQ(cloud->attributes[0].As<std::uint16_t>(), (std::vector<std::uint16_t>{1000, 7}));
        EXPECT_EQ(cloud->attributes[1].name, "alpha");
        EXPECT_EQ(cloud->attributes[1].As<std::uint8_t>(), (std::vector<std::uint8_t>{200, 100}));
    }
}

TEST(PlyReader, KeepsAnIncompleteColourAsAttributes) {
    const auto dir = test::TestDir();
    TestElement vertex{"vertex", {{"x"}, {"y"}, {"z"}, {"red", ScalarType::UInt8}}, {{0, 0, 0, 9}}};
    auto cloud = ReadText(dir / "r.ply", MakePly(Encoding::Ascii, {vertex}));
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_FALSE(cloud->HasColour());
    ASSERT_NE(cloud->FindAttribute("red"), nullptr);
    EXPECT_EQ(cloud->FindAttribute("red")->Get(0), 9.0);
}

TEST(PlyReader, SkipsFacesAndRangeGridsBeforeAndAfterVertices) {
    const auto dir = test::TestDir();
    const TestElement faces{"face", {{"vertex_indices", ScalarType::Int32, true}, {"flags", ScalarType::UInt8}},
                            {{3, 1}, {4, 2}, {0, 3}}};
    const TestElement grid{"range_grid", {{"vertex_indices", ScalarType::Int32, true}}, {{1}, {0}, {2}, {1}}};
    const TestElement material{"material", {{"shininess", ScalarType::Float32}}, {{0.5}, {0.25}}};
    const TestElement vertices = XyzVertices({{1, 2, 3}, {4, 5, 6}});
    const std::vector<std::vector<TestElement>> layouts = {
        {faces, vertices}, {vertices, faces}, {grid, material, vertices, faces}, {material, vertices, grid}};
    for (Encoding encoding : test::kEncodings) {
        for (std::size_t l = 0; l < layouts.size(); ++l) {
            SCOPED_TRACE(std::string(test::EncodingName(encoding)) + ", layout " + std::to_string(l));
            auto cloud = ReadText(dir / "f.ply", MakePly(encoding, layouts[l]));
            ASSERT_TRUE(cloud) << cloud.error();
            ASSERT_EQ(cloud->Size(), 2u);
            EXPECT_EQ(cloud->Local(0), Eigen::Vector3f(1, 2, 3));
            EXPECT_EQ(cloud->Local(1), Eigen::Vector3f(4, 5, 6));
            EXPECT_TRUE(cloud->attributes.empty());
        }
    }
}

TEST(PlyReader, SkipsListPropertiesInsideVerticesWithAWarning) {
    const auto dir = test::TestDir();
    for (Encoding encoding : test::kEncodings) {
        SCOPED_TRACE(test::EncodingName(encoding));
        TestElement vertex{"vertex",
                           {{"x"}, {"neighbours", ScalarType::Int32, true}, {"y"}, {"z"}, {"weight", ScalarType::Float64}},
                           {{1, 3, 2, 3, 0.5}, {4, 0, 5, 6, 0.25}, {7, 2, 8, 9, 1}}};
        std::vector<std::string> warnings;
        ReadOptions options;
        options.warn = [&](std::string_view w) { warnings.emplace_back(w); };
        auto cloud = ReadText(dir / "l.ply", MakePly(encoding, {vertex}), options);
        ASSERT_TRUE(cloud) << cloud.error();
        ASSERT_EQ(cloud->Size(), 3u);
        EXPECT_EQ(cloud->Local(2), Eigen::Vector3f(7, 8, 9));
        EXPECT_EQ(cloud->FindAttribute("weight")->As<double>(), (std::vector<double>{0.5, 0.25, 1}));
        ASSERT_EQ(warnings.size(), 1u);
        EXPECT_EQ(warnings[0], (dir / "l.ply").string() + ": vertex list property 'neighbours' skipped");
    }
}

TEST(PlyReader, AcceptsCrlfHeadersAndEmptyClouds) {
    const auto dir = test::TestDir();
    auto cloud = ReadText(dir / "e.ply",
                          "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 0\r\nproperty float x\r\n"
                          "property float y\r\nproperty float z\r\nend_header\r\n");
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), 0u);
}

TEST(PlyReader, AcceptsAMagicLineWithTrailingBlanks) {
    const auto dir = test::TestDir();
    for (const char* magic : {"ply \n", "ply\t \r\n"}) {
        auto cloud = ReadText(dir / "t.ply", std::string(magic) + "format ascii 1.0\nelement vertex 2\nproperty float x\n"
                                                                  "property float y\nproperty float z\nend_header\n1 2 3\n4 5 6\n");
        ASSERT_TRUE(cloud) << cloud.error();
        ASSERT_EQ(cloud->Size(), 2u);
        EXPECT_EQ(cloud->World(1), Eigen::Vector3d(4, 5, 6));
    }
}

TEST(PlyReader, ReadsAsciiWithCrlfCommentsSignsAndNoFinalNewline) {
    const auto dir = test::TestDir();
    auto cloud = ReadText(dir / "w.ply",
                          "ply\r\nformat ascii 1.0\r\ncomment a\r\nobj_info scanner\r\nelement empty 3\r\n"
                          "element vertex 3\r\nproperty float x\r\ncomment between properties\r\nproperty float y\r\n"
                          "property float z\r\nproperty float normal_x\r\nproperty float normal_y\r\n"
                          "property float normal_z\r\nend_header\r\n"
                          "  1\t2 3 0 0 1 \r\n\r\n   \r\n+4 -5e0 6.5 1 0 0\r\n7 8 9 0 1 0");
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 3u);
    EXPECT_EQ(cloud->Local(1), Eigen::Vector3f(4, -5, 6.5f));
    EXPECT_EQ(cloud->Local(2), Eigen::Vector3f(7, 8, 9));
    ASSERT_TRUE(cloud->HasNormals());
    EXPECT_EQ(cloud->nz[0], 1.f);
    EXPECT_EQ(cloud->nx[1], 1.f);
    EXPECT_EQ(cloud->ny[2], 1.f);
}

TEST(PlyReader, ReportsProgressUpToOne) {
    const auto dir = test::TestDir();
    std::vector<std::vector<double>> rows(100000, {1, 2, 3});
    std::vector<double> fractions;
    ReadOptions options;
    options.progress = [&](std::string_view stage, double f) {
        EXPECT_EQ(stage, "reading p.ply");
        fractions.push_back(f);
    };
    auto cloud = ReadText(dir / "p.ply", MakePly(Encoding::Little, {XyzVertices(rows)}), options);
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_GE(fractions.size(), 3u);
    EXPECT_EQ(fractions.front(), 0.0);
    EXPECT_EQ(fractions.back(), 1.0);
    EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
}

}  // namespace
}  // namespace lucent::io
