#include "lucent/io/laz/ItemsV1.h"

#include <algorithm>
#include <cstring>

#include "lucent/core/Check.h"
#include "lucent/io/ByteReader.h"

namespace lucent::io::laz {
namespace {

std::int32_t MedianOf3(const std::array<std::int32_t, 3>& v) {
    return std::max(std::min(v[0], v[1]), std::min(std::max(v[0], v[1]), v[2]));
}

SymbolModel& LazyModel(std::array<std::unique_ptr<SymbolModel>, 256>& models, std::uint8_t context) {
    if (!models[context]) models[context] = std::make_unique<SymbolModel>(256);
    return *models[context];
}

}  // namespace

void ReadOnlyItem::Encode(ArithmeticEncoder&, const std::uint8_t*) {
    LUCENT_CHECK(!"item version 1 is read only; the registry gives encoders version 2");
}

void Point10V1::Init(const std::uint8_t* first) {
    xDiff_.fill(0);
    yDiff_.fill(0);
    next_ = 0;
    for (auto* ic : {&dx_, &dy_, &z_, &intensity_, &scanAngleRank_, &pointSourceId_}) ic->Init();
    changedValues_.Init();
    for (auto* models : {&bitByte_, &classification_, &userData_})
        for (auto& m : *models)
            if (m) m->Init();
    std::memcpy(last_.data(), first, 20);
}

void Point10V1::Decode(ArithmeticDecoder& dec, std::uint8_t* item) {
    std::uint8_t* last = last_.data();
    const std::int32_t dx = dx_.Decompress(dec, MedianOf3(xDiff_), 0);
    const auto x = std::int32_t(Load<std::uint32_t>(last) + std::uint32_t(dx));
    unsigned k = dx_.K();
    const std::int32_t dy = dy_.Decompress(dec, MedianOf3(yDiff_), std::min(k, 19u));
    const auto y = std::int32_t(Load<std::uint32_t>(last + 4) + std::uint32_t(dy));
    k = (k + dy_.K()) / 2;
    const std::int32_t z = z_.Decompress(dec, Load<std::int32_t>(last + 8), std::min(k, 19u));
    std::memcpy(last, &x, 4);
    std::memcpy(last + 4, &y, 4);
    std::memcpy(last + 8, &z, 4);

    const std::uint32_t changed = dec.DecodeSymbol(changedValues_);
    if (changed & 32) {
        const auto v = std::uint16_t(intensity_.Decompress(dec, Load<std::uint16_t>(last + 12), 0));
        std::memcpy(last + 12, &v, 2);
    }
    if (changed & 16) last[14] = std::uint8_t(dec.DecodeSymbol(LazyModel(bitByte_, last[14])));
    if (changed & 8) last[15] = std::uint8_t(dec.DecodeSymbol(LazyModel(classification_, last[15])));
    if (changed & 4) last[16] = std::uint8_t(scanAngleRank_.Decompress(dec, last[16], k < 3));
    if (changed & 2) last[17] = std::uint8_t(dec.DecodeSymbol(LazyModel(userData_, last[17])));
    if (changed & 1) {
        const auto v = std::uint16_t(pointSourceId_.Decompress(dec, Load<std::uint16_t>(last + 18), 0));
        std::memcpy(last + 18, &v, 2);
    }
    xDiff_[next_] = dx;
    yDiff_[next_] = dy;
    next_ = next_ == 2 ? 0 : next_ + 1;
    std::memcpy(item, last, 20);
}

void GpsTime11V1::Init(const std::uint8_t* first) {
    lastTime_ = Load<std::uint64_t>(first);
    lastDiff_ = 0;
    extremeCount_ = 0;
    multi_.Init();
    zeroDiff_.Init();
    time_.Init();
}

void GpsTime11V1::Decode(ArithmeticDecoder& dec, std::uint8_t* item) {
    // Symbols of the multiplier model: 0..508 multipliers (509 saturates), 510 a full
    // time, 511 unchanged.
    constexpr std::uint32_t kMultiMax = 512;
    if (lastDiff_ == 0) {
        const std::uint32_t symbol = dec.DecodeSymbol(zeroDiff_);
        if (symbol == 1) {
            lastDiff_ = time_.Decompress(dec, 0, 0);
            lastTime_ += std::uint64_t(std::int64_t(lastDiff_));
        } else if (symbol == 2) {
            lastTime_ = dec.ReadInt64();
        }
    } else {
        const std::uint32_t multi = dec.DecodeSymbol(multi_);
        if (multi < kMultiMax - 2) {
            std::int32_t diff;
            const auto times = [&](std::uint32_t m) { return std::int32_t(m * std::uint32_t(lastDiff_)); };
            if (multi == 1) {
                diff = time_.Decompress(dec, lastDiff_, 1);
                lastDiff_ = diff;
                extremeCount_ = 0;
            } else if (multi == 0) {
                diff = time_.Decompress(dec, lastDiff_ / 4, 2);
                if (++extremeCount_ > 3) lastDiff_ = diff, extremeCount_ = 0;
            } else if (multi < 10) {
                diff = time_.Decompress(dec, times(multi), 3);
            } else if (multi < 50) {
                diff = time_.Decompress(dec, times(multi), 4);
            } else {
                diff = time_.Decompress(dec, times(multi), 5);
                if (multi == kMultiMax - 3 && ++extremeCount_ > 3) lastDiff_ = diff, extremeCount_ = 0;
            }
            lastTime_ += std::uint64_t(std::int64_t(diff));
        } else if (multi < kMultiMax - 1) {
            lastTime_ = dec.ReadInt64();
        }
    }
    std::memcpy(item, &lastTime_, 8);
}

void Rgb12V1::Init(const std::uint8_t* first) {
    byteUsed_.Init();
    rgb_.Init();
    std::memcpy(last_.data(), first, 6);
}

void Rgb12V1::Decode(ArithmeticDecoder& dec, std::uint8_t* item) {
    // Bit k of the symbol: byte k (red low, red high, green low, ...) changed.
    const std::uint32_t used = dec.DecodeSymbol(byteUsed_);
    for (unsigned k = 0; k < 6; ++k)
        if (used & (1u << k)) last_[k] = std::uint8_t(rgb_.Decompress(dec, last_[k], k));
    std::memcpy(item, last_.data(), 6);
}

void ByteV1::Init(const std::uint8_t* first) {
    bytes_.Init();
    std::memcpy(last_.data(), first, last_.size());
}

void ByteV1::Decode(ArithmeticDecoder& dec, std::uint8_t* item) {
    for (std::size_t i = 0; i < last_.size(); ++i) last_[i] = std::uint8_t(bytes_.Decompress(dec, last_[i], unsigned(i)));
    std::memcpy(item, last_.data(), last_.size());
}

}  // namespace lucent::io::laz
