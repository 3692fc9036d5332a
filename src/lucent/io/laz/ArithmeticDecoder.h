#pragma once
// The range decoder of LAZ (32-bit base and length, byte-wise renormalisation), over any
// byte span: a pointwise chunk after its raw first point, one layer of a layered chunk,
// a chunk table. Inline, since every field of every point passes through it.
//
// Hostile input cannot make it misbehave: bytes past the span read as zero (LASzip
// encoders end each stream with the zeros the decoder will read ahead), a value outside
// the model's range is clamped and sets Failed(), and every loop is bounded. A caller
// checks Failed() and Overrun() once per chunk, not per symbol.
//
// Not thread safe; one decoder per chunk being decoded.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "lucent/io/laz/ArithmeticModel.h"

namespace lucent::io::laz {

class ArithmeticDecoder {
public:
    ArithmeticDecoder() = default;
    // Starts decoding at the first byte of `bytes` (reads the first four).
    explicit ArithmeticDecoder(std::span<const std::uint8_t> bytes) { Start(bytes); }

    void Start(std::span<const std::uint8_t> bytes) {
        bytes_ = bytes;
        at_ = 0;
        failed_ = false;
        length_ = kMaxLength;
        value_ = std::uint32_t(NextByte()) << 24;
        value_ |= std::uint32_t(NextByte()) << 16;
        value_ |= std::uint32_t(NextByte()) << 8;
        value_ |= std::uint32_t(NextByte());
    }

    std::uint32_t DecodeBit(BitModel& m) {
        const std::uint32_t x = m.bit0Probability_ * (length_ >> kBitLengthShift);
        const std::uint32_t bit = value_ >= x;
        if (bit == 0) {
            length_ = x;
        } else {
            value_ -= x;
            length_ -= x;
        }
        Renormalise();
        m.Count(bit);
        return bit;
    }

    std::uint32_t DecodeSymbol(SymbolModel& m) {
        const std::uint16_t* dist = m.distribution_.data();
        const std::uint16_t* table = m.decoderTable_.data();
        const std::uint32_t full = length_;
        length_ >>= kSymbolLengthShift;
        const std::uint32_t dv = value_ / length_;
        // dv may pass 2^15 by up to 2^15 / 2^9 (length's remainder below the shift):
        // that is the last symbol, which the table's last slots name. Far beyond, the
        // value has left the interval: a corrupt stream.
        std::uint32_t t = dv >> m.tableShift_;
        if (t > m.tableSize_) [[unlikely]] {
            if (dv >= (2u << kSymbolLengthShift)) failed_ = true;
            t = m.tableSize_;
        }
        // The symbol lies in [table[t], table[t + 1]]. Mostly one or two candidates
        // (a slot is half a symbol wide on average): then one step, without a branch,
        // since which of two it is is as random as the symbol. Wider slots, where rare
        // symbols crowd together, are bisected.
        std::uint32_t symbol = table[t];
        const std::uint32_t last = table[t + 1];
        std::uint32_t start, end;
        if (last > symbol + 1) [[unlikely]] {
            std::uint32_t n = last + 1;
            while (n > symbol + 1) {
                const std::uint32_t k = (symbol + n) >> 1;
                if (dist[k] > dv) n = k; else symbol = k;
            }
            start = dist[symbol];
            end = dist[symbol + 1];
        } else {
            // dist has two entries past the last symbol, so all three loads are in
            // bounds; the step is taken only when there are two candidates.
            const std::uint32_t d0 = dist[symbol], d1 = dist[symbol + 1], d2 = dist[symbol + 2];
            const std::uint32_t second = std::uint32_t(symbol < last) & std::uint32_t(d1 <= dv);
            const std::uint32_t mask = 0u - second;  // masks, so the compiler keeps no branch
            symbol += second;
            start = d0 ^ ((d0 ^ d1) & mask);
            end = d1 ^ ((d1 ^ d2) & mask);
        }
        // The last symbol's interval ends at the full length (dist's entry past the last
        // symbol lets both ends be read and one picked).
        const std::uint32_t x = start * length_;
        end *= length_;
        const std::uint32_t y = symbol == m.lastSymbol_ ? full : end;
        value_ -= x;
        length_ = y - x;
        Renormalise();
        m.Count(symbol);
        return symbol;
    }

    // `bits` (1..32) equiprobable bits; more than 19 are read as 16 + the rest.
    std::uint32_t ReadBits(unsigned bits) {
        if (bits > 19) {
            const std::uint32_t low = ReadShort();
            return (ReadBits(bits - 16) << 16) | low;
        }
        return ReadRaw(bits);
    }
    std::uint8_t ReadByte() { return std::uint8_t(ReadRaw(8)); }
    std::uint16_t ReadShort() { return std::uint16_t(ReadRaw(16)); }
    std::uint32_t ReadInt() {
        const std::uint32_t low = ReadShort();
        return (std::uint32_t(ReadShort()) << 16) | low;
    }
    std::uint64_t ReadInt64() {
        const std::uint64_t low = ReadInt();
        return (std::uint64_t(ReadInt()) << 32) | low;
    }

    // True once a symbol fell outside its model: the stream is corrupt. Items that find
    // an impossible sequence of symbols mark it too.
    bool Failed() const { return failed_; }
    void MarkFailed() { failed_ = true; }
    // Bytes taken from the span so far, including the four read ahead. After the last
    // symbol of a LASzip-written stream this is the stream's length.
    std::size_t BytesConsumed() const { return at_; }
    // True when the decoder has read more than the four bytes of look-ahead past the end
    // of its span: the stream was cut short.
    bool Overrun() const { return at_ > bytes_.size() + 4; }

private:
    static constexpr std::uint32_t kMinLength = 0x01000000u;
    static constexpr std::uint32_t kMaxLength = 0xFFFFFFFFu;

    std::uint8_t NextByte() {
        const std::size_t i = at_++;
        return i < bytes_.size() ? bytes_[i] : std::uint8_t(0);
    }
    // Shifts in whole bytes until the length is at least 2^24 again (0 to 3 bytes),
    // without a branch on how many: whether a symbol needs renormalising is as random
    // as the symbol, and a mispredicted branch costs more than these few operations.
    void Renormalise() {
        const unsigned shift = unsigned(__builtin_clz(length_)) & ~7u;  // length_ is never 0
        value_ = std::uint32_t(((std::uint64_t(value_) << 32) | NextFour()) >> (32 - shift));
        length_ <<= shift;
        at_ += shift >> 3;
    }
    // The four bytes from at_ as a big-endian number, zeros past the span.
    std::uint32_t NextFour() const {
        if (at_ + 4 <= bytes_.size()) [[likely]] {
            std::uint32_t v;
            std::memcpy(&v, bytes_.data() + at_, 4);
            return __builtin_bswap32(v);
        }
        std::uint32_t v = 0;
        for (std::size_t i = at_; i < at_ + 4; ++i) v = (v << 8) | (i < bytes_.size() ? bytes_[i] : 0u);
        return v;
    }
    std::uint32_t ReadRaw(unsigned bits) {
        std::uint32_t v = value_ / (length_ >>= bits);
        value_ -= length_ * v;
        Renormalise();
        if (v >> bits) {
            failed_ = true;
            v &= (1u << bits) - 1;
        }
        return v;
    }

    std::span<const std::uint8_t> bytes_;
    std::size_t at_ = 0;
    std::uint32_t value_ = 0, length_ = kMaxLength;
    bool failed_ = false;
};

}  // namespace lucent::io::laz
