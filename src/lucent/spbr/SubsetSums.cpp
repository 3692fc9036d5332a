#include "lucent/spbr/SubsetSums.h"

#include <algorithm>

#include <fmt/core.h>
#include <omp.h>

#include "lucent/core/Check.h"
#include "lucent/spbr/SplatRules.h"

namespace lucent::spbr {

SubsetSums::SubsetSums(int w, int h, int lr, bool perPixelBackground)
    : width(w), height(h), repeat(lr), drawn(std::size_t(lr), false), values(std::size_t(w) * std::size_t(h) * 4) {
    std::fill(values.begin(), values.end(), 0u);
    if (perPixelBackground) weights.assign(std::size_t(w) * std::size_t(h), 0u);
}

int SubsetSums::SubsetsDrawn() const { return int(std::count(drawn.begin(), drawn.end(), true)); }

Result<void> SubsetSums::Add(const SubsetSums& other) {
    if (other.width != width || other.height != height || other.repeat != repeat)
        return Fail(fmt::format("subset sums: cannot add a {}x{} image of L_R = {} to a {}x{} image of L_R = {}",
                                other.width, other.height, other.repeat, width, height, repeat));
    if (other.weights.empty() != weights.empty())
        return Fail("subset sums: cannot add sums over a photo background to sums over a uniform one");
    for (std::size_t j = 0; j < drawn.size(); ++j)
        if (drawn[j] && other.drawn[j])
            return Fail(fmt::format("subset sums: both hold subset {}; only disjoint sets of subsets add up", j));
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < values.size(); ++k) values[k] += other.values[k];
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < weights.size(); ++k) weights[k] += other.weights[k];
    for (std::size_t j = 0; j < drawn.size(); ++j) drawn[j] = drawn[j] || other.drawn[j];
    return {};
}

ImageRGB Resolve(const SubsetSums& sums, const Eigen::Vector3f& background, int threads, const ImageRGB* photo) {
    ImageRGB image(sums.width, sums.height);
    const bool perPixel = !sums.weights.empty();
    LUCENT_CHECK(!perPixel || (photo && photo->width == sums.width && photo->height == sums.height));
    const int done = sums.SubsetsDrawn();
    const Eigen::Vector3d bg = background.cast<double>();
    const std::size_t pixels = std::size_t(sums.width) * std::size_t(sums.height);
#pragma omp parallel for schedule(static) num_threads(threads > 0 ? threads : omp_get_max_threads())
    for (std::size_t px = 0; px < pixels; ++px) {
        const std::uint32_t* s = &sums.values[px * 4];
        if (perPixel) {
            const double weight = double(sums.weights[px]) / double(kColourScale);
            for (std::size_t ch = 0; ch < 3; ++ch)
                image.rgb[px * 3 + ch] = float(ResolveChannel(double(s[ch]) / double(kColourScale), weight, done,
                                                              double(photo->rgb[px * 3 + ch])));
            continue;
        }
        for (int ch = 0; ch < 3; ++ch)
            image.rgb[px * 3 + std::size_t(ch)] =
                float(ResolveChannel(double(s[ch]) / double(kColourScale), double(s[3]), done, bg[ch]));
    }
    return image;
}

}  // namespace lucent::spbr
