#include "lucent/io/laz/IntegerCompressor.h"

#include <limits>

#include "lucent/core/Check.h"

namespace lucent::io::laz {

IntegerCompressor::IntegerCompressor(unsigned bits, unsigned contexts, unsigned bitsHigh, std::uint32_t range)
    : bits_(bits), bitsHigh_(bitsHigh) {
    LUCENT_CHECK(contexts >= 1 && bitsHigh >= 1 && bitsHigh <= 11);
    if (range != 0) {
        // Enough bits for the range, one fewer when it is a power of two.
        corrRange_ = range;
        for (std::uint32_t r = range; r != 0; r >>= 1) ++corrBits_;
        if (corrRange_ == (1u << (corrBits_ - 1))) --corrBits_;
        corrMin_ = -std::int32_t(corrRange_ / 2);
        corrMax_ = std::int32_t(std::uint32_t(corrMin_) + corrRange_ - 1);
    } else if (bits != 0 && bits < 32) {
        corrBits_ = bits;
        corrRange_ = 1u << bits;
        corrMin_ = -std::int32_t(corrRange_ / 2);
        corrMax_ = std::int32_t(std::uint32_t(corrMin_) + corrRange_ - 1);
    } else {
        corrBits_ = 32;
        corrRange_ = 0;
        corrMin_ = std::numeric_limits<std::int32_t>::min();
        corrMax_ = std::numeric_limits<std::int32_t>::max();
    }
    magnitude_.assign(contexts, SymbolModel(corrBits_ + 1));
    corrector_.reserve(corrBits_ + 1);
    corrector_.emplace_back(2);  // index 0 is the bit model bit0_; a placeholder keeps k as the index
    for (unsigned k = 1; k <= corrBits_; ++k) corrector_.emplace_back(1u << (k <= bitsHigh ? k : bitsHigh));
}

void IntegerCompressor::Init() {
    for (auto& m : magnitude_) m.Init();
    bit0_.Init();
    for (std::size_t k = 1; k < corrector_.size(); ++k) corrector_[k].Init();
    k_ = 0;
}

}  // namespace lucent::io::laz
