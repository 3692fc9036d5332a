#pragma once
// The colour coding of RGB12 v2 and of the RGB layer of RGB14/RGBNIR14 v3: against the
// last colour, a 7-bit symbol says which of the six bytes changed and whether the colour
// is grey (all channels equal); green and blue are predicted from red's change. The
// models and the last colour are apart because RGB14 sometimes predicts from another
// scanner channel's last colour with this channel's models.
#include <array>
#include <cstdint>

#include "lucent/io/laz/ArithmeticDecoder.h"
#include "lucent/io/laz/ArithmeticEncoder.h"

namespace lucent::io::laz {

using Rgb = std::array<std::uint16_t, 3>;

struct RgbModels {
    SymbolModel byteUsed{128};
    // Corrections per byte: [0] red low, [1] red high, [2] green low, [3] green high,
    // [4] blue low, [5] blue high.
    std::array<SymbolModel, 6> diff{SymbolModel(256), SymbolModel(256), SymbolModel(256),
                                    SymbolModel(256), SymbolModel(256), SymbolModel(256)};
    void Init() {
        byteUsed.Init();
        for (auto& m : diff) m.Init();
    }
};

Rgb DecodeRgb(ArithmeticDecoder& dec, RgbModels& models, const Rgb& last);
// Returns the symbol coded: 0 when the colour equals `last` and is grey.
std::uint32_t EncodeRgb(ArithmeticEncoder& enc, RgbModels& models, const Rgb& last, const Rgb& colour);

}  // namespace lucent::io::laz
