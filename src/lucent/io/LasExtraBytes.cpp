#include "lucent/io/LasExtraBytes.h"

#include <cstring>

#include "lucent/io/ByteReader.h"

namespace lucent::io {
namespace {

// Bytes of one value of data type 1..10; types 11..30 (deprecated) are arrays of 2 or 3.
std::size_t TypeSize(int type) {
    static constexpr std::size_t kBase[10] = {1, 1, 2, 2, 4, 4, 8, 8, 4, 8};
    if (type < 1 || type > 30) return 0;
    return kBase[(type - 1) % 10] * std::size_t((type - 1) / 10 + 1);
}

}  // namespace

std::vector<ExtraBytesField> ParseExtraBytes(std::span<const std::uint8_t> data) {
    std::vector<ExtraBytesField> fields;
    std::size_t offset = 0;
    for (std::size_t at = 0; at + kExtraBytesDescriptorSize <= data.size(); at += kExtraBytesDescriptorSize) {
        const std::uint8_t* d = data.data() + at;
        ExtraBytesField f;
        f.type = d[2];
        const std::uint8_t options = d[3];
        f.name = std::string(FixedString(d + 4, 32));
        f.size = f.type == 0 ? options : TypeSize(f.type);
        if (f.size == 0) break;
        if (options & 8) f.scale = Load<double>(d + 112);   // scale[0]
        if (options & 16) f.add = Load<double>(d + 136);    // offset[0]
        f.offset = offset;
        offset += f.size;
        fields.push_back(std::move(f));
    }
    return fields;
}

std::vector<std::uint8_t> FloatExtraBytes(const std::vector<std::string>& names) {
    std::vector<std::uint8_t> data(names.size() * kExtraBytesDescriptorSize, 0);
    for (std::size_t k = 0; k < names.size(); ++k) {
        std::uint8_t* d = data.data() + k * kExtraBytesDescriptorSize;
        d[2] = 9;  // float
        std::memcpy(d + 4, names[k].data(), std::min<std::size_t>(names[k].size(), 32));
    }
    return data;
}

}  // namespace lucent::io
