#include "lucent/render_cpu/StochasticRenderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

#include "lucent/core/Check.h"

namespace lucent::render_cpu {

using spbr::FrameSettings;
using spbr::SplatBuffer;

namespace {

int ThreadCount(int requested) { return requested > 0 ? requested : omp_get_max_threads(); }

// Eq. 6 against a per-pixel background: the sums hold K * C_org and K, so
// C = (sum K C_org + C_bg (subsets - sum K)) / subsets, which is ResolveChannel with the
// sum of K in place of the coverage (an uncovered subset adds C_bg, as K = 0 would).
void ResolveOverPhoto(const TiledSums& sums, int subsetsDone, const ImageRGB& photo, int threads, ImageRGB& image) {
    LUCENT_CHECK(photo.width == sums.Width() && photo.height == sums.Height());
    const int width = sums.Width(), tilesX = sums.TilesX();
    constexpr int kTile = TiledSums::kTile;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int y = 0; y < sums.Height(); ++y) {
        const int ty = y / kTile, ly = y % kTile;
        for (int tx = 0; tx < tilesX; ++tx) {
            const std::uint32_t* tile = sums.TileOrNull(ty * tilesX + tx);
            const std::uint32_t* weights = sums.WeightsOrNull(ty * tilesX + tx);
            for (int x = tx * kTile; x < std::min((tx + 1) * kTile, width); ++x) {
                const std::size_t px = std::size_t(y) * std::size_t(width) + std::size_t(x);
                const std::size_t local = std::size_t(ly * kTile + (x - tx * kTile));
                const double weight = tile ? double(weights[local]) / double(spbr::kColourScale) : 0.0;
                for (int ch = 0; ch < 3; ++ch) {
                    const double colour = tile ? double(tile[local * 4 + std::size_t(ch)]) / double(spbr::kColourScale) : 0.0;
                    image.rgb[px * 3 + std::size_t(ch)] = float(
                        spbr::ResolveChannel(colour, weight, subsetsDone, double(photo.rgb[px * 3 + std::size_t(ch)])));
                }
            }
        }
    }
}

}  // namespace

StochasticRenderer::StochasticRenderer(const SplatBuffer& buffer) : buffer_(buffer) {}
StochasticRenderer::~StochasticRenderer() = default;

void StochasticRenderer::Begin(const FrameSettings& settings) {
    settings_ = settings;
    const std::size_t pixels = std::size_t(settings.Width()) * std::size_t(settings.Height());
    LUCENT_CHECK(pixels < std::numeric_limits<std::uint32_t>::max());
    threads_ = ThreadCount(settings.threads);
    sums_.Reset(settings.Width(), settings.Height(), settings.backgroundImage != nullptr);
    subsetsDone_ = 0;
    drawn_.assign(std::size_t(buffer_.repeat), false);
    stats_ = {};
}

void StochasticRenderer::RenderSubsets(int first, int count, const ProgressFn& progress, const CancelToken* cancel) {
    // 16-bit colour x L_R must fit the 32-bit sums.
    LUCENT_CHECK(buffer_.repeat <= 65536);
    first = std::max(first, buffer_.subsetBegin);
    const int last = std::min(first + count, buffer_.subsetEnd);
    if (last <= first || IsCancelled(cancel)) return;
    std::vector<Layer> layers;
    for (int j = first; j < last; ++j) {
        Layer& layer = layers.emplace_back();
        layer.subset = j;
        buffer_.ForEachRangeOfSubset(j, [&](std::size_t b, std::size_t e) { layer.ranges.push_back({b, e}); });
    }
    const auto layerDone = [&](double fraction) {
        if (progress) progress("rendering subsets", fraction);
    };
    const spbr::SplatConstants constants = spbr::MakeSplatConstants(buffer_, settings_);
    bool byLayers = choice_ == RasterizerChoice::Layers;
    if (choice_ == RasterizerChoice::Automatic) {
        // Layer by layer only with a layer for every thread (a layer is one thread's work),
        // and where the threads' frames take at most twice the memory of the largest batch
        // of binned records (so not for images of many megapixels on many threads).
        const std::size_t draws = buffer_.DrawCount();
        const double drawsPerPoint = double(draws) / double(std::max<std::size_t>(buffer_.splats.size(), 1));
        const std::size_t pixels = std::size_t(settings_.Width()) * std::size_t(settings_.Height());
        const double frames = double(threads_) * double(LayerRasterizer::FrameBytes(pixels, constants.perPixelBackground));
        const double records = double(TiledRasterizer::kRecordBytes * std::min(draws, TiledRasterizer::kDefaultBatchDraws));
        byLayers = drawsPerPoint <= kLayersUpToDrawsPerPoint && last - first >= threads_ && frames <= 2 * records;
    }
    if (byLayers) layerRasterizer_.Draw(buffer_, constants, layers, threads_, sums_, stats_, layerDone, cancel);
    else rasterizer_.Draw(buffer_, constants, layers, threads_, sums_, stats_, layerDone, cancel);
    // Seen or not by Draw, a cancelled token means the subsets may be incomplete.
    if (IsCancelled(cancel)) return;
    for (int j = first; j < last; ++j) drawn_[std::size_t(j)] = true;
    subsetsDone_ += last - first;
}

spbr::SubsetSums StochasticRenderer::Sums() const {
    spbr::SubsetSums sums(settings_.Width(), settings_.Height(), buffer_.repeat);
    sums.drawn = drawn_;
    if (settings_.backgroundImage) sums.weights.assign(sums.values.size() / 4, 0u);
    constexpr int kTile = TiledSums::kTile;
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int y = 0; y < sums.height; ++y)
        sums_.ForEachPixelOfRow(y, [&](std::size_t px, const std::uint32_t* sum) {
            if (!sum) return;
            std::copy_n(sum, 4, &sums.values[px * 4]);
            if (sums.weights.empty()) return;
            const int x = int(px % std::size_t(sums.width));
            sums.weights[px] = sums_.WeightsOrNull((y / kTile) * sums_.TilesX() + x / kTile)[(y % kTile) * kTile + x % kTile];
        });
    return sums;
}

void StochasticRenderer::Resolve(ImageRGB& image) const {
    const int width = settings_.Width(), height = settings_.Height();
    if (image.width != width || image.height != height) image = ImageRGB(width, height);
    if (settings_.backgroundImage) return ResolveOverPhoto(sums_, subsetsDone_, *settings_.backgroundImage, threads_, image);
    const Eigen::Vector3d bg = settings_.shading.background.cast<double>();
#pragma omp parallel for schedule(static) num_threads(threads_)
    for (int y = 0; y < height; ++y) {
        sums_.ForEachPixelOfRow(y, [&](std::size_t px, const std::uint32_t* sum) {
            const double covered = sum ? double(sum[3]) : 0.0;
            for (int ch = 0; ch < 3; ++ch)
                image.rgb[px * 3 + std::size_t(ch)] = float(spbr::ResolveChannel(
                    sum ? double(sum[ch]) / double(spbr::kColourScale) : 0.0, covered, subsetsDone_, bg[ch]));
        });
    }
}

ImageRGB StochasticRenderer::Resolve() const {
    ImageRGB image(settings_.Width(), settings_.Height());
    Resolve(image);
    return image;
}

ImageRGB StochasticRenderer::Render(const FrameSettings& settings, const ProgressFn& progress, const CancelToken* cancel) {
    Begin(settings);
    RenderSubsets(buffer_.subsetBegin, buffer_.subsetEnd - buffer_.subsetBegin, progress, cancel);
    return Resolve();
}

ImageRGB RenderOpaque(const SplatBuffer& buffer, const FrameSettings& settings, RenderStats* stats) {
    const spbr::SplatConstants c = spbr::MakeSplatConstants(buffer, settings);
    const int threads = ThreadCount(settings.threads);
    // Every stored point in one layer, so one depth buffer: nearest wins, ties go to the
    // point stored first.
    const Layer all{0, {{0, buffer.splats.size()}}};
    TiledSums sums;
    sums.Reset(c.width, c.height, c.perPixelBackground);
    TiledRasterizer rasterizer;
    RenderStats drawn;
    rasterizer.Draw(buffer, c, std::span(&all, 1), threads, sums, drawn);
    ImageRGB image(c.width, c.height);
    if (stats) *stats = drawn;
    if (settings.backgroundImage) {
        ResolveOverPhoto(sums, 1, *settings.backgroundImage, threads, image);
        return image;
    }
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int y = 0; y < c.height; ++y) {
        sums.ForEachPixelOfRow(y, [&](std::size_t px, const std::uint32_t* sum) {
            const float covered = sum ? float(sum[3]) : 0.f;  // 0 or 1: one layer
            for (int ch = 0; ch < 3; ++ch)
                image.rgb[px * 3 + std::size_t(ch)] = spbr::ResolveChannel(
                    sum ? float(sum[ch]) / spbr::kColourScale : 0.f, covered, 1, c.background[ch]);
        });
    }
    if (stats) *stats = drawn;
    return image;
}

}  // namespace lucent::render_cpu
