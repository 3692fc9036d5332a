#include "lucent/io/laz/Rgb12V2.h"

#include <cstring>

namespace lucent::io::laz {

void Rgb12V2::Init(const std::uint8_t* first) {
    models_.Init();
    std::memcpy(last_.data(), first, 6);
}

void Rgb12V2::Decode(ArithmeticDecoder& dec, std::uint8_t* item) {
    last_ = DecodeRgb(dec, models_, last_);
    std::memcpy(item, last_.data(), 6);
}

void Rgb12V2::Encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
    Rgb c;
    std::memcpy(c.data(), item, 6);
    EncodeRgb(enc, models_, last_, c);
    last_ = c;
}

}  // namespace lucent::io::laz
