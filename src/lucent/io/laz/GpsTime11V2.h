#pragma once
// GPSTIME11 item version 2: the 8-byte GPS time of formats 1, 3, 4, 5, coded on its bit
// pattern as a 64-bit integer. Up to four interleaved time sequences are tracked (multiple
// scanners or flight lines); each remembers its last time and last difference. A time is
// coded as "unchanged", as a small multiple of the last difference plus a corrector, as
// a switch to another sequence, or in full as the start of a new one.
#include <array>
#include <cstdint>

#include "lucent/io/laz/IntegerCompressor.h"
#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

class GpsTime11V2 final : public PointwiseItem {
public:
    void Init(const std::uint8_t* first) override;
    void Decode(ArithmeticDecoder& dec, std::uint8_t* item) override;
    void Encode(ArithmeticEncoder& enc, const std::uint8_t* item) override;

    // Symbols of the multiplier model: multipliers 1..kMulti-1 code themselves, kMulti
    // and below-kMultiMinus ones saturate; then "unchanged", "full time", and 3 switches.
    static constexpr int kMulti = 500;
    static constexpr int kMultiMinus = -10;
    static constexpr int kMultiUnchanged = kMulti - kMultiMinus + 1;
    static constexpr int kMultiCodeFull = kMulti - kMultiMinus + 2;
    static constexpr int kMultiTotal = kMulti - kMultiMinus + 6;

private:
    // A new sequence: the high half against the current sequence's, the low half raw.
    void DecodeFull(ArithmeticDecoder& dec);
    void EncodeFull(ArithmeticEncoder& enc, std::uint64_t time);
    // A multiplier symbol's corrector and the difference it gives.
    void CountExtreme(std::int32_t diff);

    unsigned last_ = 0, next_ = 0;
    std::array<std::uint64_t, 4> lastTime_{};
    std::array<std::int32_t, 4> lastDiff_{};
    std::array<int, 4> extremeCount_{};
    SymbolModel multi_{kMultiTotal};
    SymbolModel zeroDiff_{6};
    IntegerCompressor time_{32, 9};
};

}  // namespace lucent::io::laz
