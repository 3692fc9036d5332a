#include "lucent/io/laz/ByteV2.h"

#include <cstring>

namespace lucent::io::laz {

ByteV2::ByteV2(std::size_t count) : last_(count), models_(count, SymbolModel(256)) {}

void ByteV2::Init(const std::uint8_t* first) {
    for (auto& m : models_) m.Init();
    std::memcpy(last_.data(), first, last_.size());
}

void ByteV2::Decode(ArithmeticDecoder& dec, std::uint8_t* item) {
    for (std::size_t i = 0; i < last_.size(); ++i)
        last_[i] = FoldByte(int(last_[i]) + int(dec.DecodeSymbol(models_[i])));
    std::memcpy(item, last_.data(), last_.size());
}

void ByteV2::Encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
    for (std::size_t i = 0; i < last_.size(); ++i) {
        enc.EncodeSymbol(models_[i], FoldByte(int(item[i]) - int(last_[i])));
        last_[i] = item[i];
    }
}

}  // namespace lucent::io::laz
