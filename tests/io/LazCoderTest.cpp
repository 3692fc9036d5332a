// The LAZ range coder, its models and the integer compressor: encode then decode gives
// the same values; a stream written by LASzip decodes to what LASzip wrote; our encoder
// writes LASzip's bytes; garbage never crashes or hangs the decoder.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "lucent/io/laz/ArithmeticDecoder.h"
#include "lucent/io/laz/ArithmeticEncoder.h"
#include "lucent/io/laz/IntegerCompressor.h"
#include "lucent/io/laz/Point10V2.h"

namespace lucent::io::laz {
namespace {

// The chunk table of PDAL's test/data/laz/simple.laz (LASzip 3.4r3, las2las): after
// version 0 and one chunk, these six bytes code the chunk's size, 17862 bytes, with a
// 32-bit IntegerCompressor of two contexts (context 1, predicted 0).
// 32-bit draws (mt19937's result type is wider than its values).
struct Rng {
    std::mt19937 engine;
    std::uint32_t operator()() { return std::uint32_t(engine()); }
};

const std::vector<std::uint8_t> kLaszipChunkTable = {0x78, 0x96, 0x05, 0x00, 0x00, 0x00};

TEST(LazCoder, DecodesTheChunkTableLaszipWrote) {
    ArithmeticDecoder dec(kLaszipChunkTable);
    IntegerCompressor ic(32, 2);
    ic.Init();
    EXPECT_EQ(ic.Decompress(dec, 0, 1), 17862);
    EXPECT_FALSE(dec.Failed());
    EXPECT_EQ(dec.BytesConsumed(), kLaszipChunkTable.size());
}

TEST(LazCoder, EncodesTheChunkTableAsLaszipDid) {
    std::vector<std::uint8_t> out;
    ArithmeticEncoder enc(out);
    IntegerCompressor ic(32, 2);
    ic.Init();
    ic.Compress(enc, 0, 17862, 1);
    enc.Done();
    EXPECT_EQ(out, kLaszipChunkTable);
}

TEST(LazCoder, SymbolsBitsAndRawValuesRoundTrip) {
    Rng rng{std::mt19937(7)};
    struct Op {
        int kind;
        std::uint32_t value;
        unsigned bits;
    };
    std::vector<Op> ops;
    for (int i = 0; i < 200000; ++i) {
        const int kind = int(rng() % 6);
        Op op{kind, 0, 0};
        switch (kind) {
            case 0: op.value = rng() % 7 == 0 ? rng() % 256 : rng() % 4; break;  // skewed 256-symbol model
            case 1: op.value = rng() % 5; break;                                 // small model, no table
            case 2: op.value = rng() % 10 < 9; break;                            // skewed bit
            case 3: op.bits = 1 + rng() % 32; op.value = op.bits == 32 ? rng() : rng() & ((1u << op.bits) - 1); break;
            case 4: op.value = rng() & 0xFFFF; break;
            default: op.value = rng(); break;
        }
        ops.push_back(op);
    }
    std::vector<std::uint8_t> out = {0xAB};  // bytes already in the buffer stay
    {
        ArithmeticEncoder enc(out);
        SymbolModel big(256), small(5);
        BitModel bit;
        for (const Op& op : ops) {
            switch (op.kind) {
                case 0: enc.EncodeSymbol(big, op.value); break;
                case 1: enc.EncodeSymbol(small, op.value); break;
                case 2: enc.EncodeBit(bit, op.value); break;
                case 3: enc.WriteBits(op.bits, op.value); break;
                case 4: enc.WriteShort(std::uint16_t(op.value)); break;
                default: enc.WriteInt(op.value); break;
            }
        }
        enc.Done();
    }
    ASSERT_EQ(out[0], 0xAB);
    ArithmeticDecoder dec(std::span<const std::uint8_t>(out).subspan(1));
    SymbolModel big(256), small(5);
    BitModel bit;
    for (std::size_t i = 0; i < ops.size(); ++i) {
        const Op& op = ops[i];
        std::uint32_t got = 0;
        switch (op.kind) {
            case 0: got = dec.DecodeSymbol(big); break;
            case 1: got = dec.DecodeSymbol(small); break;
            case 2: got = dec.DecodeBit(bit); break;
            case 3: got = dec.ReadBits(op.bits); break;
            case 4: got = dec.ReadShort(); break;
            default: got = dec.ReadInt(); break;
        }
        ASSERT_EQ(got, op.value) << "operation " << i << " kind " << op.kind;
    }
    EXPECT_FALSE(dec.Failed());
    EXPECT_FALSE(dec.Overrun());
    EXPECT_EQ(dec.BytesConsumed(), out.size() - 1);
    // Skewed models compress: far fewer bytes than the raw values' 4 per 32-bit op.
    EXPECT_LT(out.size(), ops.size() * 2);
}

TEST(LazCoder, Int64AndBytesRoundTrip) {
    std::vector<std::uint8_t> out;
    const std::uint64_t big = 0x0123456789ABCDEFull;
    {
        ArithmeticEncoder enc(out);
        enc.WriteInt64(big);
        enc.WriteByte(0xFE);
        enc.Done();
    }
    ArithmeticDecoder dec(out);
    EXPECT_EQ(dec.ReadInt64(), big);
    EXPECT_EQ(dec.ReadByte(), 0xFE);
    EXPECT_EQ(dec.BytesConsumed(), out.size());
}

// Values, predictions and contexts for one compressor configuration, round-tripped.
void ExpectIntegersRoundTrip(unsigned bits, unsigned contexts, std::uint32_t range,
                             const std::vector<std::int32_t>& values) {
    std::vector<std::uint8_t> out;
    {
        ArithmeticEncoder enc(out);
        IntegerCompressor ic(bits, contexts, 8, range);
        ic.Init();
        std::int32_t last = 0;
        for (std::size_t i = 0; i < values.size(); ++i) {
            ic.Compress(enc, last, values[i], unsigned(i % contexts));
            last = values[i];
        }
        enc.Done();
    }
    ArithmeticDecoder dec(out);
    IntegerCompressor ic(bits, contexts, 8, range);
    ic.Init();
    std::int32_t last = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        const std::int32_t got = ic.Decompress(dec, last, unsigned(i % contexts));
        ASSERT_EQ(got, values[i]) << "value " << i << " of a " << bits << "-bit compressor";
        last = got;
    }
    EXPECT_FALSE(dec.Failed());
    EXPECT_EQ(dec.BytesConsumed(), out.size());
}

TEST(LazCoder, IntegerCompressorRoundTripsEveryMagnitude) {
    Rng rng{std::mt19937(11)};
    std::vector<std::int32_t> wide, narrow, ranged;
    const std::int32_t lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max();
    wide = {0, 1, -1, 2, lo, hi, lo, 0, hi, -2, 3};
    for (int i = 0; i < 50000; ++i) {
        const unsigned shift = rng() % 32;
        wide.push_back(std::int32_t(rng() >> shift) * (rng() % 2 ? 1 : -1));
        narrow.push_back(std::int32_t(rng() % 65536));
        ranged.push_back(std::int32_t(rng() % 1000));
    }
    narrow.insert(narrow.end(), {0, 65535, 0, 32768, 32767, 65535});
    ExpectIntegersRoundTrip(32, 3, 0, wide);
    ExpectIntegersRoundTrip(16, 4, 0, narrow);
    ExpectIntegersRoundTrip(8, 1, 0, std::vector<std::int32_t>{0, 255, 128, 1, 254, 0, 127});
    ExpectIntegersRoundTrip(0, 2, 1000, ranged);
}

TEST(LazCoder, IntegerCompressorReportsTheMagnitudeClass) {
    std::vector<std::uint8_t> out;
    ArithmeticEncoder enc(out);
    IntegerCompressor ic(32, 1);
    ic.Init();
    ic.Compress(enc, 0, 1, 0);
    EXPECT_EQ(ic.K(), 0u);
    ic.Compress(enc, 0, -1, 0);
    EXPECT_EQ(ic.K(), 1u);
    ic.Compress(enc, 0, 1000, 0);  // 999 needs 10 bits
    EXPECT_EQ(ic.K(), 10u);
    ic.Compress(enc, 100, 100 - 1023, 0);  // -1023 is the most negative of class 10
    EXPECT_EQ(ic.K(), 10u);
}

TEST(LazCoder, GarbageAndTruncatedStreamsAreFlaggedNotFatal) {
    Rng rng{std::mt19937(3)};
    int failed = 0;
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<std::uint8_t> junk(std::size_t(rng() % 64));
        for (auto& b : junk) b = std::uint8_t(rng());
        ArithmeticDecoder dec(junk);
        SymbolModel model(300);
        IntegerCompressor ic(32, 2);
        ic.Init();
        for (int i = 0; i < 2000; ++i) {
            (void)dec.DecodeSymbol(model);
            (void)ic.Decompress(dec, 0, unsigned(i % 2));
            (void)dec.ReadBits(1 + unsigned(i % 32));
        }
        EXPECT_TRUE(dec.Overrun());  // 2000 symbols cannot come from 64 bytes
        failed += dec.Failed();
    }
    EXPECT_GT(failed, 0);
}

// The streaming median as LASzip writes it (branches), against Lucent's branch-free
// one: the same median after every value, over values with many ties and extremes.
TEST(LazCoder, StreamingMedianMatchesTheBranchingInsertion) {
    struct Reference {
        std::int32_t a[5] = {0, 0, 0, 0, 0};
        bool high = true;
        void Add(std::int32_t v) {
            if (high) {
                if (v < a[2]) {
                    a[4] = a[3], a[3] = a[2];
                    if (v < a[0]) a[2] = a[1], a[1] = a[0], a[0] = v;
                    else if (v < a[1]) a[2] = a[1], a[1] = v;
                    else a[2] = v;
                } else {
                    if (v < a[3]) a[4] = a[3], a[3] = v;
                    else a[4] = v;
                    high = false;
                }
            } else {
                if (a[2] < v) {
                    a[0] = a[1], a[1] = a[2];
                    if (a[4] < v) a[2] = a[3], a[3] = a[4], a[4] = v;
                    else if (a[3] < v) a[2] = a[3], a[3] = v;
                    else a[2] = v;
                } else {
                    if (a[1] < v) a[0] = a[1], a[1] = v;
                    else a[0] = v;
                    high = true;
                }
            }
        }
    };
    std::mt19937 rng(5);
    for (const std::int32_t range : {3, 100, 1 << 30}) {
        Reference reference;
        laz::StreamingMedian5 median;
        median.Init();
        for (int i = 0; i < 200000; ++i) {
            std::int32_t v = std::int32_t(rng() % std::uint32_t(2 * range + 1)) - range;
            if (i % 997 == 0) v = i % 2 ? std::numeric_limits<std::int32_t>::max() : std::numeric_limits<std::int32_t>::min();
            reference.Add(v);
            median.Add(v);
            ASSERT_EQ(median.Get(), reference.a[2]) << "value " << i << " of range " << range;
        }
    }
}

}  // namespace
}  // namespace lucent::io::laz
