#include "lucent/io/laz/Rgb14V3.h"

#include <cstring>

#include "lucent/io/laz/Point14Record.h"

namespace lucent::io::laz {

Rgb14V3::Rgb14V3(std::size_t offset, bool nir) : offset_(offset), nir_(nir) {}

Rgb14V3::Channel& Rgb14V3::Switch(unsigned c, const std::uint8_t* from) {
    current_ = c;
    if (!channels_[c]) channels_[c] = std::make_unique<Channel>();
    Channel& ch = *channels_[c];
    if (!used_[c]) {
        used_[c] = true;
        ch.rgb.Init(from);
        std::memcpy(ch.lastRgb.data(), from, 6);
        ch.nirBytesUsed.Init();
        for (auto& m : ch.nirDiff) m.Init();
        if (nir_) std::memcpy(&ch.lastNir, from + 6, 2);
    }
    return ch;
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
    Switch(ChannelOf(first), item);
}

bool Rgb14V3::Failed() const {
    return (decodeRgb_ && (rgbDec_.Failed() || rgbDec_.Overrun())) || (decodeNir_ && (nirDec_.Failed() || nirDec_.Overrun()));
}

void Rgb14V3::DecodeNir(Channel& c, std::uint8_t* item) {
    const std::uint32_t used = nirDec_.DecodeSymbol(c.nirBytesUsed);
    int low = c.lastNir & 0xFF, high = c.lastNir >> 8;
    if (used & 1) low = FoldByte(int(nirDec_.DecodeSymbol(c.nirDiff[0])) + low);
    if (used & 2) high = FoldByte(int(nirDec_.DecodeSymbol(c.nirDiff[1])) + high);
    c.lastNir = std::uint16_t(low | high << 8);
    std::memcpy(item + 6, &c.lastNir, 2);
}

void Rgb14V3::DecodeBlock(std::uint8_t* records, std::size_t count, std::size_t stride) {
    for (std::size_t i = 0; i < count; ++i) {
        std::uint8_t* record = records + i * stride;
        std::uint8_t* item = record + offset_;
        const std::uint8_t* previous = item - stride;  // the point before: the last of the current channel
        Channel& c = ChannelOf(record) == current_ ? *channels_[current_] : Switch(ChannelOf(record), previous);
        // A layer absent from the chunk (or skipped) never changes: its value repeats.
        if (decodeRgb_) c.rgb.Decode(rgbDec_, item);
        else std::memcpy(item, previous, 6);
        if (decodeNir_) DecodeNir(c, item);
        else if (nir_) std::memcpy(item + 6, previous + 6, 2);
    }
}

void Rgb14V3::StartEncode(const std::uint8_t* first) {
    rgbOut_.clear();
    nirOut_.clear();
    rgbEnc_.emplace(rgbOut_);
    nirEnc_.emplace(nirOut_);
    rgbChanged_ = nirChanged_ = false;
    used_.fill(false);
    Switch(ChannelOf(first), first + offset_);
}

void Rgb14V3::EncodeNir(Channel& c, const std::uint8_t* item) {
    std::uint16_t v;
    std::memcpy(&v, item + 6, 2);
    const int low = v & 0xFF, high = v >> 8, lastLow = c.lastNir & 0xFF, lastHigh = c.lastNir >> 8;
    const std::uint32_t used = (low != lastLow ? 1u : 0u) | (high != lastHigh ? 2u : 0u);
    nirEnc_->EncodeSymbol(c.nirBytesUsed, used);
    if (used & 1) nirEnc_->EncodeSymbol(c.nirDiff[0], FoldByte(low - lastLow));
    if (used & 2) nirEnc_->EncodeSymbol(c.nirDiff[1], FoldByte(high - lastHigh));
    nirChanged_ |= used != 0;
    c.lastNir = v;
}

void Rgb14V3::EncodeBlock(const std::uint8_t* records, std::size_t count, std::size_t stride) {
    for (std::size_t i = 0; i < count; ++i) {
        const std::uint8_t* record = records + i * stride;
        const std::uint8_t* item = record + offset_;
        Channel& c = ChannelOf(record) == current_ ? *channels_[current_] : Switch(ChannelOf(record), item - stride);
        // As LASzip decides: the layer is kept when a colour changes or is not grey.
        const bool grey = std::memcmp(item, item + 2, 2) == 0 && std::memcmp(item, item + 4, 2) == 0;
        rgbChanged_ |= !grey || std::memcmp(c.lastRgb.data(), item, 6) != 0;
        std::memcpy(c.lastRgb.data(), item, 6);
        c.rgb.Encode(*rgbEnc_, item);
        if (nir_) EncodeNir(c, item);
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
