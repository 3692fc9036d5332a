#include "lucent/io/E57Reader.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "TestFiles.h"

#include "E57Builder.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;
using test::Append;
using test::Bytes;
using test::E57Builder;
using test::PackBits;
using test::Raw;

std::string ScanXml(const std::string& name, std::uint64_t offset, std::size_t count, const std::string& prototype,
                    const std::string& extra = "") {
    return "<vectorChild type=\"Structure\"><name type=\"String\"><![CDATA[" + name + "]]></name>" + extra +
           "<points type=\"CompressedVector\" fileOffset=\"" + std::to_string(offset) + "\" recordCount=\"" +
           std::to_string(count) + "\"><prototype type=\"Structure\">" + prototype +
           "</prototype><codecs type=\"Vector\"/></points></vectorChild>";
}

std::string RootXml(const std::string& scans) {
    return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<e57Root type=\"Structure\" "
           "xmlns=\"http://www.astm.org/COMMIT/E57/2010-e57-v1.0\"><formatName type=\"String\"/>"
           "<data3D type=\"Vector\">" + scans + "</data3D></e57Root>";
}

const std::string kFloatXyz =
    "<cartesianX type=\"Float\" precision=\"single\"/><cartesianY type=\"Float\" precision=\"single\"/>"
    "<cartesianZ type=\"Float\"/>";
const std::string kColour =
    "<colorRed type=\"Integer\" minimum=\"0\" maximum=\"255\"/><colorGreen type=\"Integer\" minimum=\"0\" maximum=\"255\"/>"
    "<colorBlue type=\"Integer\" minimum=\"0\" maximum=\"255\"/>";

Bytes ColourScanFile() {
    E57Builder b;
    const auto offset = b.AddSection({{Raw<float>({1.5f, -2.f, 3.f}), Raw<float>({4.f, 5.f, 6.f}), Raw<double>({7.25, 8, 9}),
                                       Raw<float>({0.5f, 0.25f, 1.f}), PackBits({255, 0, 10}, 8), PackBits({0, 255, 20}, 8),
                                       PackBits({0, 0, 30}, 8)}});
    return b.Finish(RootXml(ScanXml("s", offset, 3, kFloatXyz + "<intensity type=\"Float\" precision=\"single\"/>" + kColour)));
}

std::string ErrorOf(const Bytes& file) {
    auto cloud = DecodeE57(file, "t.e57", {});
    return cloud ? std::string("(no error)") : cloud.error();
}

TEST(E57Reader, ComputesCrc32cAsTheStandardDefinesIt) {
    const std::string check = "123456789";  // the catalogue check value of CRC-32C
    EXPECT_EQ(Crc32c({reinterpret_cast<const std::uint8_t*>(check.data()), check.size()}), 0xE3069283u);
}

TEST(E57Reader, ReadsFloatPositionsColourAndIntensity) {
    auto cloud = DecodeE57(ColourScanFile(), "t.e57", {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 3u);
    ASSERT_TRUE(cloud->Validate());
    EXPECT_EQ(cloud->World(0), Eigen::Vector3d(1.5, 4, 7.25));
    EXPECT_EQ(cloud->World(1), Eigen::Vector3d(-2, 5, 8));
    EXPECT_EQ(cloud->rgba[0], PackRgb(255, 0, 0));
    EXPECT_EQ(cloud->rgba[2], PackRgb(10, 20, 30));
    EXPECT_EQ(cloud->FindAttribute("intensity")->Get(1), 0.25);
}

TEST(E57Reader, DecodesScaledIntegersWhoseBitsSpanPackets) {
    // 19-bit values, 1 mm steps from -200 m; the stream is cut mid-value between packets.
    std::vector<std::uint64_t> xs, ys, zs;
    for (std::uint64_t i = 0; i < 100; ++i) xs.push_back(i * 1000 + 7), ys.push_back(400000 - i * 3), zs.push_back(i);
    const Bytes x = PackBits(xs, 19), y = PackBits(ys, 19), z = PackBits(zs, 19);
    auto cut = [](const Bytes& s, std::size_t from, std::size_t to) { return Bytes(s.begin() + std::ptrdiff_t(from), s.begin() + std::ptrdiff_t(std::min(to, s.size()))); };
    E57Builder b;
    const auto offset = b.AddSection({{cut(x, 0, 101), cut(y, 0, 37), cut(z, 0, 0)}, {cut(x, 101, 999), cut(y, 37, 999), cut(z, 0, 999)}});
    const std::string field = "type=\"ScaledInteger\" minimum=\"0\" maximum=\"400000\" scale=\"0.001\" offset=\"-200\"/>";
    auto cloud = DecodeE57(b.Finish(RootXml(ScanXml("s", offset, 100, "<cartesianX " + field + "<cartesianY " + field + "<cartesianZ " + field))), "t.e57", {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 100u);
    for (std::size_t i : {0u, 37u, 99u}) {
        // Within float32 precision of the offsets (about 8 um at 100 m from the origin).
        EXPECT_NEAR(cloud->World(i).x(), double(xs[i]) * 0.001 - 200, 1e-5) << i;
        EXPECT_NEAR(cloud->World(i).y(), double(ys[i]) * 0.001 - 200, 1e-5) << i;
        EXPECT_NEAR(cloud->World(i).z(), double(zs[i]) * 0.001 - 200, 1e-5) << i;
    }
}

TEST(E57Reader, AppliesEachScanPoseInDoublePrecision) {
    E57Builder b;
    const auto first = b.AddSection({{Raw<float>({1.f}), Raw<float>({0.f}), Raw<double>({0})}});
    const auto second = b.AddSection({{Raw<float>({1.f, 0.f}), Raw<float>({0.f, 2.f}), Raw<double>({0, 0})}});
    // Second scan: a quarter turn about z, then moved to UTM coordinates.
    const double h = std::sqrt(0.5);
    const std::string pose = "<pose type=\"Structure\"><rotation type=\"Structure\"><w type=\"Float\">" + std::to_string(h) +
                             "</w><x type=\"Float\"/><y type=\"Float\"/><z type=\"Float\">" + std::to_string(h) +
                             "</z></rotation><translation type=\"Structure\"><x type=\"Float\">512345.678</x>"
                             "<y type=\"Float\">4123456.789</y><z type=\"Float\">100</z></translation></pose>";
    auto cloud = DecodeE57(b.Finish(RootXml(ScanXml("a", first, 1, kFloatXyz) + ScanXml("b", second, 2, kFloatXyz, pose))), "t.e57", {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 3u);
    EXPECT_NEAR(cloud->World(0).x(), 1, 1e-9);
    // (1,0,0) turns to (0,1,0); (0,2,0) to (-2,0,0). Merged into the first scan's origin,
    // 4000 km away, the offsets are float32: a metre-level test only.
    EXPECT_NEAR(cloud->World(1).x(), 512345.678, 0.5);
    EXPECT_NEAR(cloud->World(1).y(), 4123457.789, 0.5);
    EXPECT_NEAR(cloud->World(2).x(), 512343.678, 0.5);
}

TEST(E57Reader, KeepsMillimetresOfAPosedScan) {
    E57Builder b;
    const auto offset = b.AddSection({{Raw<float>({1.f, 0.f}), Raw<float>({0.f, 2.f}), Raw<double>({0, 0})}});
    const std::string pose = "<pose type=\"Structure\"><translation type=\"Structure\"><x type=\"Float\">512345.678</x>"
                             "<y type=\"Float\">4123456.789</y><z type=\"Float\">100</z></translation></pose>";
    auto cloud = DecodeE57(b.Finish(RootXml(ScanXml("b", offset, 2, kFloatXyz, pose))), "t.e57", {});
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_NEAR(cloud->World(0).x(), 512346.678, 1e-6);
    EXPECT_NEAR(cloud->World(1).y(), 4123458.789, 1e-6);
}

TEST(E57Reader, MergesScansWithDifferentFieldsWithGreyAndZeroFill) {
    E57Builder b;
    const auto withIntensity = b.AddSection({{Raw<float>({1.f}), Raw<float>({2.f}), Raw<double>({3}), Raw<float>({0.75f})}});
    const auto withColour = b.AddSection({{Raw<float>({4.f}), Raw<float>({5.f}), Raw<double>({6}), PackBits({200}, 8), PackBits({100}, 8), PackBits({50}, 8)}});
    auto cloud = DecodeE57(b.Finish(RootXml(ScanXml("i", withIntensity, 1, kFloatXyz + "<intensity type=\"Float\" precision=\"single\"/>") +
                                            ScanXml("c", withColour, 1, kFloatXyz + kColour))), "t.e57", {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 2u);
    ASSERT_TRUE(cloud->Validate());
    EXPECT_EQ(cloud->rgba[0], PackRgb(128, 128, 128));
    EXPECT_EQ(cloud->rgba[1], PackRgb(200, 100, 50));
    EXPECT_EQ(cloud->FindAttribute("intensity")->Get(0), 0.75);
    EXPECT_EQ(cloud->FindAttribute("intensity")->Get(1), 0.0);
}

TEST(E57Reader, ConvertsSphericalCoordinates) {
    E57Builder b;
    const double pi = std::numbers::pi;
    const auto offset = b.AddSection({{Raw<double>({10, 2}), Raw<double>({pi / 2, 0}), Raw<double>({0, pi / 2})}});
    auto cloud = DecodeE57(b.Finish(RootXml(ScanXml("s", offset, 2, "<sphericalRange type=\"Float\"/><sphericalAzimuth type=\"Float\"/>"
                                                                     "<sphericalElevation type=\"Float\"/>"))), "t.e57", {});
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_NEAR(cloud->World(0).y(), 10, 1e-5);
    EXPECT_NEAR(cloud->World(0).x(), 0, 1e-5);
    EXPECT_NEAR(cloud->World(1).z(), 2, 1e-5);
}

TEST(E57Reader, DropsAndCountsInvalidPoints) {
    E57Builder b;
    const auto offset = b.AddSection({{Raw<float>({1.f, 2.f, 3.f}), Raw<float>({0.f, 0.f, 0.f}), Raw<double>({0, 0, 0}), PackBits({0, 2, 1}, 2)}});
    std::string warning;
    ReadOptions options;
    options.warn = [&](std::string_view w) { warning = std::string(w); };
    auto cloud = DecodeE57(b.Finish(RootXml(ScanXml("s", offset, 3, kFloatXyz + "<cartesianInvalidState type=\"Integer\" minimum=\"0\" maximum=\"2\"/>"))),
                           "t.e57", options);
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 2u);
    EXPECT_EQ(cloud->World(1).x(), 3);
    EXPECT_EQ(warning, "t.e57: 1 points with an invalid state dropped");
}

TEST(E57Reader, RejectsFilesWithoutSignature) {
    Bytes file = ColourScanFile();
    file[0] = 'X';
    EXPECT_EQ(ErrorOf(file), "t.e57: not an E57 file (no ASTM-E57 signature)");
}

TEST(E57Reader, RejectsPagesWithBadCrc) {
    Bytes file = ColourScanFile();
    file[100] ^= 0x01;
    EXPECT_EQ(ErrorOf(file).substr(0, 37), "t.e57: page 0 fails its CRC check (st");
}

TEST(E57Reader, RejectsTruncatedFiles) {
    Bytes file = ColourScanFile();
    file.resize(file.size() - 1);
    EXPECT_EQ(ErrorOf(file), "t.e57: header says the file has " + std::to_string(file.size() + 1) + " bytes, it has " +
                                 std::to_string(file.size()));
}

TEST(E57Reader, RejectsBrokenXml) {
    E57Builder b;
    EXPECT_EQ(ErrorOf(b.Finish("<e57Root><data3D>")).substr(0, 20), "t.e57: XML section: ");
}

TEST(E57Reader, RejectsScansWithoutPoints) {
    E57Builder b;
    EXPECT_EQ(ErrorOf(b.Finish(RootXml("<vectorChild type=\"Structure\"/>"))), "t.e57: scan 1: no points CompressedVector");
}

TEST(E57Reader, RejectsRecordCountsTheSectionCannotHold) {
    E57Builder b;
    const auto offset = b.AddSection({{Raw<float>({1.f}), Raw<float>({2.f}), Raw<double>({3})}});
    const std::string error = ErrorOf(b.Finish(RootXml(ScanXml("s", offset, 1000000000000, kFloatXyz))));
    EXPECT_EQ(error.substr(0, 51), "t.e57: scan 1 (s): recordCount 1000000000000 cannot");
}

TEST(E57Reader, RejectsPacketsWithTheWrongStreamCount) {
    E57Builder b;
    const auto offset = b.AddSection({{Raw<float>({1.f}), Raw<float>({2.f})}});
    EXPECT_EQ(ErrorOf(b.Finish(RootXml(ScanXml("s", offset, 1, kFloatXyz)))), "t.e57: scan 1 (s): data packet has 2 bytestreams for 3 fields");
}

TEST(E57Reader, RejectsSectionsThatEndEarly) {
    E57Builder b;
    const auto offset = b.AddSection({{Raw<float>({1.f}), Raw<float>({2.f}), Raw<double>({3})}});
    EXPECT_EQ(ErrorOf(b.Finish(RootXml(ScanXml("s", offset, 2, kFloatXyz)))),
              "t.e57: scan 1 (s): section ends before all 2 records were decoded");
}

TEST(E57Reader, RejectsUnsupportedFieldTypes) {
    E57Builder b;
    const auto offset = b.AddSection({{Raw<float>({1.f})}});
    EXPECT_EQ(ErrorOf(b.Finish(RootXml(ScanXml("s", offset, 1, "<cartesianX type=\"String\"/>")))),
              "t.e57: scan 1 (s): field cartesianX: unsupported type 'String'");
}

TEST(E57Reader, KeepsErrorMessagesOnOneLine) {
    // Found by fuzz_e57: a scan name from the XML with a newline in it.
    E57Builder b;
    const auto offset = b.AddSection({{Raw<float>({1.f})}});
    EXPECT_EQ(ErrorOf(b.Finish(RootXml(ScanXml("a\nb", offset, 1, "<cartesianX type=\"Str\ting\"/>")))),
              "t.e57: scan 1 (a?b): field cartesianX: unsupported type 'Str ing'");  // pugixml turns the tab into a space
}

TEST(E57Reader, RejectsScansWithoutCoordinates) {
    E57Builder b;
    const auto offset = b.AddSection({{Raw<float>({1.f})}});
    EXPECT_EQ(ErrorOf(b.Finish(RootXml(ScanXml("s", offset, 1, "<intensity type=\"Float\" precision=\"single\"/>")))),
              "t.e57: scan 1 (s): neither cartesianX/Y/Z nor sphericalRange/Azimuth/Elevation");
}

TEST(E57Reader, RejectsSectionOffsetsOutsideTheFile) {
    E57Builder b;
    EXPECT_EQ(ErrorOf(b.Finish(RootXml(ScanXml("s", 1u << 30, 1, kFloatXyz)))),
              "t.e57: scan 1 (s): points section offset 1073741824 is outside the file");
}

struct RealE57 {
    const char* file;
    std::size_t points;
    double min[3], max[3];  // cartesianBounds from the XML (world bounds when unposed)
};

class RealE57Files : public ::testing::TestWithParam<RealE57> {};

TEST_P(RealE57Files, MatchSourceTxt) {
    const RealE57& want = GetParam();
    const fs::path path = fs::path(LUCENT_SHARED_DATA_DIR) / "pdal_e57_tiny" / want.file;
    if (!fs::exists(path)) GTEST_SKIP() << path << " absent (shared data not checked out)";
    auto cloud = ReadE57(path, {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_TRUE(cloud->Validate());
    EXPECT_EQ(cloud->Size(), want.points);
    EXPECT_TRUE(cloud->HasColour());
    test::ExpectWorldBounds(*cloud, want.min, want.max, {1e-5, 1e-5, 1e-5});
}

INSTANTIATE_TEST_SUITE_P(
    SharedData, RealE57Files,
    ::testing::Values(
        RealE57{"A4.e57", 4, {-44.9522018, -1.34930003, -0.607699990}, {-44.3000984, -0.885999978, 0.369399995}},
        RealE57{"A4_moved.e57", 4, {-44.1194382, 0.705303073, -0.607699990}, {-43.4673347, 1.16860318, 0.369399995}},
        RealE57{"B2.e57", 2, {-42.6422997, 1.87259996, 0.510100007}, {-42.6394997, 2.05780005, 0.666700006}},
        RealE57{"A_B.e57", 6, {-44.9522018, -1.34930003, -0.607699990}, {-42.6394997, 2.05780005, 0.666700006}},
        RealE57{"A_merged_B.e57", 6, {-44.9522018, -1.34930003, -0.607699990}, {-42.6394997, 2.05780005, 0.666700006}},
        RealE57{"A_moved_B.e57", 6, {-44.1194382, 0.705302835, -0.607699990}, {-42.6394997, 2.05780005, 0.666700006}},
        RealE57{"A_B_different_dims.e57", 2, {83.1978455, 537.270325, 4.59027576}, {84.1740265, 538.468445, 4.62872601}}),
    test::NameByFileStem());

TEST(E57Reader, FillsTheMissingFieldsOfDifferentDimsScans) {
    const fs::path path = fs::path(LUCENT_SHARED_DATA_DIR) / "pdal_e57_tiny/A_B_different_dims.e57";
    if (!fs::exists(path)) GTEST_SKIP() << path << " absent (shared data not checked out)";
    auto cloud = ReadE57(path, {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 2u);
    EXPECT_EQ(cloud->rgba[0], PackRgb(128, 128, 128));  // the no-colour scan
    EXPECT_NEAR(cloud->FindAttribute("intensity")->Get(0), 0.759648263, 1e-6);
    EXPECT_EQ(cloud->FindAttribute("intensity")->Get(1), 0.0);  // the with-colour scan
}

}  // namespace
}  // namespace lucent::io
