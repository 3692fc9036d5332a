#include "lucent/io/PcdReader.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "TestFiles.h"
#include <lzf.h>

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> Bytes(std::string_view s) { return {s.begin(), s.end()}; }

template <class T>
void Append(std::vector<std::uint8_t>& b, T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
}

std::string ErrorOf(std::string_view text) {
    auto cloud = DecodePcd(Bytes(text), "t.pcd", {});
    return cloud ? std::string("(no error)") : cloud.error();
}

float PackedFloat(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    const std::uint32_t bits = (std::uint32_t(r) << 16) | (std::uint32_t(g) << 8) | b;
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

// Three points; fields deliberately out of the usual order and of mixed types.
constexpr const char* kHeader =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS intensity z rgb x y Classification\nSIZE 2 8 4 4 4 1\n"
    "TYPE U F F F F U\nCOUNT 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";

std::vector<std::uint8_t> Records() {
    std::vector<std::uint8_t> b;
    const float xs[] = {1.5f, -2.25f, 3.0f}, ys[] = {10.f, 20.f, 30.f};
    const double zs[] = {100.125, 200.5, 300.75};
    for (int i = 0; i < 3; ++i) {
        Append<std::uint16_t>(b, std::uint16_t(1000 * (i + 1)));
        Append<double>(b, zs[i]);
        Append<float>(b, PackedFloat(std::uint8_t(10 * i), 20, 250));
        Append<float>(b, xs[i]);
        Append<float>(b, ys[i]);
        Append<std::uint8_t>(b, std::uint8_t(i + 2));
    }
    return b;
}

void ExpectThreePoints(const Result<PointCloud>& cloud) {
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 3u);
    ASSERT_TRUE(cloud->Validate());
    EXPECT_DOUBLE_EQ(cloud->World(1).x(), -2.25);
    EXPECT_DOUBLE_EQ(cloud->World(2).y(), 30.0);
    EXPECT_NEAR(cloud->World(0).z(), 100.125, 1e-5);
    EXPECT_EQ(cloud->rgba[2], PackRgb(20, 20, 250));
    EXPECT_EQ(cloud->FindAttribute("intensity")->Get(1), 2000);
    EXPECT_EQ(cloud->FindAttribute("intensity")->Type(), ScalarType::UInt16);
    EXPECT_EQ(cloud->FindAttribute("classification")->Get(2), 4);
}

TEST(PcdReader, ReadsBinaryFieldsInAnyOrderAndType) {
    std::vector<std::uint8_t> file = Bytes(std::string(kHeader) + "DATA binary\n");
    const auto records = Records();
    file.insert(file.end(), records.begin(), records.end());
    ExpectThreePoints(DecodePcd(file, "t.pcd", {}));
}

// binary_compressed stores each field's values contiguously (column-major), then LZF.
std::vector<std::uint8_t> Compressed(const std::vector<std::uint8_t>& records, std::size_t n) {
    const std::size_t sizes[] = {2, 8, 4, 4, 4, 1};
    const std::size_t record = 23;
    std::vector<std::uint8_t> columns;
    std::size_t offset = 0;
    for (std::size_t size : sizes) {
        for (std::size_t i = 0; i < n; ++i)
            columns.insert(columns.end(), records.begin() + std::ptrdiff_t(i * record + offset),
                           records.begin() + std::ptrdiff_t(i * record + offset + size));
        offset += size;
    }
    std::vector<std::uint8_t> packed(columns.size() * 2 + 64);
    const unsigned size = lzf_compress(columns.data(), unsigned(columns.size()), packed.data(), unsigned(packed.size()));
    packed.resize(size);
    std::vector<std::uint8_t> block;
    Append<std::uint32_t>(block, size);
    Append<std::uint32_t>(block, std::uint32_t(columns.size()));
    block.insert(block.end(), packed.begin(), packed.end());
    return block;
}

TEST(PcdReader, ReadsBinaryCompressed) {
    std::vector<std::uint8_t> file = Bytes(std::string(kHeader) + "DATA binary_compressed\n");
    const auto block = Compressed(Records(), 3);
    file.insert(file.end(), block.begin(), block.end());
    ExpectThreePoints(DecodePcd(file, "t.pcd", {}));
}

TEST(PcdReader, ReadsAsciiWithPackedFloatAndUintColour) {
    // PCL prints packed float rgb as a (tiny, denormal) float; uint rgb as an integer.
    char line[256];
    std::string text = std::string(kHeader) + "DATA ascii\n";
    const float xs[] = {1.5f, -2.25f, 3.0f};
    for (int i = 0; i < 3; ++i) {
        std::snprintf(line, sizeof line, "%d %.3f %.9g %g %g %d\n", 1000 * (i + 1), 100.125 + 100.375 * i,
                      double(PackedFloat(std::uint8_t(10 * i), 20, 250)), double(xs[i]), 10.0 * (i + 1), i + 2);
        text += line;
    }
    auto cloud = DecodePcd(Bytes(text), "t.pcd", {});
    ExpectThreePoints(cloud);

    const std::string uintRgb =
        "FIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nWIDTH 1\nPOINTS 1\nDATA ascii\n1 2 3 16715776\n";
    auto c2 = DecodePcd(Bytes(uintRgb), "t.pcd", {});
    ASSERT_TRUE(c2) << c2.error();
    EXPECT_EQ(c2->rgba[0], PackRgb(255, 16, 0));
}

TEST(PcdReader, DropsAndCountsNanGapsOfOrganizedClouds) {
    std::vector<std::uint8_t> file =
        Bytes("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 4\nDATA binary\n");
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (float v : {1.f, 2.f, 3.f, nan, nan, nan, 4.f, 5.f, 6.f, 7.f, nan, 9.f}) Append<float>(file, v);
    std::string warning;
    ReadOptions options;
    options.warn = [&](std::string_view w) { warning = std::string(w); };
    auto cloud = DecodePcd(file, "t.pcd", options);
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 2u);
    EXPECT_EQ(cloud->x[1], 4.f);
    EXPECT_EQ(warning, "t.pcd: 2 points with NaN or infinite coordinates dropped");
}

TEST(PcdReader, WarnsWhenAsciiHoldsFewerPointsThanPromised) {
    std::string warning;
    ReadOptions options;
    options.warn = [&](std::string_view w) { warning = std::string(w); };
    auto cloud = DecodePcd(Bytes("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 5\nDATA ascii\n1 2 3\n4 5 6\n"), "t.pcd", options);
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), 2u);
    EXPECT_EQ(warning, "t.pcd: header promises 5 points, file holds 2; using 2");
}

TEST(PcdReader, RejectsMissingDataLine) {
    EXPECT_EQ(ErrorOf("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\n"), "t.pcd: no DATA line in the PCD header");
}

TEST(PcdReader, RejectsUnknownEncodings) {
    EXPECT_EQ(ErrorOf("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA zip\n"), "t.pcd: unknown DATA encoding 'zip'");
}

TEST(PcdReader, RejectsMismatchedFieldLists) {
    EXPECT_EQ(ErrorOf("FIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n"),
              "t.pcd: FIELDS lists 3 fields but SIZE 2, TYPE 3, COUNT 3");
}

TEST(PcdReader, RejectsImpossibleTypeSizes) {
    EXPECT_EQ(ErrorOf("FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nPOINTS 1\nDATA ascii\n"), "t.pcd: field 'z' has TYPE F with SIZE 2");
}

TEST(PcdReader, RejectsCloudsWithoutPositions) {
    EXPECT_EQ(ErrorOf("FIELDS x y\nSIZE 4 4\nTYPE F F\nPOINTS 1\nDATA ascii\n1 2\n"), "t.pcd: PCD has no x, y and z fields");
}

TEST(PcdReader, RejectsBadNumbersWithTheirLine) {
    EXPECT_EQ(ErrorOf("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\nDATA ascii\n1 2 3\n4 five 6\n"),
              "t.pcd:7: 'five' is not a number");
}

TEST(PcdReader, RejectsShortAsciiLines) {
    EXPECT_EQ(ErrorOf("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA ascii\n1 2\n"), "t.pcd:6: expected 3 values, got 2");
}

TEST(PcdReader, RejectsTruncatedBinary) {
    EXPECT_EQ(ErrorOf("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1000000000000\nDATA binary\n123456789012"),
              "t.pcd: header promises 1000000000000 points of 12 bytes, file holds 1");
}

TEST(PcdReader, RejectsCompressedBlocksPastTheEnd) {
    std::vector<std::uint8_t> file = Bytes("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA binary_compressed\n");
    Append<std::uint32_t>(file, 500), Append<std::uint32_t>(file, 12), Append<std::uint32_t>(file, 0);
    auto cloud = DecodePcd(file, "t.pcd", {});
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "t.pcd: compressed block of 500 bytes runs past the end of the file (4 bytes left)");
}

TEST(PcdReader, RejectsUncompressedSizesThatDisagreeWithTheHeader) {
    std::vector<std::uint8_t> file = Bytes("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\nDATA binary_compressed\n");
    Append<std::uint32_t>(file, 4), Append<std::uint32_t>(file, 12), Append<std::uint32_t>(file, 0);
    auto cloud = DecodePcd(file, "t.pcd", {});
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "t.pcd: uncompressed size 12 does not match 2 points of 12 bytes");
}

TEST(PcdReader, RejectsImpossibleCompressionRatios) {
    std::vector<std::uint8_t> file = Bytes("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 100000000\nDATA binary_compressed\n");
    Append<std::uint32_t>(file, 4), Append<std::uint32_t>(file, 1200000000u), Append<std::uint32_t>(file, 0);
    auto cloud = DecodePcd(file, "t.pcd", {});
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "t.pcd: uncompressed size 1200000000 is impossible for 4 bytes of LZF");
}

TEST(PcdReader, RejectsCorruptLzf) {
    std::vector<std::uint8_t> file = Bytes("FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nDATA binary_compressed\n");
    Append<std::uint32_t>(file, 4), Append<std::uint32_t>(file, 12);
    Append<std::uint32_t>(file, 0xFFFFFFFFu);  // a back reference before the start
    auto cloud = DecodePcd(file, "t.pcd", {});
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error().substr(0, 22), "t.pcd: corrupt LZF dat");
}

struct RealPcd {
    const char* file;
    std::size_t points;
    double min[3], max[3];
    bool colour, normals;
    const char* attribute;  // one attribute the file must yield, or ""
};

class RealPcdFiles : public ::testing::TestWithParam<RealPcd> {};

TEST_P(RealPcdFiles, MatchSourceTxt) {
    const RealPcd& want = GetParam();
    const fs::path path = fs::path(LUCENT_SHARED_DATA_DIR) / want.file;
    if (!fs::exists(path)) GTEST_SKIP() << path << " absent (shared data not checked out)";
    auto cloud = ReadPcd(path, {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_TRUE(cloud->Validate());
    EXPECT_EQ(cloud->Size(), want.points);
    test::ExpectWorldBounds(*cloud, want.min, want.max, test::SixDigitTolerances(want.min, want.max));
    EXPECT_EQ(cloud->HasColour(), want.colour);
    EXPECT_EQ(cloud->HasNormals(), want.normals);
    if (*want.attribute) {
        EXPECT_NE(cloud->FindAttribute(want.attribute), nullptr) << want.attribute;
    }
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, RealPcdFiles,
    ::testing::Values(
        RealPcd{"pcl_bunny/bun0.pcd", 397, {-0.093938, 0.03742, -0.055026}, {0.059562, 0.1845, 0.057803}, false, true, "curvature"},
        RealPcd{"pcl_room_scan/room_scan1.pcd", 112586, {-13.7998, -6.49282, -1.3517}, {15.4471, 7.97957, 1.70909}, false, false, ""},
        RealPcd{"pcl_room_scan/room_scan1.binary.pcd", 112586, {-13.7998, -6.49282, -1.3517}, {15.4471, 7.97957, 1.70909}, false, false, ""},
        RealPcd{"pcl_office1_kinect/office1.pcd", 254456, {-2.64548, -2.19643, 1.833}, {1.50436, 1.58125, 5.364}, true, false, ""},
        RealPcd{"pdal_autzen/autzen-utm.pcd", 1065, {493995, 4.87743e6, 123.93}, {494994, 4.87882e6, 178.73}, true, false, "gps_time"}),
    test::NameByFileStem());

TEST(PcdReader, CountsTheNanGapsOfTheOfficeScan) {
    const fs::path path = fs::path(LUCENT_SHARED_DATA_DIR) / "pcl_office1_kinect/office1.pcd";
    if (!fs::exists(path)) GTEST_SKIP() << path << " absent (shared data not checked out)";
    std::string warning;
    ReadOptions options;
    options.warn = [&](std::string_view w) { warning = std::string(w); };
    auto cloud = ReadPcd(path, options);
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_NE(warning.find(": 52744 points with NaN"), std::string::npos) << warning;
}

}  // namespace
}  // namespace lucent::io
