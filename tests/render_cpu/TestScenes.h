#pragma once
// Small seeded scenes for renderer tests: uniformly sampled rectangles with known
// normals, optionally with random normal signs (as PCA leaves them).
#include <cstdint>

#include "lucent/camera/Camera.h"
#include "lucent/core/PointCloud.h"
#include "lucent/core/Random.h"
#include "lucent/spbr/SplatBuffer.h"
#include "lucent/render_cpu/StochasticRenderer.h"

namespace lucent::render_cpu::testing {

// Appends n points uniform on the axis-aligned rectangle [x0,x1] x [y0,y1] at height z
// (a horizontal plane, normal +-Z), colour rgb.
inline void AddHorizontalRect(PointCloud& c, std::size_t n, float x0, float x1, float y0, float y1, float z,
                              std::uint32_t rgb, std::uint64_t seed, bool randomNormalSign = false) {
    Rng rng(seed);
    for (std::size_t i = 0; i < n; ++i) {
        c.x.push_back(rng.Uniform(x0, x1)), c.y.push_back(rng.Uniform(y0, y1)), c.z.push_back(z);
        c.rgba.push_back(rgb);
        c.nx.push_back(0.f), c.ny.push_back(0.f);
        c.nz.push_back(randomNormalSign && rng.Bernoulli(0.5) ? -1.f : 1.f);
    }
}

// An orthographic camera looking straight down -Z at the square [-h/2, h/2]^2.
inline camera::Camera TopDownOrtho(double visibleHeight, int pixels, double eyeZ = 10.0) {
    camera::Camera cam;
    cam.eye = {0, 0, eyeZ}, cam.lookAt = {0, 0, 0}, cam.up = {0, 1, 0};
    cam.orthographic = true, cam.orthoHeight = visibleHeight;
    cam.width = cam.height = pixels;
    return cam;
}

// Mean of a channel over the pixel rectangle [px0, px1) x [py0, py1).
inline double MeanChannel(const ImageRGB& img, int ch, int px0, int px1, int py0, int py1) {
    double sum = 0;
    for (int y = py0; y < py1; ++y)
        for (int x = px0; x < px1; ++x) sum += img.At(x, y)[ch];
    return sum / double((px1 - px0) * (py1 - py0));
}

inline Eigen::Vector3d MeanColour(const ImageRGB& img, int px0, int px1, int py0, int py1) {
    return {MeanChannel(img, 0, px0, px1, py0, py1), MeanChannel(img, 1, px0, px1, py0, py1),
            MeanChannel(img, 2, px0, px1, py0, py1)};
}

}  // namespace lucent::render_cpu::testing
