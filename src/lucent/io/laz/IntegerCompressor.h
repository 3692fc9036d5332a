#pragma once
// LAZ's integer coder: a value is coded as its difference (the corrector) from a
// prediction. The corrector's magnitude class k (c in [-(2^k - 1), -(2^(k-1))] or
// [2^(k-1) + 1, 2^k], k = 0 for c in {0, 1}) goes through an adaptive model chosen by a
// caller's context; its position inside the class through a per-k model, of which only
// the top `bitsHigh` bits are modelled and the rest written raw.
//
// Wrap-around: with `bits` < 32 the value lives in [0, 2^bits) and correctors are folded
// into [-2^(bits-1), 2^(bits-1)); with 32 bits arithmetic wraps at 2^32 (unsigned here,
// so it is defined behaviour, bit-identical to LASzip's signed overflow in practice).
//
// One compressor serves encoding or decoding, not both at once. Models: contexts x
// (bits + 1) symbols plus the correctors, ~75 KB for a 32-bit coder. Not thread safe.
#include <cstdint>
#include <vector>

#include "lucent/io/laz/ArithmeticDecoder.h"
#include "lucent/io/laz/ArithmeticEncoder.h"
#include "lucent/io/laz/ArithmeticModel.h"

namespace lucent::io::laz {

class IntegerCompressor {
public:
    // `range`, when non-zero, replaces 2^bits as the value range (LASzip's fourth argument).
    explicit IntegerCompressor(unsigned bits = 16, unsigned contexts = 1, unsigned bitsHigh = 8, std::uint32_t range = 0);

    // Back to fresh models, as at the start of every chunk.
    void Init();

    void Compress(ArithmeticEncoder& enc, std::int32_t predicted, std::int32_t real, unsigned context) {
        std::int32_t c = std::int32_t(std::uint32_t(real) - std::uint32_t(predicted));
        if (c < corrMin_) c = std::int32_t(std::uint32_t(c) + corrRange_);
        else if (c > corrMax_) c = std::int32_t(std::uint32_t(c) - corrRange_);
        WriteCorrector(enc, c, magnitude_[context]);
    }

    std::int32_t Decompress(ArithmeticDecoder& dec, std::int32_t predicted, unsigned context) {
        // Folded back into [0, corrRange_) by masks: the sign of a coordinate's change is
        // random, and a branch on it mispredicts half the time. (corrRange_ is 0 for 32
        // bits: both masks then add and take nothing.)
        const std::uint32_t real = std::uint32_t(predicted) + std::uint32_t(ReadCorrector(dec, magnitude_[context]));
        const std::uint32_t negative = 0u - (real >> 31);
        const std::uint32_t over = ~negative & (0u - std::uint32_t(real >= corrRange_));
        return std::int32_t(real + (negative & corrRange_) - (over & corrRange_));
    }

    // The magnitude class k of the last corrector coded; the point items use it as a
    // context for the next field.
    unsigned K() const { return k_; }

private:
    void WriteCorrector(ArithmeticEncoder& enc, std::int32_t c, SymbolModel& magnitude) {
        // The smallest k with c in [-(2^k - 1), 2^k].
        std::uint32_t c1 = c <= 0 ? std::uint32_t(0) - std::uint32_t(c) : std::uint32_t(c) - 1;
        unsigned k = 0;
        while (c1) {
            c1 >>= 1;
            ++k;
        }
        k_ = k;
        enc.EncodeSymbol(magnitude, k);
        if (k == 0) {
            enc.EncodeBit(bit0_, std::uint32_t(c));
            return;
        }
        if (k >= 32) return;  // only corrMin_ has k = 32; the class alone identifies it
        // Into [0, 2^k): negatives from [-(2^k - 1), -2^(k-1)], positives from [2^(k-1) + 1, 2^k].
        std::uint32_t u = c < 0 ? std::uint32_t(c) + ((1u << k) - 1) : std::uint32_t(c) - 1;
        if (k <= bitsHigh_) {
            enc.EncodeSymbol(corrector_[k], u);
        } else {
            const unsigned low = k - bitsHigh_;
            enc.EncodeSymbol(corrector_[k], u >> low);
            enc.WriteBits(low, u & ((1u << low) - 1));
        }
    }

    std::int32_t ReadCorrector(ArithmeticDecoder& dec, SymbolModel& magnitude) {
        const unsigned k = dec.DecodeSymbol(magnitude);
        k_ = k;
        if (k == 0) return std::int32_t(dec.DecodeBit(bit0_));
        if (k >= 32) return corrMin_;
        std::uint32_t u;
        if (k <= bitsHigh_) {
            u = dec.DecodeSymbol(corrector_[k]);
        } else {
            const unsigned low = k - bitsHigh_;
            u = dec.DecodeSymbol(corrector_[k]) << low;
            u |= dec.ReadBits(low);
        }
        // u + 1 for the upper half, u - (2^k - 1) for the lower, by a mask (the sign is random).
        const std::uint32_t lower = 0u - std::uint32_t(u < (1u << (k - 1)));
        return std::int32_t(u + 1 - (lower & (1u << k)));
    }

    unsigned bits_, bitsHigh_, corrBits_ = 0;
    std::uint32_t corrRange_ = 0;
    std::int32_t corrMin_ = 0, corrMax_ = 0;
    unsigned k_ = 0;
    std::vector<SymbolModel> magnitude_;  // per context: the class k, corrBits_ + 1 symbols
    BitModel bit0_;                       // k = 0: c is 0 or 1
    std::vector<SymbolModel> corrector_;  // [k], k = 1..corrBits_ (index 0 unused)
};

}  // namespace lucent::io::laz
