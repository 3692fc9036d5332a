#include "lucent/io/laz/GpsTimeCoder.h"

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

GpsTimeCoder::GpsTimeCoder(bool codesUnchanged)
    : unchanged_(codesUnchanged ? 1 : 0),
      multi_(std::uint32_t(kFirstSpecial + unchanged_ + 4)),
      zeroDiff_(std::uint32_t(unchanged_ + 5)) {}

void GpsTimeCoder::Init(std::uint64_t first) {
    last_ = next_ = 0;
    lastTime_ = {first, 0, 0, 0};
    lastDiff_.fill(0);
    extremeCount_.fill(0);
    multi_.Init();
    zeroDiff_.Init();
    time_.Init();
}

void GpsTimeCoder::CountExtreme(std::int32_t diff) {
    // A fourth saturated multiplier in a row: the spacing itself has changed.
    if (++extremeCount_[last_] > 3) {
        lastDiff_[last_] = diff;
        extremeCount_[last_] = 0;
    }
}

void GpsTimeCoder::DecodeFull(ArithmeticDecoder& dec) {
    next_ = (next_ + 1) & 3;
    const auto high = std::uint32_t(time_.Decompress(dec, std::int32_t(lastTime_[last_] >> 32), 8));
    lastTime_[next_] = (std::uint64_t(high) << 32) | dec.ReadInt();
    last_ = next_;
    lastDiff_[last_] = 0;
    extremeCount_[last_] = 0;
}

void GpsTimeCoder::EncodeFull(ArithmeticEncoder& enc, std::uint64_t time) {
    time_.Compress(enc, std::int32_t(lastTime_[last_] >> 32), std::int32_t(time >> 32), 8);
    enc.WriteInt(std::uint32_t(time));
    next_ = (next_ + 1) & 3;
    last_ = next_;
    lastDiff_[last_] = 0;
    extremeCount_[last_] = 0;
    lastTime_[last_] = time;
}

std::int32_t GpsTimeCoder::DecodeMultiplied(ArithmeticDecoder& dec, int symbol) {
    const std::int32_t last = lastDiff_[last_];
    if (symbol == 1) {
        extremeCount_[last_] = 0;
        return time_.Decompress(dec, last, 1);
    }
    if (symbol == 0) {
        const std::int32_t diff = time_.Decompress(dec, 0, 7);
        CountExtreme(diff);
        return diff;
    }
    if (symbol < kMulti) return time_.Decompress(dec, Times(symbol, last), symbol < 10 ? 2 : 3);
    if (symbol == kMulti) {
        const std::int32_t diff = time_.Decompress(dec, Times(kMulti, last), 4);
        CountExtreme(diff);
        return diff;
    }
    const int multiplier = kMulti - symbol;
    if (multiplier > kMultiMinus) return time_.Decompress(dec, Times(multiplier, last), 5);
    const std::int32_t diff = time_.Decompress(dec, Times(kMultiMinus, last), 6);
    CountExtreme(diff);
    return diff;
}

void GpsTimeCoder::EncodeMultiplied(ArithmeticEncoder& enc, std::int32_t diff) {
    const std::int32_t last = lastDiff_[last_];
    const int multi = Quantize(float(diff) / float(last));
    if (multi == 1) {
        enc.EncodeSymbol(multi_, 1);
        time_.Compress(enc, last, diff, 1);
        extremeCount_[last_] = 0;
    } else if (multi > 0 && multi < kMulti) {
        enc.EncodeSymbol(multi_, std::uint32_t(multi));
        time_.Compress(enc, Times(multi, last), diff, multi < 10 ? 2 : 3);
    } else if (multi >= kMulti) {
        enc.EncodeSymbol(multi_, kMulti);
        time_.Compress(enc, Times(kMulti, last), diff, 4);
        CountExtreme(diff);
    } else if (multi < 0 && multi > kMultiMinus) {
        enc.EncodeSymbol(multi_, std::uint32_t(kMulti - multi));
        time_.Compress(enc, Times(multi, last), diff, 5);
    } else if (multi < 0) {
        enc.EncodeSymbol(multi_, std::uint32_t(kMulti - kMultiMinus));
        time_.Compress(enc, Times(kMultiMinus, last), diff, 6);
        CountExtreme(diff);
    } else {
        enc.EncodeSymbol(multi_, 0);
        time_.Compress(enc, 0, diff, 7);
        CountExtreme(diff);
    }
}

std::uint64_t GpsTimeCoder::Decode(ArithmeticDecoder& dec) {
    // A switch is followed by the time in the other sequence; a writer switches at most
    // once per time, so more switches in a row are a corrupt stream.
    for (int hop = 0; hop < 4; ++hop) {
        // After `unchanged_`: 0 a difference, 1 a full time, 2.. a switch.
        int special;
        if (lastDiff_[last_] == 0) {
            special = int(dec.DecodeSymbol(zeroDiff_)) - unchanged_;
            if (special == 0) {
                const std::int32_t diff = time_.Decompress(dec, 0, 0);
                lastDiff_[last_] = diff;
                lastTime_[last_] += std::uint64_t(std::int64_t(diff));
                extremeCount_[last_] = 0;
                return lastTime_[last_];
            }
            --special;  // now as after a multiplier: 0 full, 1.. switch
        } else {
            const int symbol = int(dec.DecodeSymbol(multi_));
            if (symbol < kFirstSpecial) {
                lastTime_[last_] += std::uint64_t(std::int64_t(DecodeMultiplied(dec, symbol)));
                return lastTime_[last_];
            }
            special = symbol - kFirstSpecial - unchanged_;
        }
        if (special < 0) return lastTime_[last_];  // unchanged
        if (special == 0) {
            DecodeFull(dec);
            return lastTime_[last_];
        }
        last_ = (last_ + unsigned(special)) & 3;
    }
    dec.MarkFailed();
    return lastTime_[last_];
}

void GpsTimeCoder::Encode(ArithmeticEncoder& enc, std::uint64_t time) {
    for (;;) {
        const bool zero = lastDiff_[last_] == 0;
        SymbolModel& model = zero ? zeroDiff_ : multi_;
        // The symbol of "unchanged"; "full" follows it, then the switches.
        const std::uint32_t special = zero ? 0u : std::uint32_t(kFirstSpecial);
        if (unchanged_ && time == lastTime_[last_]) {
            enc.EncodeSymbol(model, special);
            return;
        }
        std::int32_t diff;
        if (Difference32(time, lastTime_[last_], diff)) {
            if (zero) {
                enc.EncodeSymbol(zeroDiff_, std::uint32_t(unchanged_));
                time_.Compress(enc, 0, diff, 0);
                lastDiff_[last_] = diff;
                extremeCount_[last_] = 0;
            } else {
                EncodeMultiplied(enc, diff);
            }
            lastTime_[last_] = time;
            return;
        }
        // Maybe it continues another sequence: switch to it and code it there.
        const std::uint32_t full = special + std::uint32_t(unchanged_) + (zero ? 1u : 0u);
        unsigned other = 0;
        for (unsigned i = 1; i < 4 && other == 0; ++i)
            if (std::int32_t d; Difference32(time, lastTime_[(last_ + i) & 3], d)) other = i;
        if (other == 0) {
            enc.EncodeSymbol(model, full);
            EncodeFull(enc, time);
            return;
        }
        enc.EncodeSymbol(model, full + other);
        last_ = (last_ + other) & 3;
    }
}

}  // namespace lucent::io::laz
