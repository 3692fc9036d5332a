#include "lucent/io/laz/ArithmeticModel.h"

#include <algorithm>

#include "lucent/core/Check.h"

namespace lucent::io::laz {

SymbolModel::SymbolModel(std::uint32_t symbols) : symbols_(symbols) {
    LUCENT_CHECK(symbols >= 2 && symbols <= (1u << 11));
    lastSymbol_ = symbols - 1;
    // Two entries past the last symbol, so that the decoder can read a symbol's end, and
    // the end of the symbol after it, without testing whether it is the last (it then
    // takes the full length instead).
    distribution_.assign(symbols + 2, kSymbolMaxCount);
    counts_.resize(symbols);
    // Two table slots per symbol (the smallest power of two >= 2 x symbols, at least 8):
    // the slot then mostly names the symbol, sparing the bisection's mispredicted
    // branches. LASzip uses a quarter slot per symbol and bisects small alphabets; any
    // size decodes the same symbols, and a table for every alphabet keeps the decoder
    // to one path.
    std::uint32_t tableBits = 3;
    while (symbols > (1u << (tableBits - 1))) ++tableBits;
    tableSize_ = 1u << tableBits;
    tableShift_ = kSymbolLengthShift - tableBits;
    decoderTable_.resize(tableSize_ + 2);
    Init();
}

void SymbolModel::Init() {
    for (auto& c : counts_) c = 1;
    totalCount_ = 0;
    updateCycle_ = symbols_;
    Update();
    untilUpdate_ = updateCycle_ = (symbols_ + 6) >> 1;
}

void SymbolModel::Update() {
    // Halve the counts (rounding up, so none reaches zero) when the total would pass 2^15.
    if ((totalCount_ += updateCycle_) > kSymbolMaxCount) {
        totalCount_ = 0;
        for (auto& c : counts_) totalCount_ += (c = std::uint16_t((c + 1) >> 1));
    }
    const std::uint32_t scale = 0x80000000u / totalCount_;
    // decoderTable_[t] for t >= 1 is one less than the number of symbols whose interval
    // starts in a slot below t. Counted by a histogram of start slots (shifted up one)
    // and a running sum, rather than by filling each symbol's slots in turn, whose loop
    // runs a random number of times per symbol and so mispredicts.
    std::uint16_t* table = decoderTable_.data();
    std::fill(decoderTable_.begin(), decoderTable_.end(), std::uint16_t(0));
    std::uint32_t sum = 0;
    for (std::uint32_t k = 0; k < symbols_; ++k) {
        const std::uint32_t start = (scale * sum) >> (31 - kSymbolLengthShift);
        distribution_[k] = std::uint16_t(start);
        sum += counts_[k];
        ++table[(start >> tableShift_) + 1];
    }
    std::uint32_t below = 0;
    for (std::uint32_t t = 1; t <= tableSize_ + 1; ++t) {
        below += table[t];
        table[t] = std::uint16_t(below - 1);
    }
    updateCycle_ = (5 * updateCycle_) >> 2;
    const std::uint32_t maxCycle = (symbols_ + 6) << 3;
    if (updateCycle_ > maxCycle) updateCycle_ = maxCycle;
    untilUpdate_ = updateCycle_;
}

void BitModel::Update() {
    if ((bitCount_ += updateCycle_) > kBitMaxCount) {
        bitCount_ = (bitCount_ + 1) >> 1;
        bit0Count_ = (bit0Count_ + 1) >> 1;
        if (bit0Count_ == bitCount_) ++bitCount_;
    }
    const std::uint32_t scale = 0x80000000u / bitCount_;
    bit0Probability_ = (bit0Count_ * scale) >> (31 - kBitLengthShift);
    updateCycle_ = (5 * updateCycle_) >> 2;
    if (updateCycle_ > 64) updateCycle_ = 64;
    untilUpdate_ = updateCycle_;
}

}  // namespace lucent::io::laz
