#pragma once
// The range encoder matching ArithmeticDecoder, appending to a growable byte buffer the
// caller owns (one per pointwise chunk, one per layer of a layered chunk). A carry walks
// back over the bytes this encoder wrote; it never reaches bytes before them, since the
// coded interval stays inside [0, 2^32) of the first byte's scale.
//
// Done() writes the final bytes and the 2 or 3 zeros that LASzip appends, so that a
// decoder has read exactly the stream's length after its last symbol.
// Not thread safe; one encoder per chunk (or layer) being written.
#include <cstdint>
#include <vector>

#include "lucent/io/laz/ArithmeticModel.h"

namespace lucent::io::laz {

class ArithmeticEncoder {
public:
    // Appends to `out` (which must outlive the encoder); bytes already there stay.
    explicit ArithmeticEncoder(std::vector<std::uint8_t>& out) : out_(&out), start_(out.size()) {}

    void EncodeBit(BitModel& m, std::uint32_t bit) {
        const std::uint32_t x = m.bit0Probability_ * (length_ >> kBitLengthShift);
        if (bit == 0) {
            length_ = x;
        } else {
            Advance(x);
            length_ -= x;
        }
        if (length_ < kMinLength) Renormalise();
        m.Count(bit);
    }

    void EncodeSymbol(SymbolModel& m, std::uint32_t symbol) {
        const std::uint16_t* dist = m.distribution_.data();
        if (symbol == m.lastSymbol_) {
            const std::uint32_t x = dist[symbol] * (length_ >> kSymbolLengthShift);
            Advance(x);
            length_ -= x;
        } else {
            const std::uint32_t x = dist[symbol] * (length_ >>= kSymbolLengthShift);
            Advance(x);
            length_ = dist[symbol + 1] * length_ - x;
        }
        if (length_ < kMinLength) Renormalise();
        m.Count(symbol);
    }

    // The low `bits` (1..32) of `value` as equiprobable bits; over 19 go as 16 + the rest.
    void WriteBits(unsigned bits, std::uint32_t value) {
        if (bits > 19) {
            WriteShort(std::uint16_t(value & 0xFFFFu));
            value >>= 16;
            bits -= 16;
        }
        WriteRaw(bits, value);
    }
    void WriteByte(std::uint8_t v) { WriteRaw(8, v); }
    void WriteShort(std::uint16_t v) { WriteRaw(16, v); }
    void WriteInt(std::uint32_t v) {
        WriteShort(std::uint16_t(v & 0xFFFFu));
        WriteShort(std::uint16_t(v >> 16));
    }
    void WriteInt64(std::uint64_t v) {
        WriteInt(std::uint32_t(v));
        WriteInt(std::uint32_t(v >> 32));
    }

    // Flushes the interval; call once, after the last symbol.
    void Done() {
        bool anotherZero = true;
        if (length_ > 2 * kMinLength) {
            Advance(kMinLength);
            length_ = kMinLength >> 1;  // one more byte
        } else {
            Advance(kMinLength >> 1);
            length_ = kMinLength >> 9;  // two more bytes
            anotherZero = false;
        }
        Renormalise();
        out_->push_back(0);
        out_->push_back(0);
        if (anotherZero) out_->push_back(0);
    }

private:
    static constexpr std::uint32_t kMinLength = 0x01000000u;
    static constexpr std::uint32_t kMaxLength = 0xFFFFFFFFu;

    // base += x, carrying into the bytes already written when the sum wraps.
    void Advance(std::uint32_t x) {
        const std::uint32_t before = base_;
        base_ += x;
        if (base_ < before) PropagateCarry();
    }
    void PropagateCarry() {
        std::size_t i = out_->size();
        std::uint8_t* bytes = out_->data();
        while (i > start_ && bytes[i - 1] == 0xFF) bytes[--i] = 0;
        if (i > start_) ++bytes[i - 1];
    }
    void Renormalise() {
        do {
            out_->push_back(std::uint8_t(base_ >> 24));
            base_ <<= 8;
        } while ((length_ <<= 8) < kMinLength);
    }
    void WriteRaw(unsigned bits, std::uint32_t value) {
        Advance(value * (length_ >>= bits));
        if (length_ < kMinLength) Renormalise();
    }

    std::vector<std::uint8_t>* out_;
    std::size_t start_;
    std::uint32_t base_ = 0, length_ = kMaxLength;
};

}  // namespace lucent::io::laz
