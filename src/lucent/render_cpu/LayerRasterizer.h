#pragma once
// The CPU renderer's second rasterizer: draws each layer straight into a frame-sized
// depth buffer, one layer at a time per thread, with nothing binned in between.
//
// Why a second one: TiledRasterizer bins every draw into 32-byte records and reads them
// back (64 bytes of memory traffic per draw), which pays where a point is drawn in many
// layers (it is projected and shaded once per batch, not once per layer) but is most of
// the cost where draws are about as many as points (natural density: each point in one
// subset, and 100M points means 100M records). Here a draw is projected and
// min-stored at once; the buffer's points are in Morton order within each subset, so
// consecutive draws land on nearby pixels and the frame's lines stay in cache.
//
// The same rules as TiledRasterizer, so the same sums bit for bit: the z-test is an
// integer min of (depth bits << 32 | buffer index), so ties go to the splat stored first,
// which is the tile pass's "drawn first"; a layer adds each pixel it covers once.
//
// A pixel holds only its depth key; the colour of the splat a layer finally shows there is
// computed when the layer is added to the sums, from the buffer index in the key. So a
// splat hidden in its layer is never shaded, and the z-test's lines hold 8 pixels.
//
// Threads take whole layers; each has its own frame (the depth keys, 8 bytes a pixel),
// list of touched pixels (4 bytes a pixel) and sums (16 bytes a pixel, 4 more with a
// per-pixel background), added into the caller's TiledSums at the end of the call. So 28
// bytes a pixel per thread, ~58 MB at 1920x1080, kept between calls.
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "lucent/core/Cancel.h"
#include "lucent/core/LargeVector.h"
#include "lucent/render_cpu/TiledRasterizer.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/spbr/SplatRules.h"

namespace lucent::render_cpu {

class LayerRasterizer {
public:
    // Draws `layers` and adds their images to `sums` (already Reset to the image size),
    // as TiledRasterizer::Draw does; `progress` gets the fraction of layers done, and
    // `cancel` is polled per layer (a cancelled call leaves part of the layers in `sums`).
    void Draw(const spbr::SplatBuffer& buffer, const spbr::SplatConstants& c, std::span<const Layer> layers, int threads,
              TiledSums& sums, RasterStats& stats, const std::function<void(double)>& progress = {},
              const CancelToken* cancel = nullptr);

    // Bytes held between calls (the threads' frames).
    std::size_t MemoryBytes() const;
    // Bytes of one thread's frame for an image of `pixels` pixels (what MemoryBytes grows by).
    static std::size_t FrameBytes(std::size_t pixels, bool perPixelBackground) {
        return pixels * (sizeof(std::uint64_t) + 4 + 16 + (perPixelBackground ? 4 : 0));
    }

private:
    // One thread's state; pixels are in TiledSums' tile-by-tile order.
    struct Frame {
        LargeVector<std::uint64_t> keys;     // depth bits << 32 | buffer index; kEmptyKey where nothing is drawn
        LargeVector<std::uint32_t> touched;  // pixels the current layer covered
        LargeVector<std::uint32_t> sums;     // R, G, B, coverage per pixel, over this call's layers
        LargeVector<std::uint32_t> weights;  // sum of K per pixel; empty without a per-pixel background
        std::vector<std::uint8_t> tileUsed;  // per tile: sums not all zero
        bool cleared = false;                // keys empty and sums zero (set by its thread)
    };
    void DrawLayer(const spbr::SplatBuffer& buffer, const spbr::SplatConstants& c, const Layer& layer, int tilesX,
                   Frame& frame, std::size_t& pixelWrites) const;
    void AddLayer(const spbr::SplatBuffer& buffer, const spbr::SplatConstants& c, std::size_t covered, Frame& frame) const;

    std::vector<Frame> frames_;
};

}  // namespace lucent::render_cpu
