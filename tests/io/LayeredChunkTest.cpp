// Compressor 3 (layered chunks, LAS 1.4): synthesised records of formats 6, 7, 8, with and
// without extra bytes, through Lucent's encoder and decoder; the LAS 1.4 samples decoded
// chunk by chunk against their references; selective decoding leaving skipped fields zero.
#include "lucent/io/laz/LayeredChunkCodec.h"

#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "LazSamples.h"
#include "SurveyRecords.h"
#include "lucent/io/ByteReader.h"
#include "lucent/io/laz/Point14Record.h"

namespace lucent::io::laz {
namespace {

namespace fs = std::filesystem;

std::vector<std::uint8_t> Survey(int format, std::size_t extra, std::size_t count, unsigned seed) {
    return test::SurveyRecords(format, extra, count, seed);
}

std::unique_ptr<LayeredChunkCodec> CodecFor(int format, std::size_t extra, const ChunkRequest& request = {}) {
    auto codec = LayeredChunkCodec::Make(ItemsFor(format, extra, 3), request);
    EXPECT_TRUE(codec) << codec.error();
    return codec ? std::move(*codec) : nullptr;
}

struct Case {
    int format;
    std::size_t extra;
};

class LayeredRoundTrip : public ::testing::TestWithParam<Case> {};

TEST_P(LayeredRoundTrip, DecodesWhatItEncodesInFullAndPartialChunks) {
    const auto [format, extra] = GetParam();
    auto codec = CodecFor(format, extra);
    ASSERT_TRUE(codec);
    const std::size_t length = codec->RecordLength();
    for (const std::size_t count : {std::size_t(1), std::size_t(2), std::size_t(4097), std::size_t(23456)}) {
        const std::vector<std::uint8_t> records = Survey(format, extra, count, unsigned(count));
        std::vector<std::uint8_t> chunk;
        codec->Encode(records.data(), count, chunk);
        std::vector<std::uint8_t> decoded;
        auto size = codec->Decode(chunk, count, decoded);
        ASSERT_TRUE(size) << size.error();
        EXPECT_EQ(*size, chunk.size());
        ASSERT_EQ(decoded.size(), count * length);
        for (std::size_t i = 0; i < count; ++i)
            ASSERT_EQ(std::memcmp(decoded.data() + i * length, records.data() + i * length, length), 0)
                << "format " << format << ", " << count << " points: record " << i << " differs";
        if (count > 1000) {
            EXPECT_LT(chunk.size(), records.size() / 3) << "the layers hardly compress";
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Formats, LayeredRoundTrip,
                         ::testing::Values(Case{6, 0}, Case{6, 3}, Case{7, 0}, Case{7, 4}, Case{8, 0}, Case{8, 2}),
                         [](const auto& param) {
                             return "Format" + std::to_string(param.param.format) + "Extra" + std::to_string(param.param.extra);
                         });

TEST(LayeredChunk, SkippedLayersLeaveZeroAndTheRestExact) {
    const std::size_t count = 10000;
    const std::vector<std::uint8_t> records = Survey(8, 2, count, 5);
    auto full = CodecFor(8, 2);
    std::vector<std::uint8_t> chunk;
    full->Encode(records.data(), count, chunk);
    ChunkRequest request;
    request.gpsTime = request.userData = request.pointSource = request.nir = request.extraBytes = false;
    auto partial = CodecFor(8, 2, request);
    std::vector<std::uint8_t> decoded;
    ASSERT_TRUE(partial->Decode(chunk, count, decoded));
    const std::size_t length = 40;
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint8_t* want = records.data() + i * length;
        const std::uint8_t* got = decoded.data() + i * length;
        ASSERT_EQ(std::memcmp(got, want, 17), 0) << i;           // x .. classification
        EXPECT_EQ(got[17], 0) << i;                               // user data
        ASSERT_EQ(std::memcmp(got + 18, want + 18, 2), 0) << i;   // scan angle
        EXPECT_EQ(Load<std::uint16_t>(got + 20), 0) << i;         // point source
        EXPECT_EQ(Load<std::uint64_t>(got + 22), 0u) << i;        // GPS time
        ASSERT_EQ(std::memcmp(got + 30, want + 30, 6), 0) << i;   // RGB
        EXPECT_EQ(Load<std::uint32_t>(got + 36), 0u) << i;        // NIR and the extra bytes
    }
}

TEST(LayeredChunk, RefusesCountsAndSizesThatLie) {
    const std::size_t count = 3000;
    const std::vector<std::uint8_t> records = Survey(7, 0, count, 9);
    auto codec = CodecFor(7, 0);
    std::vector<std::uint8_t> chunk, out;
    codec->Encode(records.data(), count, chunk);
    auto wrongCount = codec->Decode(chunk, count + 1, out);
    ASSERT_FALSE(wrongCount);
    EXPECT_EQ(wrongCount.error(), "holds 3000 points, the chunk table says 3001");
    auto cut = codec->Decode(std::span(chunk).first(chunk.size() / 2), count, out);
    ASSERT_FALSE(cut);
    EXPECT_NE(cut.error().find("runs past the chunk's end"), std::string::npos) << cut.error();
    auto tiny = codec->Decode(std::span(chunk).first(20), count, out);
    ASSERT_FALSE(tiny);
    EXPECT_EQ(tiny.error(), "truncated before its layer sizes");
    // The XY layer cut short inside: its size says more than the bytes hold. Shrink the
    // stated size instead, so the decoder runs out inside the layer.
    std::vector<std::uint8_t> shrunk = chunk;
    const std::uint32_t xy = Load<std::uint32_t>(shrunk.data() + 36 + 4);
    const std::uint32_t less = xy / 4;
    std::memcpy(shrunk.data() + 36 + 4, &less, 4);
    auto overrun = codec->Decode(shrunk, count, out);
    ASSERT_FALSE(overrun);
    EXPECT_NE(overrun.error().find("corrupt or truncated layers after"), std::string::npos) << overrun.error();
}

TEST(LayeredChunk, RefusesItemListsItCannotCode) {
    auto noPoint = LayeredChunkCodec::Make(std::vector<LaszipItem>{{ItemType::Rgb14, 6, 3}}, {});
    ASSERT_FALSE(noPoint);
    EXPECT_EQ(noPoint.error(), "LASzip VLR: layered chunks must start with a POINT14 item");
    auto version2 = LayeredChunkCodec::Make(std::vector<LaszipItem>{{ItemType::Point14, 30, 2}}, {});
    ASSERT_FALSE(version2);
    EXPECT_EQ(version2.error(), "LASzip VLR: item POINT14 (30 bytes, version 2) is not supported in layered chunks (version 3 only)");
    auto point10 = LayeredChunkCodec::Make(std::vector<LaszipItem>{{ItemType::Point14, 30, 3}, {ItemType::Point10, 20, 3}}, {});
    ASSERT_FALSE(point10);
    EXPECT_EQ(point10.error(), "LASzip VLR: item POINT10 (20 bytes, version 3) is not supported in layered chunks");
}

// Every chunk of a LAS 1.4 sample, decoded with Lucent's layered codec, against the
// reference's records; `threads`-independent by construction (chunks are independent).
class LayeredSamples : public ::testing::TestWithParam<const char*> {};

TEST_P(LayeredSamples, DecodeToTheReferenceRecords) {
    const fs::path dir = fs::path(LUCENT_SHARED_DATA_DIR) / "laz_samples";
    const std::string name = GetParam();
    if (!fs::exists(dir / (name + ".laz"))) GTEST_SKIP() << dir << " absent (shared data not checked out)";
    auto laz = test::LazSample::Read(dir / (name + ".laz"));
    ASSERT_TRUE(laz) << laz.error();
    auto codec = LayeredChunkCodec::Make(laz->vlr.items, {});
    ASSERT_TRUE(codec) << codec.error();
    std::vector<std::uint8_t> records, chunkRecords;
    for (std::size_t k = 0; k < laz->table.Chunks(); ++k) {
        const auto bytes = std::span(laz->bytes).subspan(laz->table.starts[k], laz->table.starts[k + 1] - laz->table.starts[k]);
        auto used = (*codec)->Decode(bytes, laz->table.counts[k], chunkRecords);
        ASSERT_TRUE(used) << name << " chunk " << k << ": " << used.error();
        EXPECT_EQ(*used, bytes.size()) << name << " chunk " << k;
        records.insert(records.end(), chunkRecords.begin(), chunkRecords.end());
    }
    const std::vector<std::uint8_t> reference = test::ReferenceRecords(dir / (name + ".decoded.las"));
    ASSERT_EQ(records.size(), reference.size());
    EXPECT_TRUE(records == reference) << name << ": decoded records differ from the reference";
}

INSTANTIATE_TEST_SUITE_P(SharedData, LayeredSamples,
                         ::testing::Values("1_4_w_evlr", "simple.copc", "simple_with_page.copc", "lion_takanawa.copc"),
                         [](const auto& param) {
                             std::string s = param.param;
                             for (char& c : s) if (c == '.') c = '_';
                             return s;
                         });

}  // namespace
}  // namespace lucent::io::laz
