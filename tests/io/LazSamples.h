#pragma once
// Test helpers for LAZ files: a whole file in memory with its LASzip VLR and chunk table
// (parsed by Lucent's own header code paths), and a reference LAS's point records.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "lucent/io/ByteReader.h"
#include "lucent/io/ByteSource.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/laz/ChunkTable.h"
#include "lucent/io/laz/LaszipVlr.h"

namespace lucent::io::test {

inline std::vector<std::uint8_t> FileBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A LAS file's records: from the offset to point data to the end (the references hold
// nothing after the points).
inline std::vector<std::uint8_t> ReferenceRecords(const std::filesystem::path& path) {
    std::vector<std::uint8_t> bytes = FileBytes(path);
    if (bytes.size() < 100) return {};
    const std::uint32_t offset = Load<std::uint32_t>(bytes.data() + 96);
    return {bytes.begin() + std::ptrdiff_t(std::min<std::size_t>(offset, bytes.size())), bytes.end()};
}

// The decoded point records of a LAS or LAZ file, as the LAS reader streams them; empty
// when it fails.
inline std::vector<std::uint8_t> LasRecords(const std::filesystem::path& path, const ReadOptions& options = {}) {
    std::vector<std::uint8_t> all;
    auto header = ReadLasHeader(path);
    if (!header) return {};
    const std::size_t stride = header->recordLength;
    auto ok = ReadLasRecords(path, [&](const std::uint8_t* r, std::size_t count) -> Result<void> {
        all.insert(all.end(), r, r + count * stride);
        return {};
    }, options);
    if (!ok) return {};
    return all;
}

struct LazSample {
    std::vector<std::uint8_t> bytes;
    laz::LaszipVlr vlr;
    laz::ChunkTable table;
    std::uint64_t pointCount = 0;
    int pointFormat = 0;

    static Result<LazSample> Read(const std::filesystem::path& path) {
        LazSample s;
        s.bytes = FileBytes(path);
        const std::string name = path.filename().string();
        const auto& b = s.bytes;
        if (b.size() < 227) return Fail(name + ": too short");
        const std::uint16_t headerSize = Load<std::uint16_t>(b.data() + 94);
        const std::uint32_t pointOffset = Load<std::uint32_t>(b.data() + 96);
        const std::uint32_t vlrs = Load<std::uint32_t>(b.data() + 100);
        s.pointFormat = b[104] & 0x3F;
        s.pointCount = Load<std::uint32_t>(b.data() + 107);
        std::uint64_t dataEnd = b.size();
        if (b[25] >= 4 && headerSize >= 375) {
            s.pointCount = Load<std::uint64_t>(b.data() + 247);
            const std::uint64_t evlr = Load<std::uint64_t>(b.data() + 235);
            if (evlr > pointOffset && evlr < dataEnd) dataEnd = evlr;
        }
        std::size_t at = headerSize;
        bool found = false;
        for (std::uint32_t i = 0; i < vlrs && at + 54 <= b.size(); ++i) {
            const std::uint16_t length = Load<std::uint16_t>(b.data() + at + 20);
            if (FixedString(b.data() + at + 2, 16) == laz::kLaszipUserId && Load<std::uint16_t>(b.data() + at + 18) == laz::kLaszipRecordId) {
                auto vlr = laz::ParseLaszipVlr(std::span(b).subspan(at + 54, length), name);
                if (!vlr) return Fail(vlr.error());
                s.vlr = *vlr;
                found = true;
            }
            at += 54 + length;
        }
        if (!found) return Fail(name + ": no LASzip VLR");
        ByteSource source = ByteSource::Memory(b);
        auto table = laz::ReadChunkTable(source, pointOffset, dataEnd, s.vlr, s.pointCount, name, {});
        if (!table) return Fail(table.error());
        s.table = *table;
        return s;
    }
};

}  // namespace lucent::io::test
