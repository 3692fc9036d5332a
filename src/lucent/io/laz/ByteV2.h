#pragma once
// BYTE item version 2: the extra bytes after the standard fields (any count), each coded
// as its difference from the same byte of the previous point, one model per byte.
#include <cstdint>
#include <vector>

#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

class ByteV2 final : public PointwiseItem {
public:
    explicit ByteV2(std::size_t count);
    void Init(const std::uint8_t* first) override;
    void Decode(ArithmeticDecoder& dec, std::uint8_t* item) override;
    void Encode(ArithmeticEncoder& enc, const std::uint8_t* item) override;

private:
    std::vector<std::uint8_t> last_;
    std::vector<SymbolModel> models_;
};

}  // namespace lucent::io::laz
