#include "lucent/spbr/EdgeHighlight.h"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "lucent/core/Check.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Random.h"

namespace lucent::spbr {
namespace {

// The stream of the edge rounding draw (opacity control's is 7, the subsets' 1).
constexpr std::uint64_t kEdgeRoundingStream = 11;

std::uint8_t Blend(std::uint8_t own, float target, float w) {
    return std::uint8_t(std::lround((1.f - w) * float(own) + w * 255.f * target));
}

}  // namespace

Result<void> ValidateEdges(const EdgeHighlight& e) {
    if (!(e.strength >= 0) || !std::isfinite(e.strength))
        return Fail(fmt::format("edge_strength: must be a finite number >= 0, got {}", e.strength));
    if (!(e.threshold > 0 && e.threshold < 1.0 / 3.0))
        return Fail(fmt::format("edge_threshold: must lie in (0, 1/3), the range of the surface variation, got {}",
                                e.threshold));
    if (e.colour && !((e.colour->array() >= 0.f).all() && (e.colour->array() <= 1.f).all()))
        return Fail("edge_color: components must lie in [0, 1]");
    return {};
}

std::size_t RaiseEdgeMultiplicities(std::span<std::uint16_t> m, std::span<const float> feature, const EdgeHighlight& e,
                                    int repeat, std::uint64_t seed, std::span<const std::uint64_t> ids,
                                    std::uint64_t firstId) {
    LUCENT_CHECK(feature.size() == m.size() && (ids.empty() || ids.size() == m.size()));
    std::size_t edges = 0;
#pragma omp parallel for schedule(static) reduction(+ : edges)
    for (std::size_t i = 0; i < m.size(); ++i) {
        const float w = EdgeWeight(feature[i], e.threshold);
        if (w <= 0.f) continue;
        ++edges;
        const double raised = std::min(double(m[i]) * (1.0 + e.strength * double(w)), double(repeat));
        const double lo = std::floor(raised);
        const std::uint64_t id = ids.empty() ? firstId + i : ids[i];
        const bool up = double(UnitFloat(HashIndex(seed, id, kEdgeRoundingStream))) < raised - lo;
        m[i] = std::uint16_t(lo + (up ? 1.0 : 0.0));
    }
    return edges;
}

std::vector<std::uint32_t> EdgeColours(std::span<const std::uint32_t> rgba, std::span<const float> feature,
                                       const EdgeHighlight& e) {
    LUCENT_CHECK(rgba.empty() || rgba.size() == feature.size());
    std::vector<std::uint32_t> out(feature.size());
    const Eigen::Vector3f c = e.colour.value_or(Eigen::Vector3f::Ones());
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < out.size(); ++i) {
        const std::uint32_t own = rgba.empty() ? PackRgb(255, 255, 255) : rgba[i];
        const float w = e.colour ? EdgeWeight(feature[i], e.threshold) : 0.f;
        out[i] = w <= 0.f ? own : PackRgb(Blend(Red(own), c.x(), w), Blend(Green(own), c.y(), w), Blend(Blue(own), c.z(), w));
    }
    return out;
}

}  // namespace lucent::spbr
