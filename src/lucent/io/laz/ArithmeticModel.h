#pragma once
// The adaptive probability models of LAZ's range coder (Amir Said's FastAC as LASzip
// adapted it). A model is a frequency table that the encoder and the decoder update in
// lockstep: after every `update cycle` symbols the cumulative distribution is recomputed
// from the counts, and the cycle grows by 5/4 up to a cap, so early symbols adapt fast
// and later ones cost little. Every constant here is part of the file format: a LAZ
// stream decodes only if both sides recompute identical distributions at identical times.
//
// A SymbolModel of n symbols takes (2n + table) * 2 bytes, the table 2n slots (at least
// 8; a 256-symbol model ~2 KB). 16-bit entries, since the models of one item's fields
// (a few hundred KB at 32 bits) are read on every symbol and should stay in cache:
// distributions are 15-bit fractions (at most 2^15), symbols below 2048, and a count
// stays below 2^15 plus one update cycle (< 2^15 + 8 x 2054), inside 16 bits.
// Not thread safe; one model belongs to one chunk's coder at a time.
#include <cstdint>
#include <vector>

namespace lucent::io::laz {

// Probabilities are 15-bit (symbols) and 13-bit (bits) fractions of the coder's length.
constexpr unsigned kSymbolLengthShift = 15;
constexpr std::uint32_t kSymbolMaxCount = 1u << kSymbolLengthShift;
constexpr unsigned kBitLengthShift = 13;
constexpr std::uint32_t kBitMaxCount = 1u << kBitLengthShift;

// An alphabet of 2..2048 symbols. The decoder's lookup table narrows the search for a
// symbol to a few entries; the encoder ignores it.
class SymbolModel {
public:
    explicit SymbolModel(std::uint32_t symbols);

    // Back to equal counts, as at the start of every chunk.
    void Init();

    std::uint32_t Symbols() const { return symbols_; }

    // Called by the coders after each symbol.
    void Count(std::uint32_t symbol) {
        ++counts_[symbol];
        if (--untilUpdate_ == 0) Update();
    }

    // The cumulative distribution: distribution_[s] is the start of symbol s's interval,
    // a 15-bit fraction; the interval of the last symbol ends at 1 (the two extra
    // entries distribution_[symbols] and [symbols + 1] are 2^15).
    std::vector<std::uint16_t> distribution_;
    // decoderTable_[t]: the first symbol whose interval may contain a value whose top
    // bits are t (tableShift_ bits dropped); tableSize_ + 2 entries.
    std::vector<std::uint16_t> decoderTable_;
    std::uint32_t tableShift_ = 0, tableSize_ = 0;
    std::uint32_t lastSymbol_ = 0;

private:
    void Update();

    std::uint32_t symbols_;
    std::vector<std::uint16_t> counts_;
    std::uint32_t totalCount_ = 0, updateCycle_ = 0, untilUpdate_ = 0;
};

// A binary alphabet.
class BitModel {
public:
    BitModel() { Init(); }
    void Init() {
        bit0Count_ = 1;
        bitCount_ = 2;
        bit0Probability_ = 1u << (kBitLengthShift - 1);
        updateCycle_ = untilUpdate_ = 4;
    }
    void Count(std::uint32_t bit) {
        if (bit == 0) ++bit0Count_;
        if (--untilUpdate_ == 0) Update();
    }
    std::uint32_t bit0Probability_ = 0;  // a 13-bit fraction

private:
    void Update();

    std::uint32_t bit0Count_ = 0, bitCount_ = 0, updateCycle_ = 0, untilUpdate_ = 0;
};

}  // namespace lucent::io::laz
