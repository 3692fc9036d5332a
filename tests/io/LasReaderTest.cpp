#include "lucent/io/LasReader.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "TestFiles.h"

#include "lucent/io/LasFormat.h"
#include "lucent/io/LasWriter.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

template <class T>
void Put(std::vector<std::uint8_t>& b, std::size_t at, T v) {
    std::memcpy(b.data() + at, &v, sizeof(T));
}

struct TestPoint {
    double x, y, z;
    std::uint16_t intensity;
    std::uint8_t returnNumber, numberOfReturns, classification;
    double gpsTime;
    std::uint16_t r, g, b, nir;
};

// Builds a LAS file byte by byte, independent of LasWriter, so that reader and writer
// cannot share a mistake. Scale 1 mm, offset near UTM coordinates.
std::vector<std::uint8_t> MakeLas(int minor, int format, const std::vector<TestPoint>& points,
                                  std::size_t extraBytes = 0) {
    const LasLayout layout = LasLayout::For(format);
    const std::size_t headerSize = minor >= 4 ? 375 : (minor == 3 ? 235 : 227);
    const std::size_t record = layout.size + extraBytes;
    std::vector<std::uint8_t> b(headerSize + record * points.size(), 0);
    std::memcpy(b.data(), "LASF", 4);
    b[24] = 1, b[25] = std::uint8_t(minor);
    Put<std::uint16_t>(b, 94, std::uint16_t(headerSize));
    Put<std::uint32_t>(b, 96, std::uint32_t(headerSize));
    b[104] = std::uint8_t(format);
    Put<std::uint16_t>(b, 105, std::uint16_t(record));
    if (minor < 4) Put<std::uint32_t>(b, 107, std::uint32_t(points.size()));
    else Put<std::uint64_t>(b, 247, points.size());
    const double offset[3] = {500000.0, 4100000.0, 0.0};
    double lo[3] = {1e30, 1e30, 1e30}, hi[3] = {-1e30, -1e30, -1e30};
    for (int a = 0; a < 3; ++a) Put<double>(b, 131 + 8 * std::size_t(a), 0.001), Put<double>(b, 155 + 8 * std::size_t(a), offset[a]);
    for (std::size_t i = 0; i < points.size(); ++i) {
        const TestPoint& p = points[i];
        const std::size_t r = headerSize + i * record;
        const double xyz[3] = {p.x, p.y, p.z};
        for (int a = 0; a < 3; ++a) {
            Put<std::int32_t>(b, r + 4 * std::size_t(a), std::int32_t(std::llround((xyz[a] - offset[a]) / 0.001)));
            lo[a] = std::min(lo[a], xyz[a]), hi[a] = std::max(hi[a], xyz[a]);
        }
        Put<std::uint16_t>(b, r + 12, p.intensity);
        if (layout.extended) {
            b[r + 14] = std::uint8_t(p.returnNumber | (p.numberOfReturns << 4));
            b[r + 16] = p.classification;
        } else {
            b[r + 14] = std::uint8_t(p.returnNumber | (p.numberOfReturns << 3));
            b[r + 15] = std::uint8_t(p.classification | 0x80);  // withheld flag must not leak
        }
        if (layout.gpsTime >= 0) Put<double>(b, r + std::size_t(layout.gpsTime), p.gpsTime);
        if (layout.rgb >= 0) {
            Put<std::uint16_t>(b, r + std::size_t(layout.rgb), p.r);
            Put<std::uint16_t>(b, r + std::size_t(layout.rgb) + 2, p.g);
            Put<std::uint16_t>(b, r + std::size_t(layout.rgb) + 4, p.b);
        }
        if (layout.nir >= 0) Put<std::uint16_t>(b, r + std::size_t(layout.nir), p.nir);
        for (std::size_t e = 0; e < extraBytes; ++e) b[r + layout.size + e] = 0xEE;
    }
    for (int a = 0; a < 3; ++a) Put<double>(b, 179 + 16 * std::size_t(a), hi[a]), Put<double>(b, 187 + 16 * std::size_t(a), lo[a]);
    return b;
}

std::vector<TestPoint> UtmPoints() {
    return {{512345.678, 4123456.789, 123.456, 100, 1, 2, 2, 1000.5, 65535, 32768, 0, 1234},
            {512346.001, 4123457.002, 124.003, 200, 2, 2, 6, 1001.25, 256, 512, 1024, 4321},
            {512399.999, 4123400.001, 99.999, 300, 1, 1, 9, 1002.0, 0, 65280, 255, 7}};
}

Result<PointCloud> Decode(const std::vector<std::uint8_t>& bytes, const ReadOptions& options = {}) {
    return DecodeLas(bytes, "test.las", options);
}

std::string ErrorOf(const std::vector<std::uint8_t>& bytes) {
    auto cloud = Decode(bytes);
    return cloud ? std::string("(no error)") : cloud.error();
}

TEST(LasReader, ReadsEveryPointFormatOfEveryVersion) {
    const std::vector<TestPoint> points = UtmPoints();
    // Formats each version introduced: 1.0/1.1: 0-1, 1.2: 0-3, 1.3: 0-5, 1.4: 0-10.
    const int lastFormat[] = {1, 1, 3, 5, 10};
    for (int minor = 0; minor <= 4; ++minor)
        for (int format = 0; format <= lastFormat[minor]; ++format) {
            SCOPED_TRACE("LAS 1." + std::to_string(minor) + " format " + std::to_string(format));
            const LasLayout layout = LasLayout::For(format);
            auto cloud = Decode(MakeLas(minor, format, points));
            ASSERT_TRUE(cloud) << cloud.error();
            ASSERT_EQ(cloud->Size(), 3u);
            ASSERT_TRUE(cloud->Validate());
            for (std::size_t i = 0; i < 3; ++i) {
                const Eigen::Vector3d w = cloud->World(i);
                EXPECT_NEAR(w.x(), points[i].x, 1e-4);
                EXPECT_NEAR(w.y(), points[i].y, 1e-4);
                EXPECT_NEAR(w.z(), points[i].z, 1e-4);
                EXPECT_EQ(cloud->FindAttribute("intensity")->Get(i), points[i].intensity);
                EXPECT_EQ(cloud->FindAttribute("classification")->Get(i), points[i].classification);
                EXPECT_EQ(cloud->FindAttribute("return_number")->Get(i), points[i].returnNumber);
                EXPECT_EQ(cloud->FindAttribute("number_of_returns")->Get(i), points[i].numberOfReturns);
            }
            EXPECT_EQ(cloud->FindAttribute("gps_time") != nullptr, layout.gpsTime >= 0);
            if (layout.gpsTime >= 0) {
                EXPECT_EQ(cloud->FindAttribute("gps_time")->Get(1), 1001.25);
            }
            EXPECT_EQ(cloud->HasColour(), layout.rgb >= 0);
            if (layout.rgb >= 0) {
                EXPECT_EQ(cloud->rgba[0], PackRgb(255, 128, 0));
                EXPECT_EQ(cloud->rgba[1], PackRgb(1, 2, 4));
                EXPECT_EQ(cloud->rgba[2], PackRgb(0, 255, 0));
            }
            EXPECT_EQ(cloud->FindAttribute("nir") != nullptr, layout.nir >= 0);
            if (layout.nir >= 0) {
                EXPECT_EQ(cloud->FindAttribute("nir")->Get(1), 4321);
            }
        }
}

TEST(LasReader, KeepsMillimetresOnUtmCoordinates) {
    auto cloud = Decode(MakeLas(2, 0, UtmPoints()));
    ASSERT_TRUE(cloud) << cloud.error();
    // Float32 alone would round 4123456.789 to 4123456.75; the origin keeps the rest.
    EXPECT_NEAR(cloud->World(0).y(), 4123456.789, 1e-5);
    EXPECT_NEAR(cloud->World(1).x(), 512346.001, 1e-5);
    EXPECT_GT(cloud->origin.y(), 4.1e6);
}

TEST(LasReader, ReadsEightBitValuesStoredInSixteenBitFields) {
    std::vector<TestPoint> points = UtmPoints();
    for (auto& p : points) p.r = 200, p.g = 100, p.b = 50;
    std::string warning;
    ReadOptions options;
    options.warn = [&](std::string_view w) { warning = std::string(w); };
    auto cloud = Decode(MakeLas(2, 2, points), options);
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->rgba[0], PackRgb(200, 100, 50));
    EXPECT_EQ(warning, "test.las: colour values are all below 256; read as 8-bit");
}

TEST(LasReader, SwitchesToSixteenBitColourInALaterBlock) {
    // More points than one 8 MiB read block holds; only the last has a 16-bit value, so
    // the blocks before it are re-read with the 16-bit shift.
    std::vector<TestPoint> points(400000, UtmPoints()[1]);
    for (auto& p : points) p.r = 200, p.g = 100, p.b = 50;
    points.back().r = 65535;
    const std::vector<std::uint8_t> bytes = MakeLas(2, 2, points);
    const fs::path path = fs::path(::testing::TempDir()) / "late_sixteen_bit.las";
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    auto cloud = ReadLas(path, {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 400000u);
    EXPECT_EQ(cloud->rgba[0], PackRgb(0, 0, 0));  // 200 >> 8
    EXPECT_EQ(cloud->rgba.back(), PackRgb(255, 0, 0));
}

TEST(LasReader, SkipsExtraBytes) {
    auto cloud = Decode(MakeLas(4, 7, UtmPoints(), 11));
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_EQ(cloud->Size(), 3u);
    EXPECT_NEAR(cloud->World(2).x(), 512399.999, 1e-4);
    EXPECT_EQ(cloud->FindAttribute("classification")->Get(2), 9);
}

TEST(LasReader, PrefersTheExtendedCountOfLas14) {
    std::vector<std::uint8_t> bytes = MakeLas(4, 6, UtmPoints());
    Put<std::uint32_t>(bytes, 107, 0);  // legacy count left at zero, as pf6 requires
    auto cloud = Decode(bytes);
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), 3u);
}

TEST(LasReader, RejectsFilesWithoutSignature) {
    std::vector<std::uint8_t> bytes = MakeLas(2, 0, UtmPoints());
    bytes[0] = 'X';
    EXPECT_EQ(ErrorOf(bytes), "test.las: not a LAS file (no LASF signature)");
}

TEST(LasReader, RejectsTruncatedHeaders) {
    std::vector<std::uint8_t> bytes = MakeLas(2, 0, UtmPoints());
    bytes.resize(100);
    EXPECT_EQ(ErrorOf(bytes), "test.las: file is 100 bytes, too short for a LAS header (227)");
}

TEST(LasReader, RejectsUnknownVersions) {
    std::vector<std::uint8_t> bytes = MakeLas(2, 0, UtmPoints());
    bytes[25] = 7;
    EXPECT_EQ(ErrorOf(bytes), "test.las: unsupported LAS version 1.7");
}

TEST(LasReader, RejectsCompressedPointsWithoutALaszipVlr) {
    std::vector<std::uint8_t> bytes = MakeLas(2, 3, UtmPoints());
    bytes[104] |= 0x80;
    EXPECT_EQ(ErrorOf(bytes), "test.las: point format byte marks the points compressed (LAZ) but there is no LASzip VLR");
}

TEST(LasReader, RejectsUnknownPointFormats) {
    std::vector<std::uint8_t> bytes = MakeLas(4, 6, UtmPoints());
    bytes[104] = 11;
    EXPECT_EQ(ErrorOf(bytes), "test.las: unsupported point format 11");
}

TEST(LasReader, RejectsRecordsShorterThanTheFormat) {
    std::vector<std::uint8_t> bytes = MakeLas(2, 3, UtmPoints());
    Put<std::uint16_t>(bytes, 105, 30);
    EXPECT_EQ(ErrorOf(bytes), "test.las: point format 3 needs records of 34 bytes, header says 30");
}

TEST(LasReader, RejectsZeroScale) {
    std::vector<std::uint8_t> bytes = MakeLas(2, 0, UtmPoints());
    Put<double>(bytes, 139, 0.0);
    EXPECT_EQ(ErrorOf(bytes), "test.las: y scale is 0.000000");
}

TEST(LasReader, RejectsNonFiniteOffsets) {
    std::vector<std::uint8_t> bytes = MakeLas(2, 0, UtmPoints());
    Put<double>(bytes, 171, std::nan(""));
    EXPECT_EQ(ErrorOf(bytes), "test.las: z offset is not finite");
}

TEST(LasReader, RejectsHeaderSizesOutsideTheFile) {
    std::vector<std::uint8_t> bytes = MakeLas(2, 0, UtmPoints());
    Put<std::uint16_t>(bytes, 94, 100);
    EXPECT_EQ(ErrorOf(bytes), "test.las: header size 100 is outside 227.." + std::to_string(bytes.size()));
}

TEST(LasReader, RejectsShortLas14Headers) {
    std::vector<std::uint8_t> bytes = MakeLas(4, 6, UtmPoints());
    Put<std::uint16_t>(bytes, 94, 300);
    EXPECT_EQ(ErrorOf(bytes), "test.las: LAS 1.4 header size 300 is below 375");
}

TEST(LasReader, RejectsPointDataOffsetsPastTheEnd) {
    std::vector<std::uint8_t> bytes = MakeLas(2, 0, UtmPoints());
    Put<std::uint32_t>(bytes, 96, 1u << 30);
    EXPECT_EQ(ErrorOf(bytes), "test.las: point data offset 1073741824 is outside 227.." + std::to_string(bytes.size()));
}

TEST(LasReader, RejectsHeadersPromisingMorePointsThanTheFileHolds) {
    std::vector<std::uint8_t> bytes = MakeLas(4, 6, UtmPoints());
    Put<std::uint64_t>(bytes, 247, std::uint64_t(1) << 60);  // must not allocate by this count
    EXPECT_EQ(ErrorOf(bytes), "test.las: header promises 1152921504606846976 points, file ends after 3");
}

TEST(LasReader, WarnsAboutVlrsRunningIntoThePointData) {
    std::vector<std::uint8_t> bytes = MakeLas(2, 0, UtmPoints());
    Put<std::uint32_t>(bytes, 100, 5);  // five VLRs promised, none there
    std::string warning;
    ReadOptions options;
    options.warn = [&](std::string_view w) { warning = std::string(w); };
    auto cloud = Decode(bytes, options);
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(warning, "test.las: VLR 0 of 5 runs into the point data; rest ignored");
}

TEST(LasReader, ReadsAnUncompressedFileNamedLaz) {
    // The header, not the name, says whether points are compressed.
    const fs::path path = fs::path(::testing::TempDir()) / "scan.laz";
    const std::vector<std::uint8_t> bytes = MakeLas(2, 0, UtmPoints());
    {
        std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    }
    auto cloud = ReadLas(path, {});
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->Size(), Decode(bytes)->Size());
}

TEST(LasReader, NamesMissingFiles) {
    auto cloud = ReadLas("/nonexistent/site.las", {});
    ASSERT_FALSE(cloud);
    EXPECT_EQ(cloud.error(), "/nonexistent/site.las: cannot open (No such file or directory)");
}

TEST(LasWriter, RoundTripsPositionsColourAttributesAndCrs) {
    for (bool wkt : {false, true}) {
        SCOPED_TRACE(wkt ? "wkt" : "geotiff");
        auto read = Decode(MakeLas(2, 3, UtmPoints()));
        ASSERT_TRUE(read) << read.error();
        PointCloud cloud = std::move(*read);
        if (wkt) {
            cloud.crs.wkt = "PROJCS[\"NAD83 / UTM zone 10N\"]";
        } else {
            cloud.crs.geoKeys = {1, 1, 0, 1, 3072, 0, 1, 26910};
            cloud.crs.geoAscii = "NAD83|";
        }
        const fs::path path = fs::path(::testing::TempDir()) / (wkt ? "roundtrip_wkt.las" : "roundtrip.las");
        ASSERT_TRUE(WriteLas(cloud, path, {}));
        auto header = ReadLasHeader(path);
        ASSERT_TRUE(header) << header.error();
        EXPECT_EQ(header->versionMinor, wkt ? 4 : 2);
        EXPECT_EQ(header->pointFormat, wkt ? 7 : 3);
        auto back = ReadLas(path, {});
        ASSERT_TRUE(back) << back.error();
        ASSERT_EQ(back->Size(), 3u);
        for (std::size_t i = 0; i < 3; ++i) {
            EXPECT_NEAR(back->World(i).x(), UtmPoints()[i].x, 1e-4);
            EXPECT_NEAR(back->World(i).y(), UtmPoints()[i].y, 1e-4);
            EXPECT_NEAR(back->World(i).z(), UtmPoints()[i].z, 1e-4);
            EXPECT_EQ(back->rgba[i], cloud.rgba[i]);
            for (const char* name : {"intensity", "classification", "return_number", "number_of_returns", "gps_time"})
                EXPECT_EQ(back->FindAttribute(name)->Get(i), cloud.FindAttribute(name)->Get(i)) << name;
        }
        EXPECT_EQ(back->crs.wkt, cloud.crs.wkt);
        EXPECT_EQ(back->crs.geoKeys, cloud.crs.geoKeys);
        EXPECT_EQ(back->crs.geoAscii, cloud.crs.geoAscii);
        EXPECT_EQ(back->crs.Describe(), wkt ? "NAD83 / UTM zone 10N" : "EPSG:26910");
    }
}

// Near infrared (formats 8 and 10 in) is kept by writing format 8.
TEST(LasWriter, KeepsNearInfraredInFormat8) {
    for (int format : {8, 10}) {
        auto read = Decode(MakeLas(4, format, UtmPoints()));
        ASSERT_TRUE(read) << read.error();
        ASSERT_NE(read->FindAttribute("nir"), nullptr);
        const fs::path path = fs::path(::testing::TempDir()) / "nir.las";
        ASSERT_TRUE(WriteLas(*read, path, {}));
        auto header = ReadLasHeader(path);
        ASSERT_TRUE(header) << header.error();
        EXPECT_EQ(header->versionMinor, 4);
        EXPECT_EQ(header->pointFormat, 8);
        auto back = ReadLas(path, {});
        ASSERT_TRUE(back) << back.error();
        ASSERT_EQ(back->Size(), read->Size());
        for (std::size_t i = 0; i < back->Size(); ++i) {
            EXPECT_EQ(back->FindAttribute("nir")->Get(i), read->FindAttribute("nir")->Get(i));
            EXPECT_EQ(back->rgba[i], read->rgba[i]);
            EXPECT_NEAR(back->World(i).x(), UtmPoints()[i].x, 1e-4);
        }
    }
}

// Real files: counts, bounds and classes as their SOURCE.txt states them.
struct RealLas {
    const char* file;
    std::size_t points;
    int format;
    double min[3], max[3];
    double boundsTolerance;
    std::map<int, std::size_t> classes;
    int maxChannel;  // largest 8-bit colour value after reading; -1 without colour
};

class RealLasFiles : public ::testing::TestWithParam<RealLas> {};

TEST(LasReader, KeepsTheCoordinateSystemOfAutzen) {
    const fs::path path = fs::path(LUCENT_SHARED_DATA_DIR) / "pdal_autzen/autzen_trim.las";
    if (!fs::exists(path)) GTEST_SKIP() << path << " absent (shared data not checked out)";
    auto cloud = ReadLas(path, {});
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_FALSE(cloud->crs.geoKeys.empty());
    EXPECT_FALSE(cloud->crs.wkt.empty());  // autzen_trim has both 34735 and 2112
    // Its projected system is user-defined (key 3072 = 32767), so the WKT names it.
    EXPECT_EQ(cloud->crs.Describe(), "NAD_1983_HARN_Lambert_Conformal_Conic");
}

TEST_P(RealLasFiles, MatchSourceTxt) {
    const RealLas& want = GetParam();
    const fs::path path = fs::path(LUCENT_SHARED_DATA_DIR) / want.file;
    if (!fs::exists(path)) GTEST_SKIP() << path << " absent (shared data not checked out)";
    auto cloud = ReadLas(path, {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_TRUE(cloud->Validate());
    EXPECT_EQ(cloud->Size(), want.points);
    const double t = want.boundsTolerance;
    test::ExpectWorldBounds(*cloud, want.min, want.max, {t, t, t});
    std::map<int, std::size_t> classes;
    const auto& cls = cloud->FindAttribute("classification")->As<std::uint8_t>();
    for (auto c : cls) ++classes[c];
    EXPECT_EQ(classes, want.classes);
    if (want.maxChannel < 0) {
        EXPECT_FALSE(cloud->HasColour());
    } else {
        ASSERT_TRUE(cloud->HasColour());
        int maxChannel = 0;
        for (auto c : cloud->rgba) maxChannel = std::max({maxChannel, int(Red(c)), int(Green(c)), int(Blue(c))});
        EXPECT_EQ(maxChannel, want.maxChannel);
    }
}

// Bounds in SOURCE.txt carry 6 significant digits, hence the tolerances.
INSTANTIATE_TEST_SUITE_P(
    SharedData, RealLasFiles,
    ::testing::Values(
        RealLas{"pdal_autzen/autzen_trim.las", 110000, 3, {636002, 848935, 406.26}, {637179, 849498, 520.51}, 1.0,
                {{1, 83893}, {2, 26107}}, 236},
        RealLas{"pdal_autzen/autzen_trim_7.las", 110000, 7, {636002, 848935, 406.26}, {637179, 849498, 520.51}, 1.0,
                {{1, 83893}, {2, 26107}}, 236},
        RealLas{"pdal_autzen/1.2-with-color.las", 1065, 3, {635620, 848900, 406.59}, {638983, 853535, 586.38}, 1.0,
                {{1, 789}, {2, 276}}, 249},
        RealLas{"pdal_small_las/sample_c.las", 14408, 3, {674522, 1.20674e6, 627.53}, {674605, 1.20681e6, 656.23}, 10.0,
                {{2, 1368}, {3, 93}, {4, 29}, {5, 7}, {6, 12525}, {11, 2}, {14, 45}, {31, 339}}, 54272 >> 8},
        RealLas{"pdal_small_las/test1_4.las", 1000, 6, {1.69404e6, 1.81649e6, 5592.75}, {1.69454e6, 1.8165e6, 5599.07}, 10.0,
                {{2, 1000}}, -1},
        RealLas{"laspy_samples/vegetation_1_3.las", 10683, 1, {-98451.2, -55975.4, -81460.1}, {-98447.4, -55969.4, -81455.2},
                0.1, {{11, 10683}}, -1},
        RealLas{"potree_lion_takanawa/lion_takanawa.las", 341989, 2, {-4.985, 1.039, -3.445}, {-0.789, 6.724, 1.124}, 1e-6,
                {{0, 341989}}, 255}),
    test::NameByFileStem());

}  // namespace
}  // namespace lucent::io
