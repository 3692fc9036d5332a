#pragma once
// The scalar types a point attribute can have; the set PLY, LAS and PCD share.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace lucent {

enum class ScalarType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

constexpr std::size_t SizeOf(ScalarType t) {
    switch (t) {
        case ScalarType::Int8: case ScalarType::UInt8: return 1;
        case ScalarType::Int16: case ScalarType::UInt16: return 2;
        case ScalarType::Int32: case ScalarType::UInt32: case ScalarType::Float32: return 4;
        case ScalarType::Float64: return 8;
    }
    return 0;
}

constexpr bool IsFloatingPoint(ScalarType t) {
    return t == ScalarType::Float32 || t == ScalarType::Float64;
}

// Canonical short name: "int8", "uint16", "float32", ...
std::string_view Name(ScalarType t);

}  // namespace lucent
