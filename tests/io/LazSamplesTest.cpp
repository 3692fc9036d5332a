// LAZ files from other writers (LASzip, libLAS, laz-perf via laspy/PDAL) in
// ../shared/data/laz_samples decode to point records byte-identical to their
// .decoded.las references (decoded by laz-perf, see SOURCE.txt there), with 1 and 2
// threads, and as point clouds equal to reading the reference.
#include <gtest/gtest.h>

#include <omp.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "lucent/io/LasReader.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;
const fs::path kSamples = fs::path(LUCENT_SHARED_DATA_DIR) / "laz_samples";

std::vector<std::uint8_t> Records(const fs::path& path) {
    std::vector<std::uint8_t> all;
    const std::size_t stride = ReadLasHeader(path)->recordLength;
    auto ok = ReadLasRecords(path, [&](const std::uint8_t* r, std::size_t count) -> Result<void> {
        all.insert(all.end(), r, r + count * stride);
        return {};
    }, {});
    EXPECT_TRUE(ok) << ok.error();
    return all;
}

// The point format byte without the compression bits.
int PointFormatOf(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(104);
    return in.get() & 0x3F;
}

// The samples with a reference, by point format family: 0-5 are this decoder's.
std::vector<fs::path> Samples(bool legacy) {
    std::vector<fs::path> found;
    if (!fs::is_directory(kSamples)) return found;
    for (const auto& e : fs::directory_iterator(kSamples)) {
        const fs::path p = e.path();
        if (p.extension() != ".laz") continue;
        fs::path reference = p;
        reference.replace_extension(".decoded.las");
        if (!fs::exists(reference)) continue;
        if ((PointFormatOf(p) <= 5) == legacy) found.push_back(p);
    }
    std::sort(found.begin(), found.end());
    return found;
}

TEST(LazSamples, PointwiseFilesDecodeToTheirReferenceRecords) {
    const auto samples = Samples(true);
    if (samples.empty()) GTEST_SKIP() << kSamples << " is absent (shared data lives outside the repo)";
    EXPECT_GE(samples.size(), 8u);  // LASzip 2.0 and 3.4, libLAS, laz-perf (laspy), extra bytes, 110,000 points
    for (const fs::path& laz : samples) {
        SCOPED_TRACE(laz.filename().string());
        fs::path reference = laz;
        reference.replace_extension(".decoded.las");
        const std::vector<std::uint8_t> expected = Records(reference);
        ASSERT_FALSE(expected.empty());
        for (int threads : {1, 2}) {
            omp_set_num_threads(threads);
            const std::vector<std::uint8_t> got = Records(laz);
            ASSERT_EQ(got.size(), expected.size()) << threads << " threads";
            EXPECT_TRUE(got == expected) << threads << " threads: records differ";
        }
    }
    omp_set_num_threads(omp_get_num_procs());
}

TEST(LazSamples, LaszipOnePointTwoItemVersionOneDecodesToTheSimpleRecords) {
    // Compressor 1 (one stream, no chunk table), items version 1. No laz-perf reference
    // exists; SOURCE.txt gives the records md5 of the "simple" samples it should equal.
    const fs::path laz = kSamples / "simple-laszip-compressor-version-1.2r0.laz";
    const fs::path simple = kSamples / "laspy_simple.decoded.las";
    if (!fs::exists(laz) || !fs::exists(simple)) GTEST_SKIP() << kSamples << " is absent (shared data lives outside the repo)";
    const std::vector<std::uint8_t> expected = Records(simple);
    ASSERT_EQ(expected.size(), 1065u * 34u);
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        EXPECT_TRUE(Records(laz) == expected) << threads << " threads";
    }
    omp_set_num_threads(omp_get_num_procs());
}

TEST(LazSamples, PointwiseFilesReadAsTheirReferencesRead) {
    const auto samples = Samples(true);
    if (samples.empty()) GTEST_SKIP() << kSamples << " is absent (shared data lives outside the repo)";
    for (const fs::path& laz : samples) {
        SCOPED_TRACE(laz.filename().string());
        fs::path reference = laz;
        reference.replace_extension(".decoded.las");
        auto a = ReadLas(laz, {}), b = ReadLas(reference, {});
        ASSERT_TRUE(a) << a.error();
        ASSERT_TRUE(b) << b.error();
        ASSERT_EQ(a->Size(), b->Size());
        EXPECT_EQ(a->x, b->x);
        EXPECT_EQ(a->y, b->y);
        EXPECT_EQ(a->z, b->z);
        EXPECT_EQ(a->rgba, b->rgba);
        ASSERT_EQ(a->attributes.size(), b->attributes.size());
        for (std::size_t k = 0; k < a->attributes.size(); ++k) {
            EXPECT_EQ(a->attributes[k].name, b->attributes[k].name);
            EXPECT_TRUE(a->attributes[k].values == b->attributes[k].values) << a->attributes[k].name;
        }
        EXPECT_EQ(a->crs.wkt, b->crs.wkt);
        EXPECT_EQ(a->crs.geoKeys, b->crs.geoKeys);
    }
}

}  // namespace
}  // namespace lucent::io
