// LAS 1.4 LAZ files (layered chunks: point formats 6-10, COPC) read through the LAS
// reader: records byte-identical to the references with 1 and 2 threads, point clouds
// equal to reading the reference, and the waveform file checked against its own header.
#include <gtest/gtest.h>

#include <omp.h>

#include <array>
#include <cmath>
#include <filesystem>

#include "LazSamples.h"
#include "TestFiles.h"
#include "lucent/io/LasReader.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;
const fs::path kSamples = fs::path(LUCENT_SHARED_DATA_DIR) / "laz_samples";

class Laz14Samples : public ::testing::TestWithParam<const char*> {};

TEST_P(Laz14Samples, RecordsEqualTheReferenceWithOneAndTwoThreads) {
    const fs::path laz = kSamples / (std::string(GetParam()) + ".laz");
    if (!fs::exists(laz)) GTEST_SKIP() << kSamples << " is absent (shared data lives outside the repo)";
    const std::vector<std::uint8_t> expected = test::ReferenceRecords(kSamples / (std::string(GetParam()) + ".decoded.las"));
    ASSERT_FALSE(expected.empty());
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        const std::vector<std::uint8_t> got = test::LasRecords(laz);
        ASSERT_EQ(got.size(), expected.size()) << threads << " threads";
        EXPECT_TRUE(got == expected) << threads << " threads: records differ";
    }
    omp_set_num_threads(omp_get_num_procs());
}

TEST_P(Laz14Samples, ReadsAsItsReferenceReads) {
    const fs::path laz = kSamples / (std::string(GetParam()) + ".laz");
    if (!fs::exists(laz)) GTEST_SKIP() << kSamples << " is absent (shared data lives outside the repo)";
    auto a = ReadLas(laz, {}), b = ReadLas(kSamples / (std::string(GetParam()) + ".decoded.las"), {});
    ASSERT_TRUE(a) << a.error();
    ASSERT_TRUE(b) << b.error();
    ASSERT_EQ(a->Size(), b->Size());
    EXPECT_EQ(a->x, b->x);
    EXPECT_EQ(a->y, b->y);
    EXPECT_EQ(a->z, b->z);
    EXPECT_EQ(a->rgba, b->rgba);
    ASSERT_EQ(a->attributes.size(), b->attributes.size());
    for (std::size_t k = 0; k < a->attributes.size(); ++k)
        EXPECT_TRUE(a->attributes[k].values == b->attributes[k].values) << a->attributes[k].name;
}

INSTANTIATE_TEST_SUITE_P(SharedData, Laz14Samples,
                         ::testing::Values("1_4_w_evlr", "simple.copc", "simple_with_page.copc", "lion_takanawa.copc"),
                         [](const auto& param) {
                             std::string s = param.param;
                             for (char& c : s) if (c == '.') c = '_';
                             return s;
                         });

TEST(Laz14Samples, CopcFilesHoldEveryPointOnce) {
    const fs::path a = kSamples / "simple.copc.laz", b = kSamples / "simple_with_page.copc.laz";
    if (!fs::exists(a)) GTEST_SKIP() << kSamples << " is absent (shared data lives outside the repo)";
    // The one-page and two-page hierarchies share their point chunks.
    EXPECT_TRUE(test::LasRecords(a) == test::LasRecords(b));
    EXPECT_EQ(test::LasRecords(a).size(), 1065u * 36u);
}

TEST(Laz14Samples, WaveformFileMatchesItsHeaderAndSaysThePacketsAreSkipped) {
    const fs::path laz = kSamples / "fullwave.laz";
    if (!fs::exists(laz)) GTEST_SKIP() << kSamples << " is absent (shared data lives outside the repo)";
    const std::vector<std::uint8_t> file = test::FileBytes(laz);
    auto header = ReadLasHeader(laz);
    ASSERT_TRUE(header) << header.error();
    test::Warnings w;
    const std::vector<std::uint8_t> records = test::LasRecords(laz, w.Options());
    const std::size_t stride = header->recordLength;
    ASSERT_EQ(stride, 67u);
    ASSERT_EQ(records.size() / stride, 10750u);
    std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    std::array<std::uint64_t, 15> byReturn{};
    bool packetsZero = true;
    for (std::size_t i = 0; i < 10750; ++i) {
        const std::uint8_t* r = records.data() + i * stride;
        for (int a = 0; a < 3; ++a) {
            const double v = double(Load<std::int32_t>(r + 4 * a)) * header->scale[std::size_t(a)] + header->offset[std::size_t(a)];
            lo[std::size_t(a)] = std::min(lo[std::size_t(a)], v), hi[std::size_t(a)] = std::max(hi[std::size_t(a)], v);
        }
        const unsigned ret = r[14] & 15;
        if (ret >= 1) ++byReturn[ret - 1];
        for (std::size_t k = 38; k < 67; ++k) packetsZero = packetsZero && r[k] == 0;
    }
    for (std::size_t a = 0; a < 3; ++a) {
        EXPECT_NEAR(lo[a], header->min[a], header->scale[a]) << "axis " << a;
        EXPECT_NEAR(hi[a], header->max[a], header->scale[a]) << "axis " << a;
    }
    // LAS 1.4 points by return: 15 u64 at byte 255.
    for (std::size_t k = 0; k < 15; ++k) EXPECT_EQ(byReturn[k], Load<std::uint64_t>(file.data() + 255 + 8 * k)) << "return " << k + 1;
    EXPECT_GT(byReturn[1], 0u);
    EXPECT_TRUE(packetsZero);
    ASSERT_FALSE(w.seen.empty());
    EXPECT_NE(w.seen[0].find("waveform packets skipped"), std::string::npos) << w.seen[0];
}

}  // namespace
}  // namespace lucent::io
