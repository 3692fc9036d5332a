#pragma once
// GPSTIME11 item version 2: the 8-byte GPS time of formats 1, 3, 4, 5, every point coded
// against the previous one by the shared GPS time coder (GpsTimeCoder.h), with its
// "unchanged" symbol.
#include <cstdint>

#include "lucent/io/laz/GpsTimeCoder.h"
#include "lucent/io/laz/PointwiseItem.h"

namespace lucent::io::laz {

class GpsTime11V2 final : public PointwiseItem {
public:
    void Init(const std::uint8_t* first) override;
    void Decode(ArithmeticDecoder& dec, std::uint8_t* item) override;
    void Encode(ArithmeticEncoder& enc, const std::uint8_t* item) override;

private:
    GpsTimeCoder coder_{true};
};

}  // namespace lucent::io::laz
