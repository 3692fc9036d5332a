#pragma once
// What the PLY reader and writer share: type names and the property names that carry
// meaning (positions, colours, normals). Everything else is an attribute column.
#include <algorithm>
#include <array>
#include <optional>
#include <string_view>

#include "lucent/core/ScalarType.h"

namespace lucent::io::ply {

// PLY's original names and the sized aliases, both accepted on reading.
inline std::optional<ScalarType> ParseType(std::string_view name) {
    struct Row { std::string_view original, sized; ScalarType type; };
    static constexpr Row kTypes[] = {
        {"char", "int8", ScalarType::Int8},      {"uchar", "uint8", ScalarType::UInt8},
        {"short", "int16", ScalarType::Int16},   {"ushort", "uint16", ScalarType::UInt16},
        {"int", "int32", ScalarType::Int32},     {"uint", "uint32", ScalarType::UInt32},
        {"float", "float32", ScalarType::Float32}, {"double", "float64", ScalarType::Float64}};
    for (const Row& row : kTypes)
        if (name == row.original || name == row.sized) return row.type;
    return std::nullopt;
}

// The original names: every PLY reader knows them, not all know the aliases.
constexpr std::string_view TypeName(ScalarType type) {
    switch (type) {
        case ScalarType::Int8: return "char";
        case ScalarType::UInt8: return "uchar";
        case ScalarType::Int16: return "short";
        case ScalarType::UInt16: return "ushort";
        case ScalarType::Int32: return "int";
        case ScalarType::UInt32: return "uint";
        case ScalarType::Float32: return "float";
        case ScalarType::Float64: return "double";
    }
    return "?";
}

// Names the reader interprets, per channel; index 0..2 = x/y/z or red/green/blue.
inline constexpr std::array<std::string_view, 3> kPosition = {"x", "y", "z"};
inline constexpr std::array<std::array<std::string_view, 3>, 3> kColour = {{
    {"red", "r", "diffuse_red"}, {"green", "g", "diffuse_green"}, {"blue", "b", "diffuse_blue"}}};
inline constexpr std::array<std::array<std::string_view, 2>, 3> kNormal = {{
    {"nx", "normal_x"}, {"ny", "normal_y"}, {"nz", "normal_z"}}};

// True if `name` is one of `names`.
template <class Names>
bool IsOneOf(std::string_view name, const Names& names) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace lucent::io::ply
