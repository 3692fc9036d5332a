#pragma once
// RGB12 item version 2: the three 16-bit colour channels of formats 2, 3, 5, coded per
// byte against the previous point's colour (RgbCoder.h).
#include <array>
#include <cstdint>

#include "lucent/io/laz/PointwiseItem.h"
#include "lucent/io/laz/RgbCoder.h"

namespace lucent::io::laz {

class Rgb12V2 final : public PointwiseItem {
public:
    void Init(const std::uint8_t* first) override;
    void Decode(ArithmeticDecoder& dec, std::uint8_t* item) override;
    void Encode(ArithmeticEncoder& enc, const std::uint8_t* item) override;

private:
    Rgb last_{};
    RgbModels models_;
};

}  // namespace lucent::io::laz
