#include "CeilingPass.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include <omp.h>

#include "lucent/camera/Camera.h"

namespace lucent::bench {
namespace {

struct Range {
    std::size_t begin, end;
};

}  // namespace

std::uint64_t CeilingPass::Run(const spbr::SplatBuffer& buffer, const spbr::FrameSettings& frame, int threads) {
    threads = threads > 0 ? threads : omp_get_max_threads();
    const int width = frame.camera.width, height = frame.camera.height;
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    // The draw list: every subset's ranges, subset after subset, as the real pass draws them.
    std::vector<Range> ranges;
    for (int j = buffer.subsetBegin; j < buffer.subsetEnd; ++j)
        buffer.ForEachRangeOfSubset(j, [&](std::size_t b, std::size_t e) {
            if (b < e) ranges.push_back({b, e});
        });
    std::vector<std::size_t> drawsBefore(ranges.size() + 1, 0);
    for (std::size_t r = 0; r < ranges.size(); ++r) drawsBefore[r + 1] = drawsBefore[r] + (ranges[r].end - ranges[r].begin);
    draws_ = drawsBefore.back();
    screens_.resize(std::size_t(threads));
    for (auto& screen : screens_) screen.resize(pixels + 1);

    const camera::PixelProjection pr = camera::MakePixelProjection(frame.camera, buffer.origin);
    const spbr::Splat* splats = buffer.splats.data();
#pragma omp parallel num_threads(threads)
    {
        const std::size_t t = std::size_t(omp_get_thread_num());
        std::uint64_t* screen = screens_[t].data();
        std::fill(screen, screen + pixels + 1, ~std::uint64_t(0));
        // This thread's share of the draws, [first, last) counted over the whole list.
        const std::size_t first = draws_ * t / std::size_t(threads), last = draws_ * (t + 1) / std::size_t(threads);
        const std::size_t r0 = std::size_t(std::upper_bound(drawsBefore.begin(), drawsBefore.end(), first) - drawsBefore.begin()) - 1;
        const float w = float(width), h = float(height);
        for (std::size_t r = r0; r < ranges.size() && drawsBefore[r] < last; ++r) {
            const std::size_t b = ranges[r].begin + (first > drawsBefore[r] ? first - drawsBefore[r] : 0);
            const std::size_t e = ranges[r].begin + std::min(ranges[r].end - ranges[r].begin, last - drawsBefore[r]);
            for (std::size_t i = b; i < e; ++i) {
                const spbr::Splat& s = splats[i];
                const float dx = s.x - pr.eye.x(), dy = s.y - pr.eye.y(), dz = s.z - pr.eye.z();
                const float depth = dx * pr.forward.x() + dy * pr.forward.y() + dz * pr.forward.z();
                const float scale = pr.orthographic ? pr.pxPerWorld : pr.focalPx / depth;
                const float px = pr.cx + scale * (dx * pr.right.x() + dy * pr.right.y() + dz * pr.right.z());
                const float py = pr.cy - scale * (dx * pr.up.x() + dy * pr.up.y() + dz * pr.up.z());
                const bool inside = (pr.orthographic || depth > 0) && px >= 0 && px < w && py >= 0 && py < h;
                const std::size_t at = inside ? std::size_t(int(py)) * std::size_t(width) + std::size_t(int(px)) : pixels;
                const std::uint64_t key = std::uint64_t(std::bit_cast<std::uint32_t>(depth)) << 32 | s.rgba;
                const std::uint64_t old = screen[at];
                screen[at] = key < old ? key : old;
            }
        }
    }
    // Merge into the first screen and sum it.
    std::uint64_t sum = 0;
    std::uint64_t* merged = screens_[0].data();
#pragma omp parallel for num_threads(threads) schedule(static) reduction(+ : sum)
    for (std::size_t p = 0; p < pixels; ++p) {
        std::uint64_t best = merged[p];
        for (std::size_t t = 1; t < screens_.size(); ++t) best = std::min(best, screens_[t][p]);
        sum += best == ~std::uint64_t(0) ? 0 : (best & 0xFFFFFFFFu);
    }
    return sum;
}

}  // namespace lucent::bench
