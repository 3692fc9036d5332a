#pragma once
// The points as the GPU stores them: 16 + 4 bytes per point, in the order of the
// SplatBuffer (so the subsets stay contiguous ranges and gl_VertexID is the splat index).
//
//   4 x uint16  position quantised in its chunk's box (x, y, z), w = 1 if it has a normal
//   2 x snorm16 octahedral unit normal
//   4 x unorm8  colour, RGBA8 (the SplatBuffer's 0xAABBGGRR)
//
// and, as a second vertex stream, the splat's 32-bit size-draw key (4 bytes per point).
//
// A chunk is kChunkPoints consecutive splats; its box (min and step, float offsets from
// the cloud origin) sits in a small table read by the vertex shader, 32 bytes a chunk.
// Splats are Morton-ordered within each (multiplicity, first subset) bucket, so a chunk
// covers a small region and 16 bits resolve it finely; a chunk that straddles two
// buckets spans the cloud and falls back to cloud extent / 65535.
//
// Memory: 20 bytes per point + 32 / kChunkPoints: 100M points take 2.0 GB (1.86 GiB).
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lucent/spbr/SplatBuffer.h"

namespace lucent::render_gpu {

inline constexpr int kChunkShift = 10;
inline constexpr std::size_t kChunkPoints = std::size_t(1) << kChunkShift;

struct PackedSplat {
    std::uint16_t position[4];  // quantised x, y, z; [3] = 1 if the point has a normal
    std::int16_t octNormal[2];
    std::uint32_t rgba;
};
static_assert(sizeof(PackedSplat) == 16);

struct ChunkBox {
    float min[4];   // xyz: the box corner (offset from the cloud origin); w unused
    float step[4];  // xyz: world units per quantisation step; w unused
};
static_assert(sizeof(ChunkBox) == 32);

struct PackedSplats {
    std::vector<PackedSplat> splats;
    std::vector<std::uint32_t> drawKeys;  // the splats' size-draw keys, a second vertex stream
    std::vector<ChunkBox> chunks;  // ceil(splats / kChunkPoints)
    Eigen::Vector3f boundsMin{0, 0, 0}, boundsMax{0, 0, 0};  // of all splats, local
    std::size_t MemoryBytes() const {
        return splats.size() * sizeof(PackedSplat) + drawKeys.size() * sizeof(std::uint32_t) + chunks.size() * sizeof(ChunkBox);
    }
};

// Packs the splats of `buffer` (same order). Pure CPU work, testable without GL.
PackedSplats PackSplats(const spbr::SplatBuffer& buffer);

// Octahedral encoding of a unit vector (Meyer et al. 2010) in snorm16, and its inverse.
std::array<std::int16_t, 2> OctEncode(const Eigen::Vector3f& n);
Eigen::Vector3f OctDecode(std::int16_t u, std::int16_t v);

// The position a packed splat decodes to, exactly as the vertex shader does.
Eigen::Vector3f DecodePosition(const PackedSplats& packed, std::size_t index);

}  // namespace lucent::render_gpu
