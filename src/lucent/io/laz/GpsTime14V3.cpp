#include "lucent/io/laz/GpsTime14V3.h"

#include <limits>

namespace lucent::io::laz {
namespace {

// multiplier * difference, wrapping at 32 bits as LASzip's int arithmetic does.
inline std::int32_t Times(int multiplier, std::int32_t diff) {
    return std::int32_t(std::uint32_t(multiplier) * std::uint32_t(diff));
}

// a - b when it fits 32 bits.
inline bool Difference32(std::uint64_t a, std::uint64_t b, std::int32_t& diff) {
    const auto d = std::int64_t(a - b);
    diff = std::int32_t(d);
    return d == std::int64_t(diff);
}

// Rounds half away from zero; beyond the int range gives INT_MIN, as the x86 conversion
// in LASzip's encoder does, so the same multiplier (and bytes) come out.
inline int Quantize(float f) {
    const float r = f >= 0 ? f + 0.5f : f - 0.5f;
    if (!(r > -2147483648.0f && r < 2147483648.0f)) return std::numeric_limits<int>::min();
    return int(r);
}

}  // namespace

void GpsTime14V3::Init(std::uint64_t first) {
    last_ = next_ = 0;
    lastTime_ = {first, 0, 0, 0};
    lastDiff_.fill(0);
    extremeCount_.fill(0);
    multi_.Init();
    zeroDiff_.Init();
    time_.Init();
}

void GpsTime14V3::CountExtreme(std::int32_t diff) {
    // A fourth saturated multiplier in a row: the spacing itself has changed.
    if (++extremeCount_[last_] > 3) {
        lastDiff_[last_] = diff;
        extremeCount_[last_] = 0;
    }
}

void GpsTime14V3::DecodeFull(ArithmeticDecoder& dec) {
    next_ = (next_ + 1) & 3;
    const auto high = std::uint32_t(time_.Decompress(dec, std::int32_t(lastTime_[last_] >> 32), 8));
    lastTime_[next_] = (std::uint64_t(high) << 32) | dec.ReadInt();
    last_ = next_;
    lastDiff_[last_] = 0;
    extremeCount_[last_] = 0;
}

std::uint64_t GpsTime14V3::Decode(ArithmeticDecoder& dec) {
    // A switch is followed by the time in the other sequence; an encoder switches at most
    // once per point, so a second switch is a corrupt stream.
    for (int hop = 0;; ++hop) {
        if (hop > 1) {
            dec.MarkFailed();
            return lastTime_[last_];
        }
        if (lastDiff_[last_] == 0) {
            const int symbol = int(dec.DecodeSymbol(zeroDiff_));
            if (symbol == 0) {
                const std::int32_t diff = time_.Decompress(dec, 0, 0);
                lastDiff_[last_] = diff;
                lastTime_[last_] += std::uint64_t(std::int64_t(diff));
                extremeCount_[last_] = 0;
            } else if (symbol == 1) {
                DecodeFull(dec);
            } else {
                last_ = (last_ + unsigned(symbol) - 1) & 3;
                continue;
            }
            return lastTime_[last_];
        }
        const int symbol = int(dec.DecodeSymbol(multi_));
        if (symbol == 1) {
            lastTime_[last_] += std::uint64_t(std::int64_t(time_.Decompress(dec, lastDiff_[last_], 1)));
            extremeCount_[last_] = 0;
        } else if (symbol < kMultiCodeFull) {
            std::int32_t diff;
            if (symbol == 0) {
                diff = time_.Decompress(dec, 0, 7);
                CountExtreme(diff);
            } else if (symbol < kMulti) {
                diff = time_.Decompress(dec, Times(symbol, lastDiff_[last_]), symbol < 10 ? 2 : 3);
            } else if (symbol == kMulti) {
                diff = time_.Decompress(dec, Times(kMulti, lastDiff_[last_]), 4);
                CountExtreme(diff);
            } else {
                const int multiplier = kMulti - symbol;
                if (multiplier > kMultiMinus) {
                    diff = time_.Decompress(dec, Times(multiplier, lastDiff_[last_]), 5);
                } else {
                    diff = time_.Decompress(dec, Times(kMultiMinus, lastDiff_[last_]), 6);
                    CountExtreme(diff);
                }
            }
            lastTime_[last_] += std::uint64_t(std::int64_t(diff));
        } else if (symbol == kMultiCodeFull) {
            DecodeFull(dec);
        } else {
            last_ = (last_ + unsigned(symbol - kMultiCodeFull)) & 3;
            continue;
        }
        return lastTime_[last_];
    }
}

void GpsTime14V3::EncodeFull(ArithmeticEncoder& enc, std::uint64_t time) {
    time_.Compress(enc, std::int32_t(lastTime_[last_] >> 32), std::int32_t(time >> 32), 8);
    enc.WriteInt(std::uint32_t(time));
    next_ = (next_ + 1) & 3;
    last_ = next_;
    lastDiff_[last_] = 0;
    extremeCount_[last_] = 0;
}

void GpsTime14V3::Encode(ArithmeticEncoder& enc, std::uint64_t time) {
    std::int32_t diff;
    const bool fits = Difference32(time, lastTime_[last_], diff);
    if (!fits) {
        // Maybe it continues another sequence: switch to it and code it there.
        for (unsigned i = 1; i < 4; ++i) {
            std::int32_t other;
            if (Difference32(time, lastTime_[(last_ + i) & 3], other)) {
                enc.EncodeSymbol(lastDiff_[last_] == 0 ? zeroDiff_ : multi_,
                                 lastDiff_[last_] == 0 ? i + 1 : std::uint32_t(kMultiCodeFull) + i);
                last_ = (last_ + i) & 3;
                Encode(enc, time);
                return;
            }
        }
        enc.EncodeSymbol(lastDiff_[last_] == 0 ? zeroDiff_ : multi_, lastDiff_[last_] == 0 ? 1 : kMultiCodeFull);
        EncodeFull(enc, time);
        lastTime_[last_] = time;
        return;
    }
    if (lastDiff_[last_] == 0) {
        enc.EncodeSymbol(zeroDiff_, 0);
        time_.Compress(enc, 0, diff, 0);
        lastDiff_[last_] = diff;
        extremeCount_[last_] = 0;
        lastTime_[last_] = time;
        return;
    }
    const int multi = Quantize(float(diff) / float(lastDiff_[last_]));
    if (multi == 1) {
        enc.EncodeSymbol(multi_, 1);
        time_.Compress(enc, lastDiff_[last_], diff, 1);
        extremeCount_[last_] = 0;
    } else if (multi > 0) {
        if (multi < kMulti) {
            enc.EncodeSymbol(multi_, std::uint32_t(multi));
            time_.Compress(enc, Times(multi, lastDiff_[last_]), diff, multi < 10 ? 2 : 3);
        } else {
            enc.EncodeSymbol(multi_, kMulti);
            time_.Compress(enc, Times(kMulti, lastDiff_[last_]), diff, 4);
            CountExtreme(diff);
        }
    } else if (multi < 0) {
        if (multi > kMultiMinus) {
            enc.EncodeSymbol(multi_, std::uint32_t(kMulti - multi));
            time_.Compress(enc, Times(multi, lastDiff_[last_]), diff, 5);
        } else {
            enc.EncodeSymbol(multi_, std::uint32_t(kMulti - kMultiMinus));
            time_.Compress(enc, Times(kMultiMinus, lastDiff_[last_]), diff, 6);
            CountExtreme(diff);
        }
    } else {
        enc.EncodeSymbol(multi_, 0);
        time_.Compress(enc, 0, diff, 7);
        CountExtreme(diff);
    }
    lastTime_[last_] = time;
}

}  // namespace lucent::io::laz
