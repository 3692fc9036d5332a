#include "lucent/render_cpu/TiledRasterizer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <mutex>

#include <omp.h>

#include "lucent/core/Check.h"
#include "lucent/core/Random.h"
#include "lucent/render_cpu/SplatBlock.h"

namespace lucent::render_cpu {

using spbr::kColourScale;
using spbr::Splat;
using spbr::SplatBuffer;
using spbr::SplatConstants;

using namespace detail;

namespace {

constexpr int kTile = TiledSums::kTile;

// The per-thread state of the tile pass.
struct alignas(64) TileScratch {
    std::uint64_t keys[TiledSums::kTilePixels];     // depth bits << 32 | record in the tile
    std::uint32_t touched[TiledSums::kTilePixels + 1];  // pixels this layer wrote
    std::vector<std::size_t> offsets;              // per boundary, into the tile's records
    TileScratch() { std::fill(std::begin(keys), std::end(keys), kEmptyKey); }
};

}  // namespace

void TiledSums::Reset(int width, int height, bool weights) {
    width_ = width, height_ = height;
    tilesX_ = (width + kTile - 1) / kTile;
    tilesY_ = (height + kTile - 1) / kTile;
    const std::size_t values = std::size_t(TileCount()) * kTilePixels * 4;
    if (values_.size() != values) {
        values_.resize(values);  // uninitialised: each tile is cleared on first write
        tileEpoch_.assign(std::size_t(TileCount()), 0);
        epoch_ = 0;
    }
    weights_.resize(weights ? values / 4 : 0);  // cleared with its tile, as the values are
    if (++epoch_ == 0) {  // wrapped: forget every tile
        std::fill(tileEpoch_.begin(), tileEpoch_.end(), 0);
        epoch_ = 1;
    }
}

std::uint32_t* TiledSums::WritableTile(int t) {
    std::uint32_t* tile = values_.data() + std::size_t(t) * kTilePixels * 4;
    if (tileEpoch_[std::size_t(t)] != epoch_) {
        std::fill(tile, tile + kTilePixels * 4, 0u);
        if (!weights_.empty()) std::fill_n(weights_.data() + std::size_t(t) * kTilePixels, kTilePixels, 0u);
        tileEpoch_[std::size_t(t)] = epoch_;
    }
    return tile;
}

std::uint32_t* TiledSums::WritableWeights(int t) {
    if (weights_.empty()) return nullptr;
    WritableTile(t);
    return weights_.data() + std::size_t(t) * kTilePixels;
}

const std::uint32_t* TiledSums::WeightsOrNull(int t) const {
    if (weights_.empty() || tileEpoch_[std::size_t(t)] != epoch_) return nullptr;
    return weights_.data() + std::size_t(t) * kTilePixels;
}

const std::uint32_t* TiledSums::TileOrNull(int t) const {
    if (tileEpoch_[std::size_t(t)] != epoch_) return nullptr;
    return values_.data() + std::size_t(t) * kTilePixels * 4;
}

std::size_t TiledRasterizer::MemoryBytes() const { return records_.capacity() * sizeof(Record); }

void TiledRasterizer::Draw(const SplatBuffer& buffer, const SplatConstants& c, std::span<const Layer> layers,
                           int threads, TiledSums& sums, RasterStats& stats, const std::function<void(double)>& progress,
                           const CancelToken* cancel) {
    LUCENT_CHECK(sums.Width() == c.width && sums.Height() == c.height);
    LUCENT_CHECK(buffer.splats.size() < std::numeric_limits<std::uint32_t>::max());
    LUCENT_CHECK(c.width <= 32768 && c.height <= 32768);  // square corners are 16 bits in the records
    // Batches of consecutive layers, each at most batchDraws_ draws (at least one layer).
    std::vector<std::size_t> batchStart{0};
    std::size_t batchDraws = 0;
    for (std::size_t l = 0; l < layers.size(); ++l) {
        std::size_t draws = 0;
        for (const auto& r : layers[l].ranges) draws += r.end - r.begin;
        if (batchDraws > 0 && batchDraws + draws > batchDraws_) {
            batchStart.push_back(l);
            batchDraws = 0;
        }
        batchDraws += draws;
        stats.draws += draws;
    }
    batchStart.push_back(layers.size());
    const std::size_t batches = batchStart.size() - 1;
    for (std::size_t b = 0; b < batches; ++b) {
        if (IsCancelled(cancel)) return;
        const auto batch = layers.subspan(batchStart[b], batchStart[b + 1] - batchStart[b]);
        DrawBatch(buffer, c, batch, threads, sums, stats, [&](double tileFraction) {
            if (progress) progress((double(b) + tileFraction) / double(batches));
        }, cancel);
    }
}

void TiledRasterizer::DrawBatch(const SplatBuffer& buffer, const SplatConstants& c, std::span<const Layer> layers,
                                int threads, TiledSums& sums, RasterStats& stats,
                                const std::function<void(double)>& tileDone, const CancelToken* cancel) {
    // The splats to bin: the union of the layers' ranges, as ascending disjoint spans.
    std::vector<IndexRange> spans;
    std::vector<std::size_t> boundaries;  // every range's begin and end, sorted, unique
    for (const Layer& layer : layers)
        for (const IndexRange& r : layer.ranges) {
            if (r.begin >= r.end) continue;
            spans.push_back(r);
            boundaries.push_back(r.begin);
            boundaries.push_back(r.end);
        }
    if (spans.empty()) return;
    std::sort(spans.begin(), spans.end(), [](const IndexRange& a, const IndexRange& b) { return a.begin < b.begin; });
    std::size_t merged = 0;
    for (std::size_t i = 1; i < spans.size(); ++i) {
        if (spans[i].begin <= spans[merged].end) spans[merged].end = std::max(spans[merged].end, spans[i].end);
        else spans[++merged] = spans[i];
    }
    spans.resize(merged + 1);
    std::size_t total = 0;
    for (const auto& s : spans) total += s.end - s.begin;
    std::sort(boundaries.begin(), boundaries.end());
    boundaries.erase(std::unique(boundaries.begin(), boundaries.end()), boundaries.end());
    auto boundaryOf = [&](std::size_t index) {
        return std::size_t(std::lower_bound(boundaries.begin(), boundaries.end(), index) - boundaries.begin());
    };
    // Each layer's ranges as pairs of boundary numbers.
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> layerBounds(layers.size());
    for (std::size_t l = 0; l < layers.size(); ++l)
        for (const IndexRange& r : layers[l].ranges)
            if (r.begin < r.end) layerBounds[l].push_back({boundaryOf(r.begin), boundaryOf(r.end)});

    const int tiles = sums.TileCount();
    const int tilesX = sums.TilesX();
    // Everything the regions below write is allocated here, outside them, so that no
    // exception can be thrown inside one.
    const std::size_t slices = std::size_t(std::max(threads, 1));
    counts_.resize(slices);
    for (auto& counts : counts_) counts.assign(std::size_t(tiles), 0);
    tileStart_.assign(std::size_t(tiles) + 1, 0);

    // Binning: count per (slice, tile), place, then write; within a tile the records keep
    // buffer order (slices are consecutive and placed in order). One slice per loop
    // iteration, so both passes see the same slices whatever team OpenMP gives each.
    // Visits the splats from the first-th to the last-th of the spans that cover a pixel,
    // as (block, slot in it, buffer index, tile columns tx0..tx1, rows ty0..ty1); with
    // `shade`, the block also holds everything a record needs.
    auto forEachCovered = [&](std::size_t first, std::size_t last, bool shade, auto&& visit) {
        SplatBlock block;
        ForEachBlockInSpans(spans, first, last, SplatBlock::kSize, [&](std::size_t begin, int n) {
            const Splat* splats = buffer.splats.data() + begin;
            ProjectBlock(block, splats, n, c, shade);
            if (shade) ShadeBlock(block, splats, c);
            for (int i = 0; i < n; ++i) {
                if (block.x0[i] >= block.x1[i] || block.y0[i] >= block.y1[i]) continue;
                visit(block, i, begin + std::size_t(i), block.x0[i] / kTile, (block.x1[i] - 1) / kTile,
                      block.y0[i] / kTile, (block.y1[i] - 1) / kTile);
            }
        });
    };
    const auto sliceOf = [&](std::size_t u) { return std::pair{total * u / slices, total * (u + 1) / slices}; };
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (std::size_t u = 0; u < slices; ++u) {
        const auto [first, last] = sliceOf(u);
        auto& counts = counts_[u];
        forEachCovered(first, last, false, [&](const SplatBlock&, int, std::size_t, int tx0, int tx1, int ty0, int ty1) {
            for (int ty = ty0; ty <= ty1; ++ty)
                for (int tx = tx0; tx <= tx1; ++tx) ++counts[std::size_t(ty * tilesX + tx)];
        });
    }
    if (IsCancelled(cancel)) return;
    std::size_t at = 0;
    for (int tile = 0; tile < tiles; ++tile) {
        tileStart_[std::size_t(tile)] = at;
        for (std::size_t u = 0; u < slices; ++u) {
            auto& sliceCounts = counts_[u];
            const std::size_t n = sliceCounts[std::size_t(tile)];
            sliceCounts[std::size_t(tile)] = std::uint32_t(at);  // now this slice's write position
            at += n;
        }
    }
    tileStart_[std::size_t(tiles)] = at;
    LUCENT_CHECK(at < std::numeric_limits<std::uint32_t>::max());
    records_.resize(at);
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (std::size_t u = 0; u < slices; ++u) {
        const auto [first, last] = sliceOf(u);
        auto& counts = counts_[u];
        forEachCovered(first, last, true, [&](const SplatBlock& b, int slot, std::size_t i, int tx0, int tx1, int ty0, int ty1) {
            const Record record{OrderedBits(b.depth[slot]), std::uint32_t(i),
                                b.colour[slot] | std::uint64_t(b.side[slot]) << 48 | std::uint64_t(b.shiftX[slot]) << 56 |
                                    std::uint64_t(b.shiftY[slot]) << 57,
                                b.pHigh[slot], std::uint16_t(b.squareX[slot] + kCornerBias),
                                std::uint16_t(b.squareY[slot] + kCornerBias), buffer.splats[i].drawKey, b.weight[slot]};
            for (int ty = ty0; ty <= ty1; ++ty)
                for (int tx = tx0; tx <= tx1; ++tx) records_[counts[std::size_t(ty * tilesX + tx)]++] = record;
        });
    }
    if (IsCancelled(cancel)) return;

    // The tile pass: each tile draws every layer of the batch with its own depth buffer.
    // The per-thread scratch is allocated before the region (a thread uses the one of its
    // number); `cancel` is polled per tile, and a cancelled pass skips the tiles left.
    std::vector<TileScratch> scratches(slices);
    for (TileScratch& scratch : scratches) scratch.offsets.resize(boundaries.size());
    std::mutex progressMutex;
    int tilesDone = 0;
    std::size_t pixelWrites = 0;
#pragma omp parallel num_threads(threads) reduction(+ : pixelWrites)
    {
        TileScratch& scratch = scratches[std::size_t(omp_get_thread_num())];
        std::uint64_t* keys = scratch.keys;
        std::uint32_t* touched = scratch.touched;
        std::size_t* offsets = scratch.offsets.data();
#pragma omp for schedule(dynamic, 1)
        for (int tile = 0; tile < tiles; ++tile) {
            const std::size_t recBegin = tileStart_[std::size_t(tile)], recEnd = tileStart_[std::size_t(tile) + 1];
            if (recBegin == recEnd) continue;
            if (IsCancelled(cancel)) continue;
            const Record* recs = records_.data();
            // Where each boundary falls in this tile's records (both ascending).
            std::size_t r = recBegin;
            for (std::size_t b = 0; b < boundaries.size(); ++b) {
                while (r < recEnd && recs[r].index < boundaries[b]) ++r;
                offsets[b] = r;
            }
            const int tx0 = (tile % tilesX) * kTile, ty0 = (tile / tilesX) * kTile;
            const int tx1 = std::min(tx0 + kTile, c.width), ty1 = std::min(ty0 + kTile, c.height);
            std::uint32_t* tileSums = sums.WritableTile(tile);
            std::uint32_t* tileWeights = sums.WritableWeights(tile);  // null without a per-pixel background
            for (std::size_t l = 0; l < layers.size(); ++l) {
                const spbr::SplatSizeDraw draw(c.seed, layers[l].subset);
                std::size_t n = 0;
                for (const auto& [bBegin, bEnd] : layerBounds[l]) {
                    for (std::size_t k = offsets[bBegin]; k < offsets[bEnd]; ++k) {
                        const Record& rec = recs[k];
                        const bool larger = draw(rec.drawKey) < rec.pHigh;
                        const int side = int((rec.packed >> 48) & 0xFF) + larger;
                        if (side == 0) continue;
                        const int x0 = int(rec.x0) - kCornerBias - (larger ? int((rec.packed >> 56) & 1) : 0);
                        const int y0 = int(rec.y0) - kCornerBias - (larger ? int((rec.packed >> 57) & 1) : 0);
                        const int xa = std::max(x0, tx0), xb = std::min(x0 + side, tx1);
                        const int ya = std::max(y0, ty0), yb = std::min(y0 + side, ty1);
                        const std::uint64_t key = std::uint64_t(rec.depthKey) << 32 | std::uint64_t(k - recBegin);
                        for (int y = ya; y < yb; ++y) {
                            for (int x = xa; x < xb; ++x) {
                                const int px = (y - ty0) * kTile + (x - tx0);
                                const std::uint64_t old = keys[px];
                                const bool nearer = key < old;
                                keys[px] = nearer ? key : old;  // branch-free: the test is unpredictable
                                pixelWrites += nearer;
                                touched[n] = std::uint32_t(px);
                                n += old == kEmptyKey;
                            }
                        }
                    }
                }
                // Add what the layer shows to the sums and clear only what it wrote; the
                // sum of K in its own loop, so the uniform background's loop stays as it was.
                const auto addLayer = [&](auto withWeights) {
                    for (std::size_t t = 0; t < n; ++t) {
                        const std::uint32_t px = touched[t];
                        const Record& shown = recs[recBegin + std::uint32_t(keys[px])];
                        const std::uint64_t col = shown.packed;
                        std::uint32_t* sum = tileSums + std::size_t(px) * 4;
                        sum[0] += std::uint32_t(col & 0xFFFF);
                        sum[1] += std::uint32_t((col >> 16) & 0xFFFF);
                        sum[2] += std::uint32_t((col >> 32) & 0xFFFF);
                        sum[3] += 1;
                        if constexpr (decltype(withWeights)::value) tileWeights[px] += shown.weight;
                        keys[px] = kEmptyKey;
                    }
                };
                if (tileWeights) addLayer(std::true_type{});
                else addLayer(std::false_type{});
            }
            if (tileDone) {
                std::lock_guard lock(progressMutex);
                tileDone(double(++tilesDone) / double(tiles));
            }
        }
    }
    stats.pixelWrites += pixelWrites;
}

}  // namespace lucent::render_cpu
