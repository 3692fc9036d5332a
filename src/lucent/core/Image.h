#pragma once
// A linear RGB float image, row 0 at the top. Values are what the renderer averaged,
// normally in [0, 1]; no gamma is applied anywhere in Lucent.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace lucent {

struct ImageRGB {
    int width = 0, height = 0;
    std::vector<float> rgb;  // width * height * 3, row-major from the top row

    ImageRGB() = default;
    ImageRGB(int w, int h) : width(w), height(h), rgb(std::size_t(w) * std::size_t(h) * 3, 0.f) {}

    Eigen::Vector3f At(int px, int py) const {
        const std::size_t i = (std::size_t(py) * std::size_t(width) + std::size_t(px)) * 3;
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
};

}  // namespace lucent
