#pragma once
// The paper's shading model, shared by the CPU and GPU renderers.
//
//   K        = clamp(k_d * max(0, L.n) + k_a, 0, 1)        (Eq. 7, clamped)
//   C_shaded = K * C_org + (1 - K) * C_bg                  (Eq. 6)
//
// On a black background Eq. 6 is the Lambert model of Eq. 3 whenever k_d + k_a <= 1.
// The normal n has already been flipped toward the eye (Eq. 2), so the same surface
// seen from either side shades the same under a view-space light.
#include <algorithm>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "lucent/core/Result.h"

namespace lucent::shading {

struct ShadingParams {
    float kd = 0.7f;  // diffuse coefficient, the paper's case studies use 0.7
    float ka = 0.3f;  // ambient coefficient, 0.3 in the case studies
    Eigen::Vector3f background{0, 0, 0};  // C_bg, linear RGB in [0, 1]
    Eigen::Vector3f lightWorld{0, 0, 1};  // unit vector toward the light, world space
    bool enabled = true;                  // false: every point drawn with K = 1

    bool operator==(const ShadingParams&) const = default;
};

// Eq. 7 with the clamp; lDotN is L.n for the eye-facing normal.
inline float LambertK(float kd, float ka, float lDotN) {
    return std::clamp(kd * std::max(0.f, lDotN) + ka, 0.f, 1.f);
}

// Eq. 6 for one channel.
inline float ShadeChannel(float k, float original, float background) { return k * original + (1.f - k) * background; }

// Eq. 6.
inline Eigen::Vector3f ShadeColour(float k, const Eigen::Vector3f& original, const Eigen::Vector3f& background) {
    return {ShadeChannel(k, original.x(), background.x()), ShadeChannel(k, original.y(), background.y()),
            ShadeChannel(k, original.z(), background.z())};
}

// Checks k_d, k_a in [0, 1]. Returns a warning (empty if none) when k_d + k_a > 1:
// K then saturates at 1, where Eq. 3's per-channel clipping would differ.
Result<std::string> ValidateCoefficients(float kd, float ka);

// "black" | "white" | "#rrggbb" | "r,g,b" (floats in [0, 1]).
Result<Eigen::Vector3f> ParseColour(std::string_view text);

}  // namespace lucent::shading
