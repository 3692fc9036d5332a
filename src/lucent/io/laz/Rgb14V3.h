#pragma once
// RGB14 and RGBNIR14 items version 3: the colour of formats 7 and 8 (and NIR of 8). The
// RGB layer codes a colour as RGB12 v2 does (RgbCoder.h); the NIR layer codes the 16-bit
// value byte by byte (which bytes changed, then each changed byte's difference). Each
// scanner channel has its own models and last value.
//
// A channel switch, as LASzip (and so every LAZ file) does it: a channel's first point
// in the chunk starts from the last value of the channel before; but a switch back to a
// channel already seen predicts from, and updates, the last value of the channel it
// leaves, while coding with its own models. Its own last value waits for its next point.
#include <array>
#include <memory>
#include <optional>

#include "lucent/io/laz/LayeredItem.h"
#include "lucent/io/laz/RgbCoder.h"

namespace lucent::io::laz {

class Rgb14V3 final : public LayeredItem {
public:
    // `offset`: where the item starts in a record; `nir`: RGBNIR14 (8 bytes) or RGB14 (6).
    Rgb14V3(std::size_t offset, bool nir);

    std::size_t LayerCount() const override { return nir_ ? 2 : 1; }
    void StartDecode(std::uint8_t* first, std::span<const std::span<const std::uint8_t>> layers,
                     std::span<const bool> skip) override;
    void DecodeBlock(std::uint8_t* records, std::size_t count, std::size_t stride) override;
    bool Failed() const override;
    void StartEncode(const std::uint8_t* first) override;
    void EncodeBlock(const std::uint8_t* records, std::size_t count, std::size_t stride) override;
    void FinishEncode(std::span<std::vector<std::uint8_t>> layers) override;

private:
    struct Channel {
        RgbModels rgb;
        SymbolModel nirBytesUsed{4};
        std::array<SymbolModel, 2> nirDiff{SymbolModel(256), SymbolModel(256)};
        Rgb lastRgb{};
        std::uint16_t lastNir = 0;
    };
    // Starts channel c from `from` (the channel's first point in the chunk).
    void Start(unsigned c, const Channel* from, const std::uint8_t* item);
    // The channel of the point with `record` becomes current; returns the channel whose
    // last value the point is coded against.
    Channel& Follow(const std::uint8_t* record);

    std::size_t offset_;
    bool nir_;
    std::array<std::unique_ptr<Channel>, 4> channels_;
    std::array<bool, 4> used_{};
    unsigned current_ = 0;
    ArithmeticDecoder rgbDec_, nirDec_;
    bool decodeRgb_ = false, decodeNir_ = false;
    std::vector<std::uint8_t> rgbOut_, nirOut_;
    std::optional<ArithmeticEncoder> rgbEnc_, nirEnc_;
    bool rgbChanged_ = false, nirChanged_ = false;
};

}  // namespace lucent::io::laz
