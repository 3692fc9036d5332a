// The LAZ that Lucent writes, decoded by an independent implementation (npm laz-perf
// 0.0.7, installed by the lazperf.Install fixture): synthesised records of point formats
// 0-3 and 6-8, with and without extra bytes, over two chunks with a short last one, and
// every LAS in ../shared/data converted to LAZ, must come back byte for byte. Lucent's own
// decoder must agree too. Without laz-perf the tests skip, except under CI=true (fail).
//
// Scanner channels: laz-perf 0.0.7 hands the RGB14, RGBNIR14 and BYTE14 items channel 0
// for every point that does not itself switch channel (its point_decompressor_N starts
// each point with `int channel = 0`), where LASzip keeps the current channel. Records
// with several channels and those items therefore decode differently in laz-perf than in
// LASzip (and Lucent, which follows LASzip); those cases keep to channel 0 here, and
// format 6 without extra bytes (POINT14 alone, which laz-perf tracks right) covers
// channel switches.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "LazSamples.h"
#include "TestFiles.h"
#include "SurveyRecords.h"
#include "lucent/io/LasFileWriter.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/LasTranscode.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

const fs::path kLazPerf = LUCENT_LAZPERF_DIR;

// Skips (or, under CI, fails) the test when laz-perf is not installed.
#define REQUIRE_LAZPERF()                                                                                      \
    do {                                                                                                       \
        if (!fs::exists(kLazPerf / "node_modules" / "laz-perf" / "package.json")) {                            \
            const char* ci = std::getenv("CI");                                                                \
            if (ci && std::string(ci) == "true") FAIL() << "laz-perf is not installed in " << kLazPerf;        \
            GTEST_SKIP() << "laz-perf is not installed in " << kLazPerf << " (see the lazperf.Install test)"; \
        }                                                                                                      \
    } while (0)

fs::path WorkDir() {
    const fs::path dir = fs::path(::testing::TempDir()) / "lazperf_cross_check";
    fs::create_directories(dir);
    return dir;
}

// laz-perf's decoding of `laz`: its point records, or an empty vector when it failed.
std::vector<std::uint8_t> LazPerfRecords(const fs::path& laz) {
    const fs::path out = WorkDir() / (laz.stem().string() + ".lazperf.bin");
    fs::remove(out);
    const std::string command = "node '" + (kLazPerf / "decode.js").string() + "' '" + laz.string() + "' --records '" + out.string() + "'";
    if (std::system(command.c_str()) != 0) return {};
    return test::FileBytes(out);
}

struct Case {
    int format;
    std::size_t extra;
    bool channels = false;  // several scanner channels (formats 6-8)
};

class LazPerfReadsLucentLaz : public ::testing::TestWithParam<Case> {};

TEST_P(LazPerfReadsLucentLaz, SynthesisedRecordsComeBackExactly) {
    REQUIRE_LAZPERF();
    const auto [format, extra, channels] = GetParam();
    // Two chunks of 50,000, the second short.
    const std::size_t count = kLazChunkPoints + 12345;
    const std::vector<std::uint8_t> records = test::SurveyRecords(format, extra, count, unsigned(format * 10 + extra), channels);
    // One file per case: ctest runs the cases at once, in separate processes.
    const fs::path laz = WorkDir() / ("survey" + std::to_string(format) + "_" + std::to_string(extra) +
                                      (channels ? "_channels" : "") + ".laz");
    LasFileParts parts;
    parts.header = test::SurveyHeader(format, extra, count);
    auto writer = LasFileWriter::Create(laz, std::move(parts), true, {});
    ASSERT_TRUE(writer) << writer.error();
    ASSERT_TRUE(writer->Append(records.data(), count));
    ASSERT_TRUE(writer->Finish());
    EXPECT_TRUE(test::LasRecords(laz) == records) << "Lucent's decoder";
    const std::vector<std::uint8_t> theirs = LazPerfRecords(laz);
    ASSERT_EQ(theirs.size(), records.size()) << "laz-perf failed or decoded another count";
    EXPECT_TRUE(theirs == records) << "laz-perf's decoding differs";
}

INSTANTIATE_TEST_SUITE_P(Formats, LazPerfReadsLucentLaz,
                         ::testing::Values(Case{0, 0}, Case{1, 0}, Case{2, 3}, Case{3, 0}, Case{3, 5}, Case{6, 0, true}, Case{6, 0},
                                           Case{6, 3}, Case{7, 0}, Case{7, 4}, Case{8, 0}, Case{8, 2}),
                         [](const auto& param) {
                             return "Format" + std::to_string(param.param.format) + "Extra" + std::to_string(param.param.extra) +
                                    (param.param.channels ? "Channels" : "");
                         });

TEST(LazPerfReadsLucentLaz, EverySharedLasFileConvertsToLazItDecodesExactly) {
    REQUIRE_LAZPERF();
    const fs::path data = LUCENT_SHARED_DATA_DIR;
    if (!fs::is_directory(data)) GTEST_SKIP() << data << " is absent (shared data lives outside the repo)";
    int tested = 0;
    for (const auto& e : fs::recursive_directory_iterator(data)) {
        const fs::path p = e.path();
        if (p.extension() != ".las" || p.string().ends_with(".decoded.las")) continue;
        SCOPED_TRACE(p.string());
        const fs::path laz = WorkDir() / (p.stem().string() + ".laz");
        auto ok = TranscodeLas(p, laz, true, {}, {});
        ASSERT_TRUE(ok) << ok.error();
        const std::vector<std::uint8_t> original = test::LasRecords(p);
        EXPECT_TRUE(test::LasRecords(laz) == original) << "Lucent's decoder";
        const std::vector<std::uint8_t> theirs = LazPerfRecords(laz);
        ASSERT_EQ(theirs.size(), original.size()) << "laz-perf failed or decoded another count";
        EXPECT_TRUE(theirs == original) << "laz-perf's decoding differs";
        ++tested;
    }
    EXPECT_GE(tested, 7);  // formats 1, 2, 3, 6 and 7 among them
}

}  // namespace
}  // namespace lucent::io
