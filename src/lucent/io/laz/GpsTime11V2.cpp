#include "lucent/io/laz/GpsTime11V2.h"

#include <cstring>

#include "lucent/io/ByteReader.h"

namespace lucent::io::laz {

void GpsTime11V2::Init(const std::uint8_t* first) { coder_.Init(Load<std::uint64_t>(first)); }

void GpsTime11V2::Decode(ArithmeticDecoder& dec, std::uint8_t* item) {
    const std::uint64_t time = coder_.Decode(dec);
    std::memcpy(item, &time, 8);
}

void GpsTime11V2::Encode(ArithmeticEncoder& enc, const std::uint8_t* item) { coder_.Encode(enc, Load<std::uint64_t>(item)); }

}  // namespace lucent::io::laz
