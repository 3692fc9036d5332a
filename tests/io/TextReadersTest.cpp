#include "lucent/io/TextReaders.h"

#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "TestFiles.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

std::span<const std::uint8_t> Bytes(std::string_view s) { return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}; }

using test::Warnings;

ReadOptions Strict() {
    ReadOptions o;
    o.strict = true;
    return o;
}

TEST(PtsReader, ReadsPositionsIntensityAndColour) {
    auto cloud = DecodePts(Bytes("2\n636110.300003 849345.050003 512.139999 -1613 52 70 64\n1 2 3 -5 0 0 255\n"), "s.pts", {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 2u);
    EXPECT_NEAR(cloud->World(0).x(), 636110.300003, 1e-4);
    EXPECT_NEAR(cloud->World(0).y(), 849345.050003, 1e-4);
    EXPECT_EQ(cloud->FindAttribute("intensity")->Get(0), -1613);
    EXPECT_EQ(cloud->rgba[0], PackRgb(52, 70, 64));
    EXPECT_EQ(cloud->rgba[1], PackRgb(0, 0, 255));
}

TEST(PtsReader, WarnsWhenTheCountDisagreesAndKeepsEveryLine) {
    Warnings w;
    auto cloud = DecodePts(Bytes("3\n1 2 3\n4 5 6\n"), "s.pts", w.Options());
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), 2u);
    ASSERT_EQ(w.seen.size(), 1u);
    EXPECT_EQ(w.seen[0], "s.pts: a count line says 3 points, the block holds 2; using 2");
}

TEST(PtsReader, ReadsSeveralBlocksWithDifferentColumns) {
    // The second block brings colour the first lacks: the first gets mid grey.
    auto cloud = DecodePts(Bytes("1\n1 2 3\n1\n4 5 6 7 10 20 30\n"), "s.pts", {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 2u);
    ASSERT_TRUE(cloud->Validate());
    EXPECT_EQ(cloud->rgba[0], PackRgb(128, 128, 128));
    EXPECT_EQ(cloud->rgba[1], PackRgb(10, 20, 30));
    EXPECT_EQ(cloud->FindAttribute("intensity")->Get(1), 7);
}

TEST(PtsReader, RejectsLinesWithAnOddFieldCountWhenStrict) {
    auto cloud = DecodePts(Bytes("2\n1 2 3\n1 2 3 4 5\n"), "scan.pts", Strict());
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "scan.pts:3: expected 3, 4, 6 or 7 fields, got 5");
}

TEST(PtsReader, RejectsNonNumbersWithTheirLineWhenStrict) {
    auto cloud = DecodePts(Bytes("2\n1 2 3\n1 zwei 3\n"), "scan.pts", Strict());
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "scan.pts:3: field 2 'zwei' is not a number");
}

TEST(PtsReader, SkipsAndCountsMalformedLines) {
    Warnings w;
    auto cloud = DecodePts(Bytes("4\n1 2 3\n1 zwei 3\n4 5 6\n7 8 9 1 2\n10 11 12\n"), "scan.pts", w.Options());
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 3u);
    EXPECT_EQ(cloud->World(2), Eigen::Vector3d(10, 11, 12));
    ASSERT_EQ(w.seen.size(), 2u);
    EXPECT_EQ(w.seen[0], "scan.pts: a count line says 4 points, the block holds 3; using 3");
    EXPECT_EQ(w.seen[1], "scan.pts: 2 malformed lines skipped (first: line 3: field 2 'zwei' is not a number); --strict stops at the first");
}

TEST(PtsReader, ClampsNegativeColourAndSaysSo) {
    Warnings w;
    auto cloud = DecodePts(Bytes("1\n1 2 3 0 200 -4 12\n"), "s.pts", w.Options());
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->rgba[0], PackRgb(200, 0, 12));
    ASSERT_EQ(w.seen.size(), 1u);
    EXPECT_EQ(w.seen[0], "s.pts: colour values outside 0-255 clamped");
}

TEST(PtsReader, ScalesSixteenBitColourAsLasDoes) {
    // The third line shows the colour is 16-bit: every colour becomes value / 256, the
    // lines before it too, and only values beyond 65535 are clamped.
    Warnings w;
    auto cloud = DecodePts(Bytes("1 2 3 0 255 128 0\n1 2 3 0 65535 512 300\n1 2 3 0 70000 256 255\n"), "s.pts", w.Options());
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 3u);
    EXPECT_EQ(cloud->rgba[0], PackRgb(0, 0, 0));
    EXPECT_EQ(cloud->rgba[1], PackRgb(255, 2, 1));
    EXPECT_EQ(cloud->rgba[2], PackRgb(255, 1, 0));
    ASSERT_EQ(w.seen.size(), 2u);
    EXPECT_EQ(w.seen[0], "s.pts: colour values above 255: read as 16-bit colour (value / 256, as for LAS)");
    EXPECT_EQ(w.seen[1], "s.pts: colour values outside 0-65535 clamped");
}

// A PTX scan of 2 x 2 with one missing return, rotated 90 degrees about z and moved.
constexpr const char* kPtx =
    "2\n2\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
    "0 1 0 0\n-1 0 0 0\n0 0 1 0\n100 200 10 1\n"
    "1 0 0 0.5 10 20 30\n0 0 0 0.5 0 0 0\n0 2 0 0.25 1 2 3\n0 0 3 1 4 5 6\n";

TEST(PtxReader, AppliesTheScanTransformAndDropsMissingReturns) {
    Warnings w;
    auto cloud = DecodePtx(Bytes(kPtx), "s.ptx", w.Options());
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 3u);
    // Row vector times matrix: (1,0,0) -> first row (0,1,0) + (100,200,10).
    EXPECT_NEAR(cloud->World(0).x(), 100, 1e-6);
    EXPECT_NEAR(cloud->World(0).y(), 201, 1e-6);
    EXPECT_NEAR(cloud->World(1).x(), 98, 1e-6);  // (0,2,0) -> 2 * (-1,0,0)
    EXPECT_NEAR(cloud->World(2).z(), 13, 1e-6);
    EXPECT_EQ(cloud->rgba[1], PackRgb(1, 2, 3));
    EXPECT_FLOAT_EQ(float(cloud->FindAttribute("intensity")->Get(1)), 0.25f);
    ASSERT_EQ(w.seen.size(), 1u);
    EXPECT_EQ(w.seen[0], "s.ptx: 1 points without a return (0 0 0) dropped");
}

TEST(PtxReader, ReadsConsecutiveScans) {
    const std::string two = std::string(kPtx) + kPtx;
    auto cloud = DecodePtx(Bytes(two), "s.ptx", {});
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), 6u);
    EXPECT_NEAR(cloud->World(5).z(), 13, 1e-6);
}

TEST(PtxReader, RejectsScansWithoutCounts) {
    auto cloud = DecodePtx(Bytes("1 2 3 4\n"), "s.ptx", {});
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "s.ptx:1: scan 1 must start with its column and row counts");
}

TEST(PtxReader, RejectsShortHeaderLines) {
    auto cloud = DecodePtx(Bytes("2\n2\n0 0 0\n1 0\n"), "s.ptx", {});
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "s.ptx:4: scan 1 header line 4 needs 3 numbers, got 2");
}

TEST(PtxReader, WarnsWhenAScanHoldsFewerPointsThanItsGrid) {
    Warnings w;
    const std::string text = std::string(kPtx).substr(0, std::string(kPtx).rfind("0 0 3"));
    auto cloud = DecodePtx(Bytes(text), "s.ptx", w.Options());
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), 2u);
    ASSERT_FALSE(w.seen.empty());
    EXPECT_EQ(w.seen[0], "s.ptx: scan 1 promises 2 x 2 = 4 points, holds 3; using 3");
}

TEST(XyzReader, GuessesColumnsFromTheFieldCount) {
    auto rgb = DecodeXyz(Bytes("1.5,2,3,255,0,10\n4,5,6,1,2,3\n"), "a.csv", {});
    ASSERT_TRUE(rgb) << rgb.error();
    EXPECT_EQ(rgb->rgba[0], PackRgb(255, 0, 10));
    EXPECT_FALSE(rgb->HasNormals());

    auto normals = DecodeXyz(Bytes("1 2 3 0 0.6 0.8\n"), "a.xyz", {});
    ASSERT_TRUE(normals) << normals.error();
    EXPECT_TRUE(normals->HasNormals());
    EXPECT_FLOAT_EQ(normals->nz[0], 0.8f);

    auto extra = DecodeXyz(Bytes("1\t2\t3\t10\t20\t30\t0\t0\t1\t42\n"), "a.txt", {});
    ASSERT_TRUE(extra) << extra.error();
    EXPECT_TRUE(extra->HasColour() && extra->HasNormals());
    ASSERT_NE(extra->FindAttribute("field_10"), nullptr);
    EXPECT_EQ(extra->FindAttribute("field_10")->Get(0), 42);
}

TEST(XyzReader, ReadsColumnNamesFromAHeaderLine) {
    auto cloud = DecodeXyz(Bytes("//Y;X;Z;Intensity\n2;1;3;0.5\n"), "a.csv", {});  // CloudCompare's style
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->World(0).x(), 1);
    auto named = DecodeXyz(Bytes("Y,X,Z,Intensity,Reflectance\n2,1,3,0.5,7\n"), "a.csv", {});
    ASSERT_TRUE(named) << named.error();
    EXPECT_EQ(named->World(0).x(), 1);
    EXPECT_EQ(named->World(0).y(), 2);
    EXPECT_FLOAT_EQ(float(named->FindAttribute("intensity")->Get(0)), 0.5f);
    EXPECT_EQ(named->FindAttribute("reflectance")->Get(0), 7);
}

TEST(XyzReader, TakesColumnsFromTheCaller) {
    auto columns = TextColumns::Parse("i,-,z,y,x");
    ASSERT_TRUE(columns) << columns.error();
    auto cloud = DecodeXyz(Bytes("9 999 3 2 1\n"), "a.txt", {}, &*columns);
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->World(0), Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(cloud->FindAttribute("intensity")->Get(0), 9);
}

TEST(XyzReader, RejectsColumnsWithoutPositions) {
    auto columns = TextColumns::Parse("x,y,i");
    ASSERT_TRUE(columns);
    auto cloud = DecodeXyz(Bytes("1 2 3\n"), "a.txt", {}, &*columns);
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "a.txt: the columns must name x, y and z");
}

TEST(XyzReader, RejectsPartialColour) {
    auto columns = TextColumns::Parse("x,y,z,r,g");
    ASSERT_TRUE(columns);
    auto cloud = DecodeXyz(Bytes("1 2 3 4 5\n"), "a.txt", {}, &*columns);
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "a.txt: the columns name only part of r, g, b");
}

TEST(XyzReader, RejectsLinesWithTheWrongFieldCountWhenStrict) {
    auto cloud = DecodeXyz(Bytes("1 2 3\n\n4 5 6 7\n"), "a.xyz", Strict());
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "a.xyz:3: expected 3 fields, got 4");
}

TEST(XyzReader, SkipsOneMalformedLineAmongGoodOnesWithAWarning) {
    Warnings w;
    auto cloud = DecodeXyz(Bytes("1,2,3\n4,5,6\n7,8\n10,11,12\n"), "a.csv", w.Options());
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 3u);
    EXPECT_EQ(cloud->World(2), Eigen::Vector3d(10, 11, 12));
    ASSERT_EQ(w.seen.size(), 1u);
    EXPECT_EQ(w.seen[0], "a.csv: 1 malformed line skipped (first: line 3: expected 3 fields, got 2); --strict stops at the first");
}

TEST(XyzReader, RefusesAFileWhoseLinesAreMostlyMalformed) {
    auto cloud = DecodeXyz(Bytes("1 2 3\n4 5 x\n7 8\n1 2 3 4\n"), "a.xyz", {});
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "a.xyz:2: field 3 'x' is not a number (3 malformed lines, 1 good: not read)");
}

TEST(XyzReader, ReadsQuotedColumnNamesWithSpaces) {
    // PDAL's text writer quotes the names; CloudCompare's M3C2 names hold blanks.
    const char* csv = "\"X\",\"Y\",\"Z\",\"Red\",\"Green\",\"Blue\",\"M3C2 distance\"\n"
                      "1.5,2.5,3.5,10,20,30,-0.25\n4,5,6,1,2,3,0.5\n";
    auto cloud = DecodeXyz(Bytes(csv), "pdal.csv", {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 2u);
    EXPECT_EQ(cloud->World(0), Eigen::Vector3d(1.5, 2.5, 3.5));
    EXPECT_EQ(cloud->rgba[1], PackRgb(1, 2, 3));
    const auto* distance = cloud->FindAttribute("m3c2_distance");
    ASSERT_NE(distance, nullptr);
    EXPECT_FLOAT_EQ(float(distance->Get(0)), -0.25f);
    EXPECT_FLOAT_EQ(float(distance->Get(1)), 0.5f);
}

TEST(XyzReader, CallersQuotedColumnsReplaceTheHeaderLine) {
    auto columns = TextColumns::Parse("\"z\",\"y\",\"x\",\"M3C2 distance\"");
    ASSERT_TRUE(columns) << columns.error();
    ASSERT_EQ(columns->columns.size(), 4u);
    auto cloud = DecodeXyz(Bytes("\"X\",\"Y\",\"Z\",\"M3C2 distance\"\n1,2,3,7\n"), "pdal.csv", {}, &*columns);
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 1u);
    EXPECT_EQ(cloud->World(0), Eigen::Vector3d(3, 2, 1));
    ASSERT_NE(cloud->FindAttribute("m3c2_distance"), nullptr);
    EXPECT_EQ(cloud->FindAttribute("m3c2_distance")->Get(0), 7);
}

TEST(XyzReader, ScalesSixteenBitColourAsLasDoes) {
    auto cloud = DecodeXyz(Bytes("x y z r g b\n1 2 3 65535 32768 0\n"), "a.txt", {});
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->rgba[0], PackRgb(255, 128, 0));
}

TEST(XyzReader, RejectsHeaderLinesWithoutPositions) {
    auto cloud = DecodeXyz(Bytes("a,b,c\n1,2,3\n"), "a.csv", {});
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "a.csv:1: header line does not name x, y and z");
}

struct RealPts {
    const char* file;
    std::size_t points;
    double min[3], max[3];
    bool colour, intensity;
};

class RealPtsFiles : public ::testing::TestWithParam<RealPts> {};

TEST_P(RealPtsFiles, MatchSourceTxt) {
    const RealPts& want = GetParam();
    const fs::path path = fs::path(LUCENT_SHARED_DATA_DIR) / want.file;
    if (!fs::exists(path)) GTEST_SKIP() << path << " absent (shared data not checked out)";
    auto cloud = ReadPts(path, {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_TRUE(cloud->Validate());
    EXPECT_EQ(cloud->Size(), want.points);
    test::ExpectWorldBounds(*cloud, want.min, want.max, test::SixDigitTolerances(want.min, want.max));
    EXPECT_EQ(cloud->HasColour(), want.colour);
    EXPECT_EQ(cloud->FindAttribute("intensity") != nullptr, want.intensity);
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, RealPtsFiles,
    ::testing::Values(
        RealPts{"pdal_autzen/autzen_trim.pts", 110000, {636002, 848935, 406.26}, {637179, 849498, 520.51}, true, true},
        RealPts{"pdal_pts_text/autzen.pts", 10, {636103, 848969, 427.92}, {636126, 849345, 512.14}, true, true},
        RealPts{"pdal_pts_text/bunny_8.pts", 9, {-0.068009, 0.112568, 0.001795}, {0.033213, 0.151244, 0.037195}, false, false},
        RealPts{"pdal_pts_text/site_56_8.pts", 8, {6691.25, 17.3475, -14.7095}, {6728.51, 45.711, 1203.03}, false, true},
        RealPts{"pdal_pts_text/test.pts", 19, {-25.0505, -24.5336, -2.00096}, {3.98097, -2.00612, -0.010086}, true, true}),
    test::NameByFileStem());

}  // namespace
}  // namespace lucent::io
