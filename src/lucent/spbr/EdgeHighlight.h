#pragma once
// Feature lines through the transparency (RenderRequest::edges), after Kawakami, Tanaka
// et al.'s opacity-based edge highlighting: points on sharp features are drawn in more
// subsets than their surface needs, so they are more opaque than the faces around them.
// Being points of the cloud in the z-buffer like any other, the lines stay sharp and
// hidden behind nearer opaque parts, while the faces keep their transparency.
//
// Feature value f: the surface variation lambda0 / (lambda0 + lambda1 + lambda2) of the
// normal pass's neighbourhood (0 on a plane, 1/3 for an isotropic ball; the attribute
// "curvature" that `lucent normals --curvature` writes). A point's edge weight
//     w = clamp((f - T) / T, 0, 1)
// is 0 up to the threshold T and full at 2T, so the lines fade in over the band where
// the neighbourhood starts to bend, not in a jagged step. Its multiplicity m becomes
//     m (1 + S w),
// rounded at random (keyed on the global id, so a part of a cloud rounds as the whole)
// and capped at L_R: by Eq. 1 a face of opacity A shows its edges at 1 - (1 - A)^(1 + S).
// With --edge-color C the edge points' colour goes to (1 - w) C_org + w C.
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/Result.h"

namespace lucent::spbr {

struct EdgeHighlight {
    bool enabled = false;                   // edges
    double strength = 4;                    // edge_strength S: m of a full edge point times (1 + S)
    double threshold = 0.04;                // edge_threshold T: surface variation where edges begin
    std::optional<Eigen::Vector3f> colour;  // edge_color, RGB in [0, 1]; unset: the points' own
    bool operator==(const EdgeHighlight&) const = default;
};

// S >= 0 and finite, T in (0, 1/3), the colour in [0, 1]; errors name the field.
Result<void> ValidateEdges(const EdgeHighlight& edges);

// The edge weight of a feature value: 0 at or below T, 1 from 2T on.
inline float EdgeWeight(float feature, double threshold) {
    const double w = (double(feature) - threshold) / threshold;
    return w <= 0 ? 0.f : w >= 1 ? 1.f : float(w);
}

// Raises each multiplicity by its point's edge weight as above. `multiplicity` and
// `feature` hold one value per point; `ids` the global ids (empty: firstId + i).
// Returns the number of edge points (w > 0).
std::size_t RaiseEdgeMultiplicities(std::span<std::uint16_t> multiplicity, std::span<const float> feature,
                                    const EdgeHighlight& edges, int repeat, std::uint64_t seed,
                                    std::span<const std::uint64_t> ids = {}, std::uint64_t firstId = 0);

// The points' colours (0xAABBGGRR) with the edge colour blended in by weight; `rgba`
// empty stands for white (the renderer's colour for a cloud without one).
std::vector<std::uint32_t> EdgeColours(std::span<const std::uint32_t> rgba, std::span<const float> feature,
                                       const EdgeHighlight& edges);

}  // namespace lucent::spbr
