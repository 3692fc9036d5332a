#pragma once
// What a LAZ compressor does to one chunk, behind one virtual call per chunk: the
// pointwise compressors (1, 2) and the layered one (3) lay chunks out differently, and
// each is chosen from the LASzip VLR by LazRegistry. A codec object is made once per
// thread and reused for every chunk that thread handles, so models are allocated once.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "lucent/core/Result.h"

namespace lucent::io::laz {

// What the caller will use of each record. Layered chunks skip the layers of fields
// nobody needs (LASzip's selective decompression); skipped fields are zero in every
// record. Pointwise chunks must decode everything and ignore it. x, y, the return
// numbers and the scanner channel share a layer that is always decoded.
struct ChunkRequest {
    bool z = true, classification = true, flags = true, intensity = true, scanAngle = true, userData = true,
         pointSource = true, gpsTime = true, rgb = true, nir = true, extraBytes = true;
};

class ChunkDecoder {
public:
    virtual ~ChunkDecoder() = default;
    // Decodes `count` records (of the VLR's record length, back to back) into `out` from
    // the chunk starting at bytes[0]. `bytes` ends at the chunk's end when the chunk table
    // gives it, else at the end of the point data (sequential reading). `out` is grown
    // as points decode, never to `count` records before the bytes have shown them to
    // exist (a lying count must not allocate); on success it holds exactly `count`.
    // Returns the chunk's length as decoded, or an error without the file name (the
    // caller adds it and the chunk's index): "truncated after 1200 of 50000 points".
    virtual Result<std::size_t> Decode(std::span<const std::uint8_t> bytes, std::size_t count,
                                       std::vector<std::uint8_t>& out) = 0;
};

class ChunkEncoder {
public:
    virtual ~ChunkEncoder() = default;
    // Appends one chunk coding the `count` records at `records` (back to back) to `out`.
    virtual void Encode(const std::uint8_t* records, std::size_t count, std::vector<std::uint8_t>& out) = 0;
};

}  // namespace lucent::io::laz
