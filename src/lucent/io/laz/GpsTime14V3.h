#pragma once
// The GPS time layer of POINT14 item version 3, for one scanner channel. Only points
// whose time changed are coded (POINT14's change mask says which). As in GPSTIME11 v2,
// the time's bit pattern is a 64-bit integer, four interleaved time sequences are
// tracked, and a time is coded as a multiple of its sequence's last difference plus a
// corrector, as a switch to another sequence, or in full as the start of a new one; the
// symbol alphabets differ from v2's (no "unchanged" symbol).
#include <array>
#include <cstdint>

#include "lucent/io/laz/IntegerCompressor.h"

namespace lucent::io::laz {

class GpsTime14V3 {
public:
    // Back to the start of a chunk (or of a channel's first use in it) at time `first`.
    void Init(std::uint64_t first);
    // The next changed time.
    std::uint64_t Decode(ArithmeticDecoder& dec);
    void Encode(ArithmeticEncoder& enc, std::uint64_t time);

    // Multiplier symbols: 1..kMulti-1 code themselves, kMulti and kMultiMinus saturate,
    // then "full time" and three sequence switches.
    static constexpr int kMulti = 500;
    static constexpr int kMultiMinus = -10;
    static constexpr int kMultiCodeFull = kMulti - kMultiMinus + 1;
    static constexpr int kMultiTotal = kMulti - kMultiMinus + 5;

private:
    void DecodeFull(ArithmeticDecoder& dec);
    void EncodeFull(ArithmeticEncoder& enc, std::uint64_t time);
    void CountExtreme(std::int32_t diff);

    unsigned last_ = 0, next_ = 0;
    std::array<std::uint64_t, 4> lastTime_{};
    std::array<std::int32_t, 4> lastDiff_{};
    std::array<int, 4> extremeCount_{};
    SymbolModel multi_{kMultiTotal};
    SymbolModel zeroDiff_{5};
    IntegerCompressor time_{32, 9};
};

}  // namespace lucent::io::laz
