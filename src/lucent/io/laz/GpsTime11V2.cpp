#include "lucent/io/laz/GpsTime11V2.h"

#include <cstring>
#include <limits>

#include "lucent/io/ByteReader.h"

namespace lucent::io::laz {
namespace {

// multiplier * difference with the 32-bit wrap-around LASzip's int arithmetic has.
inline std::int32_t Times(std::int32_t multiplier, std::int32_t diff) {
    return std::int32_t(std::uint32_t(multiplier) * std::uint32_t(diff));
}

// A difference that fits 32 bits, or nothing.
inline bool Fits32(std::uint64_t a, std::uint64_t b, std::int32_t& diff) {
    const auto d = std::int64_t(a - b);
    diff = std::int32_t(d);
    return d == std::int64_t(diff);
}

// Rounds half away from zero; out of int range gives INT_MIN, as the x86 conversion in
// LASzip's encoder does, so that we write the same bytes it writes.
inline std::int32_t Quantize(float f) {
    const float r = f >= 0 ? f + 0.5f : f - 0.5f;
    if (!(r > -2147483648.0f && r < 2147483648.0f)) return std::numeric_limits<std::int32_t>::min();
    return std::int32_t(r);
}

}  // namespace

void GpsTime11V2::Init(const std::uint8_t* first) {
    last_ = next_ = 0;
    lastDiff_.fill(0);
    extremeCount_.fill(0);
    multi_.Init();
    zeroDiff_.Init();
    time_.Init();
    lastTime_ = {Load<std::uint64_t>(first), 0, 0, 0};
}

void GpsTime11V2::CountExtreme(std::int32_t diff) {
    // A fourth extreme multiplier in a row: the difference itself has changed.
    if (++extremeCount_[last_] > 3) {
        lastDiff_[last_] = diff;
        extremeCount_[last_] = 0;
    }
}

void GpsTime11V2::DecodeFull(ArithmeticDecoder& dec) {
    next_ = (next_ + 1) & 3;
    const auto high = std::uint32_t(time_.Decompress(dec, std::int32_t(lastTime_[last_] >> 32), 8));
    lastTime_[next_] = (std::uint64_t(high) << 32) | dec.ReadInt();
    last_ = next_;
    lastDiff_[last_] = 0;
    extremeCount_[last_] = 0;
}

void GpsTime11V2::EncodeFull(ArithmeticEncoder& enc, std::uint64_t time) {
    time_.Compress(enc, std::int32_t(lastTime_[last_] >> 32), std::int32_t(time >> 32), 8);
    enc.WriteInt(std::uint32_t(time));
    next_ = (next_ + 1) & 3;
    last_ = next_;
    lastDiff_[last_] = 0;
    extremeCount_[last_] = 0;
    lastTime_[last_] = time;
}

void GpsTime11V2::Decode(ArithmeticDecoder& dec, std::uint8_t* item) {
    // A sequence switch is followed by the time itself; a writer switches at most once
    // per point, so more than three switches in a row is a corrupt stream.
    for (int hop = 0;; ++hop) {
        if (hop > 3) {
            dec.MarkFailed();
            break;
        }
        if (lastDiff_[last_] == 0) {
            const auto symbol = int(dec.DecodeSymbol(zeroDiff_));
            if (symbol == 1) {
                const std::int32_t diff = time_.Decompress(dec, 0, 0);
                lastDiff_[last_] = diff;
                lastTime_[last_] += std::uint64_t(std::int64_t(diff));
                extremeCount_[last_] = 0;
            } else if (symbol == 2) {
                DecodeFull(dec);
            } else if (symbol > 2) {
                last_ = (last_ + unsigned(symbol) - 2) & 3;
                continue;
            }
            break;
        }
        const auto symbol = int(dec.DecodeSymbol(multi_));
        if (symbol == 1) {
            lastTime_[last_] += std::uint64_t(std::int64_t(time_.Decompress(dec, lastDiff_[last_], 1)));
            extremeCount_[last_] = 0;
        } else if (symbol < kMultiUnchanged) {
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
        } else if (symbol > kMultiCodeFull) {
            last_ = (last_ + unsigned(symbol - kMultiCodeFull)) & 3;
            continue;
        }
        break;
    }
    std::memcpy(item, &lastTime_[last_], 8);
}

void GpsTime11V2::Encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
    const std::uint64_t time = Load<std::uint64_t>(item);
    for (;;) {
        std::int32_t diff;
        if (lastDiff_[last_] == 0) {
            if (time == lastTime_[last_]) {
                enc.EncodeSymbol(zeroDiff_, 0);
            } else if (Fits32(time, lastTime_[last_], diff)) {
                enc.EncodeSymbol(zeroDiff_, 1);
                time_.Compress(enc, 0, diff, 0);
                lastDiff_[last_] = diff;
                extremeCount_[last_] = 0;
                lastTime_[last_] = time;
            } else {
                for (unsigned i = 1; i < 4; ++i) {
                    std::int32_t other;
                    if (Fits32(time, lastTime_[(last_ + i) & 3], other)) {
                        enc.EncodeSymbol(zeroDiff_, i + 2);  // belongs to another sequence
                        last_ = (last_ + i) & 3;
                        goto again;
                    }
                }
                enc.EncodeSymbol(zeroDiff_, 2);
                EncodeFull(enc, time);
            }
            return;
        }
        if (time == lastTime_[last_]) {
            enc.EncodeSymbol(multi_, kMultiUnchanged);
        } else if (Fits32(time, lastTime_[last_], diff)) {
            const std::int32_t multi = Quantize(float(diff) / float(lastDiff_[last_]));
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
                    enc.EncodeSymbol(multi_, kMulti - kMultiMinus);
                    time_.Compress(enc, Times(kMultiMinus, lastDiff_[last_]), diff, 6);
                    CountExtreme(diff);
                }
            } else {
                enc.EncodeSymbol(multi_, 0);
                time_.Compress(enc, 0, diff, 7);
                CountExtreme(diff);
            }
            lastTime_[last_] = time;
        } else {
            for (unsigned i = 1; i < 4; ++i) {
                std::int32_t other;
                if (Fits32(time, lastTime_[(last_ + i) & 3], other)) {
                    enc.EncodeSymbol(multi_, std::uint32_t(kMultiCodeFull) + i);
                    last_ = (last_ + i) & 3;
                    goto again;
                }
            }
            enc.EncodeSymbol(multi_, kMultiCodeFull);
            EncodeFull(enc, time);
        }
        return;
    again:;
    }
}

}  // namespace lucent::io::laz
