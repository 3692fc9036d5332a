#include "lucent/io/laz/Point10V2.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include "lucent/io/ByteReader.h"

namespace lucent::io::laz {
namespace {

// The context (0..15) of a point with return number r of n returns, as the format
// defines it: 0..14 for the 15 proper pairs (n = 1..5, r = 1..n), the other pairs spread
// over the remaining values so that files numbering returns oddly still get contexts.
constexpr std::uint8_t kReturnContext[8][8] = {
    {15, 14, 13, 12, 11, 10, 9, 8}, {14, 0, 1, 3, 6, 10, 10, 9},     {13, 1, 2, 4, 7, 11, 11, 10},
    {12, 3, 4, 5, 8, 12, 12, 11},   {11, 6, 7, 8, 9, 13, 13, 12},    {10, 10, 11, 12, 13, 14, 14, 13},
    {9, 10, 11, 12, 13, 14, 15, 14}, {8, 9, 10, 11, 12, 13, 14, 15}};

// The height context: how far the return is from the last (0..7).
inline unsigned ReturnLevel(unsigned n, unsigned r) { return unsigned(std::abs(int(n) - int(r))); }

// Contexts of y and z from the magnitude class of the previous coordinate(s): even
// classes only, capped.
inline unsigned YContext(unsigned n, unsigned kx) { return (n == 1) + (kx < 20 ? (kx & ~1u) : 20); }
inline unsigned ZContext(unsigned n, unsigned kxy) { return (n == 1) + (kxy < 18 ? (kxy & ~1u) : 18); }

}  // namespace

// a where the mask is all ones, b where it is zero: a select the compiler cannot turn
// back into a branch.
inline std::int32_t Select(std::int32_t mask, std::int32_t a, std::int32_t b) { return b ^ ((a ^ b) & mask); }

void StreamingMedian5::Add(std::int32_t v) {
    // LASzip's insertion, computed without branches: which side of the median v falls on
    // is random, so branches here mispredict about every other point. The window stays
    // sorted. High mode: a value below the median shifts the window up (the largest
    // drops out); one at or above it replaces the largest and switches to low mode.
    // Low mode mirrors this.
    auto& a = values_;
    const std::int32_t a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3], a4 = a[4];
    const bool high = high_;
    const bool shift = (high & (v < a2)) | (!high & (a2 < v));  // v is on the side that shifts the window
    const std::int32_t h = -std::int32_t(high), s = -std::int32_t(shift);
    using std::max, std::min;
    a[0] = Select(h, Select(s, min(v, a0), a0), Select(s, a1, min(v, a1)));
    a[1] = Select(h, Select(s, min(max(v, a0), a1), a1), Select(s, a2, max(v, a1)));
    a[2] = Select(h, Select(s, max(v, a1), a2), Select(s, min(v, a3), a2));
    a[3] = Select(h, Select(s, a2, min(v, a3)), Select(s, max(min(v, a4), a3), a3));
    a[4] = Select(h, Select(s, a3, max(v, a3)), Select(s, max(v, a4), a4));
    high_ = high == shift;
}

Point10V2::Point10V2() = default;

SymbolModel& Point10V2::ByteModel(std::array<std::unique_ptr<SymbolModel>, 256>& models, std::uint8_t context) {
    if (!models[context]) models[context] = std::make_unique<SymbolModel>(256);
    return *models[context];
}

void Point10V2::Init(const std::uint8_t* first) {
    for (auto& m : xDiffMedian_) m.Init();
    for (auto& m : yDiffMedian_) m.Init();
    lastIntensity_.fill(0);
    lastHeight_.fill(0);
    changedValues_.Init();
    intensity_.Init();
    scanAngleRank_[0].Init();
    scanAngleRank_[1].Init();
    pointSourceId_.Init();
    for (auto* models : {&bitByte_, &classification_, &userData_})
        for (auto& m : *models)
            if (m) m->Init();
    dx_.Init();
    dy_.Init();
    z_.Init();
    std::memcpy(last_.data(), first, 20);
}

void Point10V2::Decode(ArithmeticDecoder& dec, std::uint8_t* item) {
    std::uint8_t* last = last_.data();
    const std::uint32_t changed = dec.DecodeSymbol(changedValues_);
    unsigned r, n, m, l;
    if (changed != 0) {
        if (changed & 32) last[14] = std::uint8_t(dec.DecodeSymbol(ByteModel(bitByte_, last[14])));
        r = last[14] & 7u;
        n = (last[14] >> 3) & 7u;
        m = kReturnContext[n][r];
        l = ReturnLevel(n, r);
        if (changed & 16) {
            const auto v = std::uint16_t(intensity_.Decompress(dec, lastIntensity_[m], m < 3 ? m : 3));
            lastIntensity_[m] = v;
        }
        if (changed & 8) last[15] = std::uint8_t(dec.DecodeSymbol(ByteModel(classification_, last[15])));
        if (changed & 4) {
            const unsigned direction = (last[14] >> 6) & 1u;
            last[16] = FoldByte(int(dec.DecodeSymbol(scanAngleRank_[direction])) + last[16]);
        }
        if (changed & 2) last[17] = std::uint8_t(dec.DecodeSymbol(ByteModel(userData_, last[17])));
        if (changed & 1) {
            const auto v = std::uint16_t(pointSourceId_.Decompress(dec, Load<std::uint16_t>(last + 18), 0));
            std::memcpy(last + 18, &v, 2);
        }
    } else {
        r = last[14] & 7u;
        n = (last[14] >> 3) & 7u;
        m = kReturnContext[n][r];
        l = ReturnLevel(n, r);
    }
    std::memcpy(last + 12, &lastIntensity_[m], 2);

    const std::int32_t dx = dx_.Decompress(dec, xDiffMedian_[m].Get(), n == 1);
    const auto x = std::int32_t(Load<std::uint32_t>(last) + std::uint32_t(dx));
    xDiffMedian_[m].Add(dx);
    const std::int32_t dy = dy_.Decompress(dec, yDiffMedian_[m].Get(), YContext(n, dx_.K()));
    const auto y = std::int32_t(Load<std::uint32_t>(last + 4) + std::uint32_t(dy));
    yDiffMedian_[m].Add(dy);
    const std::int32_t z = z_.Decompress(dec, lastHeight_[l], ZContext(n, (dx_.K() + dy_.K()) / 2));
    lastHeight_[l] = z;
    std::memcpy(last, &x, 4);
    std::memcpy(last + 4, &y, 4);
    std::memcpy(last + 8, &z, 4);
    std::memcpy(item, last, 20);
}

void Point10V2::Encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
    std::uint8_t* last = last_.data();
    const unsigned r = item[14] & 7u, n = (item[14] >> 3) & 7u;
    const unsigned m = kReturnContext[n][r], l = ReturnLevel(n, r);
    const std::uint16_t intensity = Load<std::uint16_t>(item + 12);
    const std::uint16_t pointSourceId = Load<std::uint16_t>(item + 18);
    const std::uint32_t changed = (std::uint32_t(last[14] != item[14]) << 5) |
                                  (std::uint32_t(lastIntensity_[m] != intensity) << 4) |
                                  (std::uint32_t(last[15] != item[15]) << 3) | (std::uint32_t(last[16] != item[16]) << 2) |
                                  (std::uint32_t(last[17] != item[17]) << 1) |
                                  std::uint32_t(Load<std::uint16_t>(last + 18) != pointSourceId);
    enc.EncodeSymbol(changedValues_, changed);
    if (changed & 32) enc.EncodeSymbol(ByteModel(bitByte_, last[14]), item[14]);
    if (changed & 16) {
        intensity_.Compress(enc, lastIntensity_[m], intensity, m < 3 ? m : 3);
        lastIntensity_[m] = intensity;
    }
    if (changed & 8) enc.EncodeSymbol(ByteModel(classification_, last[15]), item[15]);
    if (changed & 4) enc.EncodeSymbol(scanAngleRank_[(item[14] >> 6) & 1u], FoldByte(int(item[16]) - int(last[16])));
    if (changed & 2) enc.EncodeSymbol(ByteModel(userData_, last[17]), item[17]);
    if (changed & 1) pointSourceId_.Compress(enc, Load<std::uint16_t>(last + 18), pointSourceId, 0);

    const auto dx = std::int32_t(Load<std::uint32_t>(item) - Load<std::uint32_t>(last));
    dx_.Compress(enc, xDiffMedian_[m].Get(), dx, n == 1);
    xDiffMedian_[m].Add(dx);
    const auto dy = std::int32_t(Load<std::uint32_t>(item + 4) - Load<std::uint32_t>(last + 4));
    dy_.Compress(enc, yDiffMedian_[m].Get(), dy, YContext(n, dx_.K()));
    yDiffMedian_[m].Add(dy);
    const std::int32_t z = Load<std::int32_t>(item + 8);
    z_.Compress(enc, lastHeight_[l], z, ZContext(n, (dx_.K() + dy_.K()) / 2));
    lastHeight_[l] = z;
    std::memcpy(last, item, 20);
}

}  // namespace lucent::io::laz
