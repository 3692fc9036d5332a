#pragma once
// The CPU renderer's rasterizer: draws "layers" of splats, each layer opaquely with its own
// depth buffer, and adds each layer's image to per-pixel integer sums. An SPBR subset is
// one layer; the opaque baseline is one layer holding every point.
//
// Why tiles: a subset of a 10M-point cloud scatters its 100k points over the whole
// frame, so an image-sized depth buffer costs a cache miss per point per subset (the
// frame's depth, colour and sums are ~25 MB at 1280x720, far beyond L2). Instead the
// points of a batch of layers are projected once and binned into 64x64-pixel tiles
// (keeping buffer order within a tile), then each tile draws all its layers with a depth
// buffer that stays in L1 (4096 x 8 bytes) and sums that stay in L2.
//
// A splat is shaded when it is binned (Eqs. 2, 6, 7 depend on the point, the eye and the
// light, not on the subset), so a point drawn in m subsets is shaded once per batch. Depth
// and the record's place in its tile are packed into one 64-bit key (the depth's bits,
// flipped to sort like floats, above), so the z-test is one integer min and ties go to the
// splat drawn first (records keep buffer order); the colour is read only for the pixels a
// layer finally shows.
//
// Images do not depend on the thread count: every pixel sees the same splats in the same
// order whichever thread draws its tile.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "lucent/camera/Camera.h"
#include "lucent/core/Cancel.h"
#include "lucent/core/LargeVector.h"
#include "lucent/spbr/FrameSettings.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/spbr/SplatRules.h"
#include "lucent/shading/Shading.h"

namespace lucent::render_cpu {

// Per-pixel sums of layer images, stored tile by tile (64 x 64 pixels, 4 values each:
// R, G, B in 16-bit units and the number of layers covering). A tile is cleared the
// first time it is written after Reset, so starting an image costs nothing up front.
// With weights (a per-pixel background), a fifth sum per pixel, kept apart: the sum of
// the shown splats' K (Eq. 7) in 16-bit units, 4 more bytes per pixel.
class TiledSums {
public:
    static constexpr int kTile = 64;
    static constexpr int kTilePixels = kTile * kTile;

    void Reset(int width, int height, bool weights = false);
    int Width() const { return width_; }
    int Height() const { return height_; }
    int TilesX() const { return tilesX_; }
    int TileCount() const { return tilesX_ * tilesY_; }
    // Sums of tile t, cleared first if this image has not written it yet.
    std::uint32_t* WritableTile(int t);
    // Sums of tile t, or null where nothing was drawn since Reset.
    const std::uint32_t* TileOrNull(int t) const;
    // The K sums of tile t (clearing the tile first as WritableTile does); null without weights.
    std::uint32_t* WritableWeights(int t);
    // The K sums of tile t, or null where nothing was drawn since Reset or without weights.
    const std::uint32_t* WeightsOrNull(int t) const;
    // Visits every pixel as (pixel index in row-major image order, its 4 sums or null).
    template <class F>
    void ForEachPixelOfRow(int y, F&& visit) const {
        const int ty = y / kTile, ly = y % kTile;
        for (int tx = 0; tx < tilesX_; ++tx) {
            const std::uint32_t* tile = TileOrNull(ty * tilesX_ + tx);
            const int x0 = tx * kTile, x1 = std::min(x0 + kTile, width_);
            for (int x = x0; x < x1; ++x)
                visit(std::size_t(y) * std::size_t(width_) + std::size_t(x),
                      tile ? tile + std::size_t(ly * kTile + (x - x0)) * 4 : nullptr);
        }
    }

private:
    int width_ = 0, height_ = 0, tilesX_ = 0, tilesY_ = 0;
    LargeVector<std::uint32_t> values_;
    LargeVector<std::uint32_t> weights_;  // 1 per pixel, tile by tile; empty without weights
    std::vector<std::uint32_t> tileEpoch_;
    std::uint32_t epoch_ = 0;
};

struct IndexRange {
    std::size_t begin = 0, end = 0;
};

// One opaque image: the splats of `ranges` (ascending, disjoint), drawn in that order.
// `subset` seeds the draw of each splat's k x k size, as in SplatSide.
struct Layer {
    int subset = 0;
    std::vector<IndexRange> ranges;
};

struct RasterStats {
    std::size_t draws = 0;        // point draws (a point counts once per layer it is in)
    std::size_t pixelWrites = 0;  // depth tests passed
};

class TiledRasterizer {
public:
    // Layers are drawn in batches of about this many point draws, which bounds the binned
    // records (kRecordBytes each) whatever the cloud size.
    static constexpr std::size_t kDefaultBatchDraws = std::size_t(16) << 20;
    static constexpr std::size_t kRecordBytes = 32;  // per binned draw
    explicit TiledRasterizer(std::size_t batchDraws = kDefaultBatchDraws) : batchDraws_(batchDraws) {}

    // Draws `layers` and adds their images to `sums` (already Reset to the image size).
    // `progress` gets the fraction done. `cancel` is polled before each batch, between its
    // binning passes and per tile; once it is seen the call returns with `sums` and
    // `stats` holding part of the layers (unspecified which): callers check the token.
    void Draw(const spbr::SplatBuffer& buffer, const spbr::SplatConstants& c, std::span<const Layer> layers, int threads,
              TiledSums& sums, RasterStats& stats, const std::function<void(double)>& progress = {},
              const CancelToken* cancel = nullptr);

    // Bytes held between calls (the binned records of the largest batch so far).
    std::size_t MemoryBytes() const;

private:
    // One splat binned into one tile, with what its draws need precomputed: its side is
    // `side` or side + 1 (when the subset's random draw is below pHigh), its square starts
    // at (x0, y0) - kCornerBias, minus 1 on an axis whose `shift` bit is set when the side
    // is side + 1. A binned square reaches the image, so its corner lies in
    // [-256, 32768]: biased, it fits 16 bits for every image size the CLI allows.
    static constexpr int kCornerBias = 256;
    struct Record {
        std::uint32_t depthKey;    // depth as order-preserving bits
        std::uint32_t index;       // in the buffer
        std::uint64_t packed;      // colour (48 bits) | side << 48 | shift x << 56 | shift y << 57
        float pHigh;
        std::uint16_t x0, y0;
        std::uint32_t drawKey;     // the splat's, for its size draws
        std::uint32_t weight;      // K in 16-bit units with a per-pixel background, else 0
    };
    static_assert(sizeof(Record) == kRecordBytes);
    void DrawBatch(const spbr::SplatBuffer& buffer, const spbr::SplatConstants& c, std::span<const Layer> layers, int threads,
                   TiledSums& sums, RasterStats& stats, const std::function<void(double)>& tileDone,
                   const CancelToken* cancel);

    std::size_t batchDraws_;
    LargeVector<Record> records_;                   // tile by tile, buffer order within a tile
    std::vector<std::size_t> tileStart_;            // per tile, into the records
    std::vector<std::vector<std::uint32_t>> counts_;  // per slice of the splats, per tile
};

}  // namespace lucent::render_cpu
