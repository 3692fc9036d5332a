#pragma once
// LAZ's GPS time coder, shared by GPSTIME11 v2 (pointwise, every point coded) and the GPS
// time layer of POINT14 v3 (only points whose time changed). The time's bit pattern is a
// 64-bit integer; four interleaved time sequences are tracked (several scanners or flight
// lines), each with its last time and last difference. A time is coded as a multiple of
// its sequence's last difference plus a corrector, as a switch to another sequence, or in
// full as the start of a new one. GPSTIME11 v2 also has an "unchanged" symbol ahead of
// the others in both alphabets, which shifts them by one.
#include <array>
#include <cstdint>

#include "lucent/io/laz/IntegerCompressor.h"

namespace lucent::io::laz {

class GpsTimeCoder {
public:
    // `codesUnchanged`: GPSTIME11 v2's alphabets (with the "unchanged" symbol).
    explicit GpsTimeCoder(bool codesUnchanged);

    // Back to the start of a chunk (or of a scanner channel's first use in it) at `first`.
    void Init(std::uint64_t first);
    std::uint64_t Decode(ArithmeticDecoder& dec);
    void Encode(ArithmeticEncoder& enc, std::uint64_t time);

    // Multiplier symbols: 1..kMulti-1 code themselves, kMulti and kMultiMinus saturate;
    // the symbols after them are ["unchanged",] "full time" and three switches.
    static constexpr int kMulti = 500;
    static constexpr int kMultiMinus = -10;
    static constexpr int kFirstSpecial = kMulti - kMultiMinus + 1;

private:
    void DecodeFull(ArithmeticDecoder& dec);
    void EncodeFull(ArithmeticEncoder& enc, std::uint64_t time);
    // The difference a multiplier symbol (0..kFirstSpecial-1) and its corrector give.
    std::int32_t DecodeMultiplied(ArithmeticDecoder& dec, int symbol);
    void EncodeMultiplied(ArithmeticEncoder& enc, std::int32_t diff);
    void CountExtreme(std::int32_t diff);

    int unchanged_;  // 1 with the "unchanged" symbol, else 0
    unsigned last_ = 0, next_ = 0;
    std::array<std::uint64_t, 4> lastTime_{};
    std::array<std::int32_t, 4> lastDiff_{};
    std::array<int, 4> extremeCount_{};
    SymbolModel multi_, zeroDiff_;
    IntegerCompressor time_{32, 9};
};

}  // namespace lucent::io::laz
