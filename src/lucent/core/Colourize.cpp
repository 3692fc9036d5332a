#include "lucent/core/Colourize.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <variant>
#include <vector>

namespace lucent {
namespace {

// The 1st and 99th percentiles of values(i) over a fixed strided sample.
template <class Value>
std::pair<double, double> Percentiles(std::size_t n, Value value) {
    constexpr std::size_t kSample = 100000;
    const std::size_t step = std::max<std::size_t>(1, n / kSample);
    std::vector<double> sample;
    sample.reserve(n / step + 1);
    for (std::size_t i = 0; i < n; i += step) {
        const double v = value(i);
        if (std::isfinite(v)) sample.push_back(v);
    }
    if (sample.empty()) return {0.0, 1.0};
    auto at = [&](double q) {
        const std::size_t k = std::size_t(q * double(sample.size() - 1));
        std::nth_element(sample.begin(), sample.begin() + std::ptrdiff_t(k), sample.end());
        return sample[k];
    };
    double lo = at(0.01), hi = at(0.99);
    if (!(hi > lo)) {  // nearly constant: use the full range, else a unit span
        lo = *std::min_element(sample.begin(), sample.end());
        hi = *std::max_element(sample.begin(), sample.end());
        if (!(hi > lo)) hi = lo + 1;
    }
    return {lo, hi};
}

// ASPRS standard classes 0-18 (LAS 1.4 table 17).
constexpr std::array<std::uint32_t, 19> kClassColours = {
    PackRgb(160, 160, 160),  // 0 created, never classified
    PackRgb(190, 190, 190),  // 1 unclassified
    PackRgb(160, 110, 60),   // 2 ground
    PackRgb(170, 220, 110),  // 3 low vegetation
    PackRgb(90, 180, 60),    // 4 medium vegetation
    PackRgb(30, 120, 40),    // 5 high vegetation
    PackRgb(220, 90, 60),    // 6 building
    PackRgb(255, 0, 255),    // 7 low point (noise)
    PackRgb(255, 200, 0),    // 8 reserved / model key point
    PackRgb(40, 110, 230),   // 9 water
    PackRgb(120, 60, 20),    // 10 rail
    PackRgb(70, 70, 70),     // 11 road surface
    PackRgb(255, 255, 0),    // 12 reserved / overlap
    PackRgb(250, 230, 50),   // 13 wire guard
    PackRgb(250, 170, 40),   // 14 wire conductor
    PackRgb(200, 60, 200),   // 15 transmission tower
    PackRgb(120, 200, 230),  // 16 wire connector
    PackRgb(150, 130, 200),  // 17 bridge deck
    PackRgb(255, 40, 40),    // 18 high noise
};

}  // namespace

Result<ColourMode> ParseColourMode(std::string_view text) {
    for (ColourMode m : {ColourMode::Rgb, ColourMode::Intensity, ColourMode::Height, ColourMode::Class, ColourMode::Uniform})
        if (text == Name(m)) return m;
    return Fail("color: expected rgb, intensity, height, class or uniform, got '" + std::string(text) + "'");
}

std::string_view Name(ColourMode mode) {
    switch (mode) {
        case ColourMode::Rgb: return "rgb";
        case ColourMode::Intensity: return "intensity";
        case ColourMode::Height: return "height";
        case ColourMode::Class: return "class";
        case ColourMode::Uniform: return "uniform";
    }
    return "?";
}

ColourMode DefaultColourMode(const PointCloud& cloud) {
    // Many scanners write the RGB (or intensity) fields and leave them zero: choosing
    // such a column would render a black image, so a column counts only if it varies
    // from zero somewhere. The scan stops at the first such point.
    const bool rgb = std::any_of(cloud.rgba.begin(), cloud.rgba.end(), [](std::uint32_t c) { return (c & 0xFFFFFFu) != 0; });
    if (rgb) return ColourMode::Rgb;
    if (const Attribute* intensity = cloud.FindAttribute("intensity")) {
        const bool varies = std::visit(
            [](const auto& values) { return std::any_of(values.begin(), values.end(), [](auto v) { return v != 0; }); },
            intensity->values);
        if (varies) return ColourMode::Intensity;
    }
    return ColourMode::Uniform;
}

std::uint32_t ViridisColour(float t) {
    // Nine samples of matplotlib's viridis, linearly interpolated.
    static constexpr std::uint8_t kStops[9][3] = {{68, 1, 84},    {71, 44, 122},  {59, 81, 139},  {44, 113, 142}, {33, 144, 141},
                                                  {39, 173, 129}, {92, 200, 99},  {170, 220, 50}, {253, 231, 37}};
    const float s = std::clamp(std::isfinite(t) ? t : 0.f, 0.f, 1.f) * 8.f;
    const int i = std::min(7, int(s));
    const float f = s - float(i);
    auto mix = [&](int c) { return std::uint8_t(std::lround(float(kStops[i][c]) * (1 - f) + float(kStops[i + 1][c]) * f)); };
    return PackRgb(mix(0), mix(1), mix(2));
}

Result<void> Colourize(PointCloud& cloud, ColourMode mode, std::uint32_t uniformRgba, const Eigen::Vector3d& up) {
    const std::size_t n = cloud.Size();
    switch (mode) {
        case ColourMode::Rgb:
            if (!cloud.HasColour()) return Fail("no colour in the cloud to render as rgb; try color intensity, height or uniform");
            return {};
        case ColourMode::Uniform:
            cloud.rgba.assign(n, uniformRgba);
            return {};
        case ColourMode::Intensity: {
            const Attribute* a = cloud.FindAttribute("intensity");
            if (!a) return Fail("no intensity column to colour by");
            const auto range = Percentiles(n, [&](std::size_t i) { return a->Get(i); });
            const double lo = range.first, k = 255.0 / (range.second - range.first);
            cloud.rgba.resize(n);
            std::visit([&](const auto& values) {
                for (std::size_t i = 0; i < n; ++i) {
                    const double v = (double(values[i]) - lo) * k;
                    const auto g = std::uint8_t(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 255.0));
                    cloud.rgba[i] = PackRgb(g, g, g);
                }
            }, a->values);
            return {};
        }
        case ColourMode::Height: {
            const Eigen::Vector3f u = up.normalized().cast<float>();
            const auto height = [&](std::size_t i) { return u.x() * cloud.x[i] + u.y() * cloud.y[i] + u.z() * cloud.z[i]; };
            const auto [lo, hi] = Percentiles(n, [&](std::size_t i) { return double(height(i)); });
            const float base = float(lo), k = float(1.0 / (hi - lo));
            cloud.rgba.resize(n);
            for (std::size_t i = 0; i < n; ++i) cloud.rgba[i] = ViridisColour((height(i) - base) * k);
            return {};
        }
        case ColourMode::Class: {
            const Attribute* a = cloud.FindAttribute("classification");
            if (!a) return Fail("no classification column to colour by");
            cloud.rgba.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                const double c = a->Get(i);
                cloud.rgba[i] = c >= 0 && c < double(kClassColours.size()) ? kClassColours[std::size_t(c)] : PackRgb(128, 128, 128);
            }
            return {};
        }
    }
    return {};
}

}  // namespace lucent
