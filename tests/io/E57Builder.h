#pragma once
// Builds E57 files for tests and benchmarks, independent of the reader's page logic
// (apart from Crc32c): sections are laid out in logical space, then split into
// 1024-byte pages each ending in its big-endian CRC-32C.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "lucent/io/E57Reader.h"

namespace lucent::io::test {

using Bytes = std::vector<std::uint8_t>;

template <class T>
inline void Append(Bytes& b, T v) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    b.insert(b.end(), p, p + sizeof(T));
}

// Packs unsigned values LSB first, `bits` each, as E57's bitpack codec does.
inline Bytes PackBits(const std::vector<std::uint64_t>& values, unsigned bits) {
    Bytes out((values.size() * bits + 7) / 8, 0);
    std::size_t pos = 0;
    for (std::uint64_t v : values)
        for (unsigned b = 0; b < bits; ++b, ++pos)
            if ((v >> b) & 1) out[pos / 8] |= std::uint8_t(1u << (pos % 8));
    return out;
}

template <class T>
Bytes Raw(const std::vector<T>& values) {
    Bytes out;
    for (T v : values) Append(out, v);
    return out;
}

class E57Builder {
public:
    E57Builder() { logical_.assign(48, 0); }

    static std::uint64_t Physical(std::uint64_t logical) { return logical / 1020 * 1024 + logical % 1020; }

    // A CompressedVector section; each packet is a list of bytestreams (one per field).
    // Returns the physical offset for the XML's fileOffset.
    std::uint64_t AddSection(const std::vector<std::vector<Bytes>>& packets) {
        while (logical_.size() % 4) logical_.push_back(0);
        const std::size_t start = logical_.size();
        logical_.resize(start + 32, 0);
        const std::size_t dataStart = logical_.size();
        for (const auto& streams : packets) {
            Bytes p = {1, 0, 0, 0};
            Append<std::uint16_t>(p, std::uint16_t(streams.size()));
            for (const auto& s : streams) Append<std::uint16_t>(p, std::uint16_t(s.size()));
            for (const auto& s : streams) p.insert(p.end(), s.begin(), s.end());
            while (p.size() % 4) p.push_back(0);
            const std::uint16_t lengthMinus1 = std::uint16_t(p.size() - 1);
            std::memcpy(p.data() + 2, &lengthMinus1, 2);
            logical_.insert(logical_.end(), p.begin(), p.end());
        }
        logical_[start] = 1;
        const std::uint64_t length = logical_.size() - start, data = Physical(dataStart);
        std::memcpy(logical_.data() + start + 8, &length, 8);
        std::memcpy(logical_.data() + start + 16, &data, 8);
        return Physical(start);
    }

    Bytes Finish(const std::string& xml) {
        const std::uint64_t xmlLogical = logical_.size();
        logical_.insert(logical_.end(), xml.begin(), xml.end());
        const std::size_t pages = (logical_.size() + 1019) / 1020;
        logical_.resize(pages * 1020, 0);
        std::memcpy(logical_.data(), "ASTM-E57", 8);
        const std::uint32_t major = 1, minor = 0;
        const std::uint64_t fileLength = pages * 1024, xmlOffset = Physical(xmlLogical), xmlLength = xml.size(), pageSize = 1024;
        std::memcpy(logical_.data() + 8, &major, 4), std::memcpy(logical_.data() + 12, &minor, 4);
        std::memcpy(logical_.data() + 16, &fileLength, 8), std::memcpy(logical_.data() + 24, &xmlOffset, 8);
        std::memcpy(logical_.data() + 32, &xmlLength, 8), std::memcpy(logical_.data() + 40, &pageSize, 8);
        Bytes file;
        for (std::size_t page = 0; page < pages; ++page) {
            const std::uint8_t* p = logical_.data() + page * 1020;
            file.insert(file.end(), p, p + 1020);
            const std::uint32_t crc = Crc32c({p, 1020});
            for (int s = 3; s >= 0; --s) file.push_back(std::uint8_t(crc >> (8 * s)));
        }
        return file;
    }

private:
    Bytes logical_;
};

}  // namespace lucent::io::test
