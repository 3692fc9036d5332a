#include "lucent/io/laz/Byte14V3.h"

#include <cstring>

#include "lucent/io/laz/Point14Record.h"
#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

Byte14V3::Byte14V3(std::size_t offset, std::size_t size)
    : offset_(offset), size_(size), dec_(size), decode_(size), out_(size), enc_(size), changed_(size) {}

void Byte14V3::Start(unsigned c, const std::uint8_t* from) {
    if (!channels_[c]) {
        channels_[c] = std::make_unique<Channel>();
        channels_[c]->models.assign(size_, SymbolModel(256));
    }
    Channel& ch = *channels_[c];
    used_[c] = true;
    for (auto& m : ch.models) m.Init();
    ch.last.assign(from, from + size_);
}

Byte14V3::Channel& Byte14V3::Follow(const std::uint8_t* record) {
    const unsigned c = ChannelOf(record);
    Channel* owner = channels_[current_].get();
    if (c != current_) {
        current_ = c;
        if (!used_[c]) {
            Start(c, owner->last.data());
            owner = channels_[c].get();
        }
    }
    return *owner;
}

void Byte14V3::StartDecode(std::uint8_t* first, std::span<const std::span<const std::uint8_t>> layers,
                           std::span<const bool> skip) {
    for (std::size_t i = 0; i < size_; ++i) {
        if (skip[i]) first[offset_ + i] = 0;
        decode_[i] = !skip[i] && !layers[i].empty();
        dec_[i].Start(layers[i]);
    }
    used_.fill(false);
    current_ = ChannelOf(first);
    Start(current_, first + offset_);
}

bool Byte14V3::Failed() const {
    for (std::size_t i = 0; i < size_; ++i)
        if (decode_[i] && (dec_[i].Failed() || dec_[i].Overrun())) return true;
    return false;
}

void Byte14V3::DecodeBlock(std::uint8_t* records, std::size_t count, std::size_t stride) {
    for (std::size_t p = 0; p < count; ++p) {
        std::uint8_t* record = records + p * stride;
        std::uint8_t* item = record + offset_;
        Channel& last = Follow(record);
        Channel& models = *channels_[current_];
        for (std::size_t i = 0; i < size_; ++i) {
            if (decode_[i]) last.last[i] = FoldByte(int(last.last[i]) + int(dec_[i].DecodeSymbol(models.models[i])));
            item[i] = last.last[i];
        }
    }
}

void Byte14V3::StartEncode(const std::uint8_t* first) {
    for (std::size_t i = 0; i < size_; ++i) {
        out_[i].clear();
        enc_[i].emplace(out_[i]);
        changed_[i] = false;
    }
    used_.fill(false);
    current_ = ChannelOf(first);
    Start(current_, first + offset_);
}

void Byte14V3::EncodeBlock(const std::uint8_t* records, std::size_t count, std::size_t stride) {
    for (std::size_t p = 0; p < count; ++p) {
        const std::uint8_t* record = records + p * stride;
        const std::uint8_t* item = record + offset_;
        Channel& last = Follow(record);
        Channel& models = *channels_[current_];
        for (std::size_t i = 0; i < size_; ++i) {
            enc_[i]->EncodeSymbol(models.models[i], FoldByte(int(item[i]) - int(last.last[i])));
            changed_[i] |= item[i] != last.last[i];
            last.last[i] = item[i];
        }
    }
}

void Byte14V3::FinishEncode(std::span<std::vector<std::uint8_t>> layers) {
    for (std::size_t i = 0; i < size_; ++i) {
        layers[i].clear();
        if (!changed_[i]) continue;
        enc_[i]->Done();
        layers[i].swap(out_[i]);
    }
}

}  // namespace lucent::io::laz
