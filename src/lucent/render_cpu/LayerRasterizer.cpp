#include "lucent/render_cpu/LayerRasterizer.h"

#include <algorithm>
#include <limits>
#include <mutex>

#include <omp.h>

#include "lucent/core/Check.h"
#include "lucent/render_cpu/SplatBlock.h"

namespace lucent::render_cpu {

using detail::kEmptyKey;
using spbr::Splat;
using spbr::SplatBuffer;
using spbr::SplatConstants;

namespace {

constexpr int kTile = TiledSums::kTile;
constexpr int kTileShift = 12;  // log2(kTilePixels)
static_assert(TiledSums::kTilePixels == 1 << kTileShift && kTile == 64);

// Pixel (x, y) in TiledSums' order: tile by tile, rows of 64 within a tile.
inline std::uint32_t PixelIndex(int x, int y, int tilesX) {
    return std::uint32_t((y >> 6) * tilesX + (x >> 6)) << kTileShift | std::uint32_t(y & 63) << 6 | std::uint32_t(x & 63);
}

// A projected block ready for the z-test. A square of one pixel (most of them at natural
// density) draws `key` at `pixel`; an empty one draws kEmptyKey at the frame's spare pixel
// (one past its last), which changes nothing: so neither takes a branch. A square of more
// pixels (`several`) is drawn pixel by pixel.
struct BlockDraws {
    std::uint64_t key[detail::SplatBlock::kSize];
    std::uint32_t pixel[detail::SplatBlock::kSize];
    bool several[detail::SplatBlock::kSize];
};

LUCENT_VECTOR_CLONES void SetDraws(BlockDraws& draws, const detail::SplatBlock& block, std::size_t begin, int tilesX,
                                   std::uint32_t spare) {
    for (int i = 0; i < detail::SplatBlock::kSize; ++i) {
        const int w = block.x1[i] - block.x0[i], h = block.y1[i] - block.y0[i];
        const bool empty = (w <= 0) | (h <= 0);
        draws.several[i] = (!empty) & ((w > 1) | (h > 1));
        draws.key[i] = empty ? kEmptyKey : std::uint64_t(detail::OrderedBits(block.depth[i])) << 32 | (begin + std::size_t(i));
        draws.pixel[i] = empty ? spare : PixelIndex(block.x0[i], block.y0[i], tilesX);
    }
}

}  // namespace

std::size_t LayerRasterizer::MemoryBytes() const {
    std::size_t bytes = 0;
    for (const Frame& f : frames_)
        bytes += f.keys.capacity() * sizeof(std::uint64_t) + (f.touched.capacity() + f.sums.capacity() + f.weights.capacity()) * 4;
    return bytes;
}

void LayerRasterizer::Draw(const SplatBuffer& buffer, const SplatConstants& c, std::span<const Layer> layers, int threads,
                           TiledSums& sums, RasterStats& stats, const std::function<void(double)>& progress,
                           const CancelToken* cancel) {
    LUCENT_CHECK(sums.Width() == c.width && sums.Height() == c.height);
    LUCENT_CHECK(buffer.splats.size() < std::numeric_limits<std::uint32_t>::max());
    for (const Layer& layer : layers)
        for (const IndexRange& r : layer.ranges) stats.draws += r.end - r.begin;
    if (layers.empty()) return;
    const int tiles = sums.TileCount(), tilesX = sums.TilesX();
    const std::size_t pixels = std::size_t(tiles) * TiledSums::kTilePixels;
    const bool weights = c.perPixelBackground;
    // Everything the regions below write is allocated here, outside them, so that no
    // exception can be thrown inside one; a frame is filled by the thread that uses it.
    const int team = std::max(1, std::min(threads, int(layers.size())));
    frames_.resize(std::size_t(team));
    for (Frame& f : frames_) {
        if (f.keys.size() == pixels + 1 && f.weights.size() == (weights ? pixels : 0)) continue;
        f.keys.resize(pixels + 1);  // the last: a spare that empty squares draw to
        f.touched.resize(pixels + 1);  // a layer covering every pixel still writes one past
        f.sums.resize(pixels * 4);
        f.weights.resize(weights ? pixels : 0);
        f.tileUsed.assign(std::size_t(tiles), 0);
        f.cleared = false;
    }

    std::mutex progressMutex;
    std::size_t layersDone = 0, pixelWrites = 0;
#pragma omp parallel num_threads(team) reduction(+ : pixelWrites)
    {
        Frame& frame = frames_[std::size_t(omp_get_thread_num())];
        if (!frame.cleared) {
            std::fill(frame.keys.begin(), frame.keys.end(), kEmptyKey);
            std::fill(frame.sums.begin(), frame.sums.end(), 0u);
            std::fill(frame.weights.begin(), frame.weights.end(), 0u);
            frame.cleared = true;
        }
#pragma omp for schedule(dynamic, 1)
        for (std::size_t l = 0; l < layers.size(); ++l) {
            if (IsCancelled(cancel)) continue;
            DrawLayer(buffer, c, layers[l], tilesX, frame, pixelWrites);
            if (progress) {
                std::lock_guard lock(progressMutex);
                progress(double(++layersDone) / double(layers.size()));
            }
        }
    }
    stats.pixelWrites += pixelWrites;

    // The frames' sums into the caller's, tile by tile; each frame's tile is zeroed as it
    // is added, so the frames start the next call clear.
#pragma omp parallel for schedule(dynamic, 8) num_threads(std::max(threads, 1))
    for (int t = 0; t < tiles; ++t) {
        for (Frame& frame : frames_) {
            if (!frame.cleared || !frame.tileUsed[std::size_t(t)]) continue;
            frame.tileUsed[std::size_t(t)] = 0;
            const std::size_t at = std::size_t(t) * TiledSums::kTilePixels;
            std::uint32_t* from = frame.sums.data() + at * 4;
            std::uint32_t* to = sums.WritableTile(t);
            for (int v = 0; v < TiledSums::kTilePixels * 4; ++v) to[v] += from[v], from[v] = 0;
            if (!weights) continue;
            std::uint32_t* fromK = frame.weights.data() + at;
            std::uint32_t* toK = sums.WritableWeights(t);
            for (int v = 0; v < TiledSums::kTilePixels; ++v) toK[v] += fromK[v], fromK[v] = 0;
        }
    }
}

void LayerRasterizer::DrawLayer(const SplatBuffer& buffer, const SplatConstants& c, const Layer& layer, int tilesX,
                                Frame& frame, std::size_t& pixelWrites) const {
    const spbr::SplatSizeDraw sizeDraw(c.seed, layer.subset);
    std::uint64_t* keys = frame.keys.data();
    std::uint32_t* touched = frame.touched.data();
    std::size_t n = 0, writes = 0;
    const std::uint32_t spare = std::uint32_t(frame.keys.size() - 1);
    // Software pipelined by one block: a block is projected and its pixels asked for,
    // then the block before it is drawn, so each pixel's cache miss has a block's work to
    // overlap with instead of none.
    detail::SplatBlock blocks[2];
    BlockDraws draws[2];
    int ready = -1;  // the block projected but not yet drawn
    const auto zTest = [&](std::uint32_t px, std::uint64_t key) {
        const std::uint64_t old = keys[px];
        keys[px] = std::min(key, old);  // branch-free: the test is unpredictable
        writes += key < old;
        touched[n] = px;
        n += (old == kEmptyKey) & (key != kEmptyKey);  // newly covered
    };
    const auto drawBlock = [&](const detail::SplatBlock& block, const BlockDraws& draw) {
        for (int i = 0; i < block.count; ++i) {
            if (!draw.several[i]) {
                zTest(draw.pixel[i], draw.key[i]);
                continue;
            }
            for (int y = block.y0[i]; y < block.y1[i]; ++y)
                for (int x = block.x0[i]; x < block.x1[i]; ++x) zTest(PixelIndex(x, y, tilesX), draw.key[i]);
        }
    };
    detail::ForEachBlockInSpans(layer.ranges, 0, std::numeric_limits<std::size_t>::max(), detail::SplatBlock::kSize,
                                [&](std::size_t begin, int count) {
        const int next = ready == 0 ? 1 : 0;
        detail::ProjectBlockForSubset(blocks[next], buffer.splats.data() + begin, count, c, sizeDraw);
        SetDraws(draws[next], blocks[next], begin, tilesX, spare);
        for (int i = 0; i < count; ++i) __builtin_prefetch(keys + draws[next].pixel[i], 1);
        if (ready >= 0) drawBlock(blocks[ready], draws[ready]);
        ready = next;
    });
    if (ready >= 0) drawBlock(blocks[ready], draws[ready]);
    pixelWrites += writes;
    AddLayer(buffer, c, n, frame);
}

// Adds what the layer shows to the thread's sums and empties the pixels it covered: the
// splats shown are gathered 16 at a time and shaded together.
void LayerRasterizer::AddLayer(const SplatBuffer& buffer, const SplatConstants& c, std::size_t n, Frame& frame) const {
    constexpr int kBlock = detail::SplatBlock::kSize;
    std::uint64_t* keys = frame.keys.data();
    const std::uint32_t* touched = frame.touched.data();
    std::uint32_t* sums = frame.sums.data();
    std::uint32_t* weights = frame.weights.empty() ? nullptr : frame.weights.data();
    std::uint8_t* tileUsed = frame.tileUsed.data();
    detail::SplatBlock block;
    Splat shown[kBlock];
    for (std::size_t t = 0; t < n; t += kBlock) {
        const int count = int(std::min<std::size_t>(kBlock, n - t));
        // Ask for the pixels' keys and sums (a miss each) four blocks ahead, and for the
        // splats they show one block ahead.
        for (std::size_t a = t + 4 * kBlock; a < std::min(n, t + 5 * kBlock); ++a) {
            __builtin_prefetch(keys + touched[a], 1);
            __builtin_prefetch(sums + std::size_t(touched[a]) * 4, 1);
        }
        for (std::size_t a = t + kBlock; a < std::min(n, t + 2 * kBlock); ++a)
            __builtin_prefetch(buffer.splats.data() + std::uint32_t(keys[touched[a]]));
        for (int i = 0; i < count; ++i) shown[i] = buffer.splats[std::uint32_t(keys[touched[t + std::size_t(i)]])];
        detail::LocateAndShadeBlock(block, shown, count, c);
        for (int i = 0; i < count; ++i) {
            const std::uint32_t px = touched[t + std::size_t(i)];
            const std::uint64_t colour = block.colour[i];
            std::uint32_t* sum = sums + std::size_t(px) * 4;
            sum[0] += std::uint32_t(colour & 0xFFFF);
            sum[1] += std::uint32_t((colour >> 16) & 0xFFFF);
            sum[2] += std::uint32_t((colour >> 32) & 0xFFFF);
            sum[3] += 1;
            if (weights) weights[px] += block.weight[i];
            tileUsed[px >> kTileShift] = 1;
            keys[px] = kEmptyKey;
        }
    }
}

}  // namespace lucent::render_cpu
