#pragma once
// Little-endian loads from unaligned bytes, for the binary readers. memcpy compiles to a
// single mov; the formats we read are all little-endian, as is every host we build for.
#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

namespace lucent::io {

static_assert(std::endian::native == std::endian::little, "readers assume a little-endian host");

// The mapped file's bytes as unsigned chars, for arithmetic on them.
inline std::span<const std::uint8_t> AsUnsigned(std::span<const std::byte> bytes) {
    return {reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()};
}

template <class T>
inline T Load(const std::uint8_t* p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    return v;
}

// A fixed-width, NUL-padded text field ("LASF_Projection\0\0").
inline std::string_view FixedString(const std::uint8_t* p, std::size_t width) {
    std::size_t n = 0;
    while (n < width && p[n] != 0) ++n;
    return {reinterpret_cast<const char*>(p), n};
}

}  // namespace lucent::io
