#include "lucent/io/laz/Rgb14V3.h"

#include <cstring>

#include "lucent/io/laz/Point14Record.h"
#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

Rgb14V3::Rgb14V3(std::size_t offset, bool nir) : offset_(offset), nir_(nir) {}

void Rgb14V3::Start(unsigned c, const Channel* from, const std::uint8_t* item) {
    if (!channels_[c]) channels_[c] = std::make_unique<Channel>();
    Channel& ch = *channels_[c];
    used_[c] = true;
    ch.rgb.Init();
    ch.nirBytesUsed.Init();
    for (auto& m : ch.nirDiff) m.Init();
    if (from) {
        ch.lastRgb = from->lastRgb;
        ch.lastNir = from->lastNir;
    } else {
        std::memcpy(ch.lastRgb.data(), item, 6);
        if (nir_) std::memcpy(&ch.lastNir, item + 6, 2);
    }
}

Rgb14V3::Channel& Rgb14V3::Follow(const std::uint8_t* record) {
    const unsigned c = ChannelOf(record);
    Channel* owner = channels_[current_].get();
    if (c != current_) {
        current_ = c;
        if (!used_[c]) {
            Start(c, owner, nullptr);
            owner = channels_[c].get();
        }
    }
    return *owner;
}

void Rgb14V3::StartDecode(std::uint8_t* first, std::span<const std::span<const std::uint8_t>> layers,
                          std::span<const bool> skip) {
    std::uint8_t* item = first + offset_;
    if (skip[0]) std::memset(item, 0, 6);
    if (nir_ && skip[1]) std::memset(item + 6, 0, 2);
    decodeRgb_ = !skip[0] && !layers[0].empty();
    rgbDec_.Start(layers[0]);
    decodeNir_ = nir_ && !skip[1] && !layers[1].empty();
    if (nir_) nirDec_.Start(layers[1]);
    used_.fill(false);
    current_ = ChannelOf(first);
    Start(current_, nullptr, item);
}

bool Rgb14V3::Failed() const {
    return (decodeRgb_ && (rgbDec_.Failed() || rgbDec_.Overrun())) || (decodeNir_ && (nirDec_.Failed() || nirDec_.Overrun()));
}

void Rgb14V3::DecodeBlock(std::uint8_t* records, std::size_t count, std::size_t stride) {
    for (std::size_t i = 0; i < count; ++i) {
        std::uint8_t* record = records + i * stride;
        std::uint8_t* item = record + offset_;
        Channel& last = Follow(record);
        Channel& models = *channels_[current_];
        // A layer absent from the chunk (or skipped) never changes: its last value repeats.
        if (decodeRgb_) last.lastRgb = DecodeRgb(rgbDec_, models.rgb, last.lastRgb);
        std::memcpy(item, last.lastRgb.data(), 6);
        if (!nir_) continue;
        if (decodeNir_) {
            const std::uint32_t used = nirDec_.DecodeSymbol(models.nirBytesUsed);
            int low = last.lastNir & 0xFF, high = last.lastNir >> 8;
            if (used & 1) low = FoldByte(int(nirDec_.DecodeSymbol(models.nirDiff[0])) + low);
            if (used & 2) high = FoldByte(int(nirDec_.DecodeSymbol(models.nirDiff[1])) + high);
            last.lastNir = std::uint16_t(low | high << 8);
        }
        std::memcpy(item + 6, &last.lastNir, 2);
    }
}

void Rgb14V3::StartEncode(const std::uint8_t* first) {
    rgbOut_.clear();
    nirOut_.clear();
    rgbEnc_.emplace(rgbOut_);
    nirEnc_.emplace(nirOut_);
    rgbChanged_ = nirChanged_ = false;
    used_.fill(false);
    current_ = ChannelOf(first);
    Start(current_, nullptr, first + offset_);
}

void Rgb14V3::EncodeBlock(const std::uint8_t* records, std::size_t count, std::size_t stride) {
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint8_t* record = records + i * stride;
        const std::uint8_t* item = record + offset_;
        Channel& last = Follow(record);
        Channel& models = *channels_[current_];
        Rgb colour;
        std::memcpy(colour.data(), item, 6);
        // As LASzip decides: the layer is kept when a colour changes or is not grey.
        rgbChanged_ |= EncodeRgb(*rgbEnc_, models.rgb, last.lastRgb, colour) != 0;
        last.lastRgb = colour;
        if (!nir_) continue;
        std::uint16_t v;
        std::memcpy(&v, item + 6, 2);
        const int low = v & 0xFF, high = v >> 8, lastLow = last.lastNir & 0xFF, lastHigh = last.lastNir >> 8;
        const std::uint32_t used = (low != lastLow ? 1u : 0u) | (high != lastHigh ? 2u : 0u);
        nirEnc_->EncodeSymbol(models.nirBytesUsed, used);
        if (used & 1) nirEnc_->EncodeSymbol(models.nirDiff[0], FoldByte(low - lastLow));
        if (used & 2) nirEnc_->EncodeSymbol(models.nirDiff[1], FoldByte(high - lastHigh));
        nirChanged_ |= used != 0;
        last.lastNir = v;
    }
}

void Rgb14V3::FinishEncode(std::span<std::vector<std::uint8_t>> layers) {
    layers[0].clear();
    if (rgbChanged_) {
        rgbEnc_->Done();
        layers[0].swap(rgbOut_);
    }
    if (!nir_) return;
    layers[1].clear();
    if (nirChanged_) {
        nirEnc_->Done();
        layers[1].swap(nirOut_);
    }
}

}  // namespace lucent::io::laz
