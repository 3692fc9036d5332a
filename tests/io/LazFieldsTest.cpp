// Reading fewer columns (ReadOptions::fields), as render, view and planes ask: every
// column asked for equals the full read's, byte for byte, and the others are absent;
// for layered LAZ (formats 7, 8) the skipped layers are not decoded at all. Also the LAZ
// colour-depth rule now that chunks convert in any order: a 16-bit colour in a later
// chunk makes the earlier 8-bit ones black, as the LAS reader does, for 1 and 2 threads.
#include <gtest/gtest.h>

#include <omp.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "SurveyRecords.h"
#include "lucent/io/LasFileWriter.h"
#include "lucent/io/LasReader.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kPoints = 2 * 50000 + 12345;  // two full chunks and a short one

fs::path WriteFile(int format, const std::vector<std::uint8_t>& records, bool compress, const std::string& stem) {
    const fs::path path = fs::path(::testing::TempDir()) / (stem + (compress ? ".laz" : ".las"));
    const std::size_t count = records.size() / test::SurveyRecordLength(format, 0);
    LasFileParts parts;
    parts.header = test::SurveyHeader(format, 0, count);
    auto writer = LasFileWriter::Create(path, std::move(parts), compress, {});
    EXPECT_TRUE(writer) << writer.error();
    if (!writer) return path;
    EXPECT_TRUE(writer->Append(records.data(), count));
    EXPECT_TRUE(writer->Finish());
    return path;
}

PointCloud Read(const fs::path& path, const PointFields& fields, int threads) {
    omp_set_num_threads(threads);
    ReadOptions options;
    options.fields = fields;
    auto cloud = ReadLas(path, options);
    omp_set_num_threads(omp_get_num_procs());
    EXPECT_TRUE(cloud) << cloud.error();
    return cloud ? std::move(*cloud) : PointCloud{};
}

struct NamedFields {
    std::string name;
    PointFields fields;
};

std::vector<NamedFields> FieldSets() {
    std::vector<NamedFields> sets;
    sets.push_back({"positions only", PointFields::None()});
    PointFields render = PointFields::None();
    render.colour = render.intensity = render.normals = true;  // render's default colour rules
    sets.push_back({"render", render});
    PointFields byClass = PointFields::None();
    byClass.classification = true;
    sets.push_back({"class", byClass});
    PointFields others = PointFields::None();
    others.returns = others.gpsTime = others.userData = others.pointSource = others.scanAngle = others.nir = true;
    sets.push_back({"the rest", others});
    return sets;
}

// Which attribute columns a field set asks for.
std::vector<std::string> Wanted(const PointFields& f) {
    std::vector<std::string> names;
    if (f.intensity) names.emplace_back("intensity");
    if (f.returns) names.emplace_back("return_number"), names.emplace_back("number_of_returns");
    if (f.classification) names.emplace_back("classification");
    if (f.userData) names.emplace_back("user_data");
    if (f.pointSource) names.emplace_back("point_source_id");
    if (f.scanAngle) names.emplace_back("scan_angle");
    if (f.gpsTime) names.emplace_back("gps_time");
    if (f.nir) names.emplace_back("nir");
    return names;
}

TEST(LazFields, AReducedReadEqualsTheFullReadInTheColumnsItAsksFor) {
    for (int format : {3, 7, 8}) {
        const std::vector<std::uint8_t> records = test::SurveyRecords(format, 0, kPoints, unsigned(format));
        for (bool compress : {true, false}) {
            SCOPED_TRACE(::testing::Message() << "format " << format << (compress ? " LAZ" : " LAS"));
            const fs::path path = WriteFile(format, records, compress, "fields_" + std::to_string(format));
            const PointCloud full = Read(path, {}, 2);
            ASSERT_EQ(full.Size(), kPoints);
            ASSERT_TRUE(full.HasColour());
            for (const NamedFields& set : FieldSets()) {
                SCOPED_TRACE(set.name);
                for (int threads : {1, 2}) {
                    const PointCloud part = Read(path, set.fields, threads);
                    ASSERT_EQ(part.Size(), kPoints);
                    EXPECT_EQ(part.origin, full.origin);
                    EXPECT_EQ(part.x, full.x);
                    EXPECT_EQ(part.y, full.y);
                    EXPECT_EQ(part.z, full.z);
                    if (set.fields.colour) EXPECT_EQ(part.rgba, full.rgba);
                    else EXPECT_TRUE(part.rgba.empty());
                    std::vector<std::string> expected;
                    for (const std::string& name : Wanted(set.fields))
                        if (full.FindAttribute(name)) expected.push_back(name);
                    std::vector<std::string> got;
                    for (const Attribute& a : part.attributes) got.push_back(a.name);
                    EXPECT_EQ(got, expected);
                    for (const std::string& name : expected) {
                        const Attribute* a = part.FindAttribute(name);
                        ASSERT_NE(a, nullptr) << name;
                        EXPECT_TRUE(a->values == full.FindAttribute(name)->values) << name;
                    }
                }
            }
        }
    }
}

TEST(LazFields, ASixteenBitColourInALaterChunkBlackensTheEightBitChunksAsForLas) {
    // Chunk 0 and chunk 2 hold colours below 256 only; one point of chunk 1 is 16-bit.
    // Whatever order the chunks decode in, the LAZ reads as its LAS does.
    const int format = 3;
    std::vector<std::uint8_t> records = test::SurveyRecords(format, 0, kPoints, 11);
    const std::size_t stride = test::SurveyRecordLength(format, 0);
    const int rgb = LasLayout::For(format).rgb;
    for (std::size_t i = 0; i < kPoints; ++i)
        for (int c = 0; c < 3; ++c) records[i * stride + std::size_t(rgb + 2 * c)] = std::uint8_t(i * (c + 1)), records[i * stride + std::size_t(rgb + 2 * c + 1)] = 0;
    const std::size_t late = 50000 + 777;
    records[late * stride + std::size_t(rgb) + 1] = 0x9A;  // red = 0x9A.. : 16-bit
    const PointCloud las = Read(WriteFile(format, records, false, "late16"), {}, 1);
    ASSERT_EQ(las.rgba.size(), kPoints);
    EXPECT_EQ(las.rgba[0], PackRgb(0, 0, 0));
    EXPECT_EQ(las.rgba[late], PackRgb(0x9A, 0, 0));
    const fs::path laz = WriteFile(format, records, true, "late16");
    for (int threads : {1, 2}) {
        SCOPED_TRACE(::testing::Message() << threads << " threads");
        const PointCloud cloud = Read(laz, {}, threads);
        EXPECT_EQ(cloud.rgba, las.rgba);
    }
    // All below 256: 8-bit, the values as stored.
    records[late * stride + std::size_t(rgb) + 1] = 0;
    const PointCloud eight = Read(WriteFile(format, records, true, "all8"), {}, 2);
    ASSERT_EQ(eight.rgba.size(), kPoints);
    EXPECT_EQ(eight.rgba[late], PackRgb(std::uint8_t(late), std::uint8_t(late * 2), std::uint8_t(late * 3)));
}

}  // namespace
}  // namespace lucent::io
