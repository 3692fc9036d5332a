#pragma once
// The extra-bytes VLR (user "LASF_Spec", record 4, LAS 1.4 R15 section 2.5.2): one
// 192-byte descriptor per field stored after a record's standard fields, in order.
// Lucent writes normals (nx, ny, nz) and curvature as float32 extra bytes and reads
// those names back; other extra bytes are carried by LAZ/LAS conversion untouched.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace lucent::io {

constexpr std::uint16_t kExtraBytesRecordId = 4;
constexpr std::size_t kExtraBytesDescriptorSize = 192;

struct ExtraBytesField {
    std::string name;
    std::uint8_t type = 0;    // 1 uchar .. 10 double; 0: undocumented bytes
    std::size_t offset = 0;   // from the first extra byte of a record
    std::size_t size = 0;     // bytes in the record
    double scale = 1, add = 0;  // value = stored * scale + add (when the descriptor says so)
};

// The fields the VLR describes, in record order; stops at the first descriptor whose
// type is invalid. Offsets are cumulative sizes.
std::vector<ExtraBytesField> ParseExtraBytes(std::span<const std::uint8_t> data);

// A VLR body describing float32 fields of these names, in this order.
std::vector<std::uint8_t> FloatExtraBytes(const std::vector<std::string>& names);

}  // namespace lucent::io
