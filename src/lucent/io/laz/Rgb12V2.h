#pragma once
// RGB12 item version 2: the three 16-bit colour channels of formats 2, 3, 5, coded per
// byte. A 7-bit symbol says which of the six bytes changed and whether the colour is
// grey (all channels equal); green and blue are predicted from red's change.
#include <array>
#include <cstdint>

#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

class Rgb12V2 final : public PointwiseItem {
public:
    void Init(const std::uint8_t* first) override;
    void Decode(ArithmeticDecoder& dec, std::uint8_t* item) override;
    void Encode(ArithmeticEncoder& enc, const std::uint8_t* item) override;

private:
    std::array<std::uint16_t, 3> last_{};
    SymbolModel byteUsed_{128};
    // Corrections per byte: [0] red low, [1] red high, [2] green low, [3] green high,
    // [4] blue low, [5] blue high.
    std::array<SymbolModel, 6> diff_{SymbolModel(256), SymbolModel(256), SymbolModel(256),
                                     SymbolModel(256), SymbolModel(256), SymbolModel(256)};
};

}  // namespace lucent::io::laz
