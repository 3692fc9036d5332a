#include "lucent/pipelines/PhotoBackground.h"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>
#include <omp.h>

namespace lucent::pipelines {

Result<BackgroundFit> ParseBackgroundFit(std::string_view text) {
    if (text == "cover") return BackgroundFit::Cover;
    if (text == "contain") return BackgroundFit::Contain;
    if (text == "stretch") return BackgroundFit::Stretch;
    return Fail(fmt::format("bg_fit: expected cover, contain or stretch, got '{}'", text));
}

std::string_view Name(BackgroundFit fit) {
    switch (fit) {
        case BackgroundFit::Cover: return "cover";
        case BackgroundFit::Contain: return "contain";
        case BackgroundFit::Stretch: return "stretch";
    }
    return "cover";
}

Result<PhotoBackground> PhotoBackground::Load(const std::filesystem::path& path, BackgroundFit fit, double dim,
                                              const Eigen::Vector3f& fill, int width, int height) {
    auto photo = io::ReadPhoto(path);
    if (!photo) return Fail("bg_image: " + photo.error());
    return PhotoBackground(std::move(*photo), fit, dim, fill, width, height);
}

PhotoBackground::Axis PhotoBackground::MakeAxis(int imageSize, int photoSize, double imagePerPhoto) {
    Axis a;
    a.photoSize = photoSize;
    a.offset = 0.5 * (double(imageSize) - double(photoSize) * imagePerPhoto);  // centred
    a.scale = 1.0 / imagePerPhoto;
    a.samples = std::max(1, int(std::ceil(a.scale - 1e-9)));
    return a;
}

bool PhotoBackground::Axis::Inside(int x) const {
    const double u = (double(x) + 0.5 - offset) * scale;  // in photo pixels from its edge
    return u >= 0 && u < double(photoSize);
}

PhotoBackground::PhotoBackground(io::PhotoRGB8 photo, BackgroundFit fit, double dim, const Eigen::Vector3f& fill,
                                 int width, int height)
    : photo_(std::move(photo)), keep_(1.0 - dim), fill_(fill) {
    const double sx = double(width) / double(photo_.width), sy = double(height) / double(photo_.height);
    const double one = fit == BackgroundFit::Cover ? std::max(sx, sy) : std::min(sx, sy);
    x_ = MakeAxis(width, photo_.width, fit == BackgroundFit::Stretch ? sx : one);
    y_ = MakeAxis(height, photo_.height, fit == BackgroundFit::Stretch ? sy : one);
}

Eigen::Vector3d PhotoBackground::Bilinear(double u, double v) const {
    u = std::clamp(u, 0.0, double(photo_.width - 1)), v = std::clamp(v, 0.0, double(photo_.height - 1));
    const int u0 = int(u), v0 = int(v);
    const int u1 = std::min(u0 + 1, photo_.width - 1), v1 = std::min(v0 + 1, photo_.height - 1);
    const double fu = u - u0, fv = v - v0;
    const auto at = [&](int pu, int pv) {
        const std::uint8_t* p = &photo_.rgb[(std::size_t(pv) * std::size_t(photo_.width) + std::size_t(pu)) * 3];
        return Eigen::Vector3d(p[0], p[1], p[2]);
    };
    // Weights of exactly 0 leave a pixel at its own value: a photo at the image size is taken as it is.
    Eigen::Vector3d top = at(u0, v0), bottom = at(u0, v1);
    if (fu > 0) top = (1 - fu) * top + fu * at(u1, v0), bottom = (1 - fu) * bottom + fu * at(u1, v1);
    return fv > 0 ? Eigen::Vector3d((1 - fv) * top + fv * bottom) : top;
}

ImageRGB PhotoBackground::Region(int x0, int y0, int w, int h, int threads) const {
    ImageRGB out(w, h);
#pragma omp parallel for schedule(static) num_threads(threads > 0 ? threads : omp_get_max_threads())
    for (int y = 0; y < h; ++y) {
        const int py = y0 + y;
        for (int x = 0; x < w; ++x) {
            const int px = x0 + x;
            float* dst = &out.rgb[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3];
            if (!x_.Inside(px) || !y_.Inside(py)) {  // contain's bars
                dst[0] = fill_.x(), dst[1] = fill_.y(), dst[2] = fill_.z();
                continue;
            }
            // n x n samples spread evenly over the pixel's footprint on the photo.
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            for (int j = 0; j < y_.samples; ++j) {
                const double v = (double(py) + (j + 0.5) / y_.samples - y_.offset) * y_.scale - 0.5;
                for (int i = 0; i < x_.samples; ++i)
                    sum += Bilinear((double(px) + (i + 0.5) / x_.samples - x_.offset) * x_.scale - 0.5, v);
            }
            const double toLinear = keep_ / (255.0 * x_.samples * y_.samples);
            for (int ch = 0; ch < 3; ++ch) dst[ch] = float(sum[ch] * toLinear);
        }
    }
    return out;
}

}  // namespace lucent::pipelines
