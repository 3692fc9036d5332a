#include "lucent/core/Colourize.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <span>
#include <variant>
#include <vector>

namespace lucent {
namespace {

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

std::size_t ColourSampleStep(std::size_t n) {
    constexpr std::size_t kSample = 100000;
    return std::max<std::size_t>(1, n / kSample);
}

ColourRange ColourRangeOf(std::vector<double> sample) {
    std::erase_if(sample, [](double v) { return !std::isfinite(v); });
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

void ColourStats::Merge(const ColourStats& o) {
    points += o.points;
    hasRgb = hasRgb || o.hasRgb, hasIntensity = hasIntensity || o.hasIntensity;
    for (std::size_t c = 0; c < 3; ++c)
        rgbMin[c] = std::min(rgbMin[c], o.rgbMin[c]), rgbMax[c] = std::max(rgbMax[c], o.rgbMax[c]);
    intensityMin = std::min(intensityMin, o.intensityMin), intensityMax = std::max(intensityMax, o.intensityMax);
}

ColourStats MeasureColour(const PointCloud& cloud, std::size_t first, std::size_t count) {
    ColourStats s;
    const std::size_t begin = std::min(first, cloud.Size());
    const std::size_t end = begin + std::min(count, cloud.Size() - begin);
    s.points = end - begin;
    if (cloud.HasColour() && end > begin) {
        s.hasRgb = true;
        for (std::size_t i = begin; i < end; ++i) {
            const std::uint32_t c = cloud.rgba[i];
            const std::array<std::uint8_t, 3> rgb{Red(c), Green(c), Blue(c)};
            for (std::size_t k = 0; k < 3; ++k)
                s.rgbMin[k] = std::min(s.rgbMin[k], rgb[k]), s.rgbMax[k] = std::max(s.rgbMax[k], rgb[k]);
        }
    }
    if (const Attribute* intensity = cloud.FindAttribute("intensity"); intensity && end > begin) {
        s.hasIntensity = true;
        std::visit([&](const auto& values) {
            for (std::size_t i = begin; i < end; ++i) {
                const double v = double(values[i]);
                if (!std::isfinite(v)) continue;
                s.intensityMin = std::min(s.intensityMin, v), s.intensityMax = std::max(s.intensityMax, v);
            }
        }, intensity->values);
    }
    return s;
}

ColourMode DefaultColourMode(const ColourStats& stats) {
    // Many scanners write the RGB (or intensity) fields and leave them zero, or at one
    // value (intensity 65535): choosing such a column would render every point alike,
    // black for zeros, so a column counts only if it varies.
    if (stats.RgbVaries()) return ColourMode::Rgb;
    if (stats.IntensityVaries()) return ColourMode::Intensity;
    return ColourMode::Uniform;
}

ColourMode DefaultColourMode(const PointCloud& cloud) { return DefaultColourMode(MeasureColour(cloud)); }

std::string ConstantColumnsNote(const ColourStats& s) {
    std::string note;
    if (s.hasRgb && !s.RgbVaries())
        note = "rgb is (" + std::to_string(s.rgbMin[0]) + "," + std::to_string(s.rgbMin[1]) + "," +
               std::to_string(s.rgbMin[2]) + ") at every point";
    // A constant intensity matters only where rgb did not already decide.
    if (!s.RgbVaries() && s.hasIntensity && !s.IntensityVaries()) {
        if (!note.empty()) note += " and ";
        char value[32];
        std::snprintf(value, sizeof value, "%.9g", s.intensityMin);
        note += std::isfinite(s.intensityMin) ? "intensity is " + std::string(value) + " at every point"
                                              : std::string("intensity is not a number at any point");
    }
    return note;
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
    return Colourize(cloud, mode, 0, cloud.Size(), uniformRgba, up);
}

namespace {

// The mode's colours for points [begin, begin + out.size()) of the cloud, the ramps in `range`.
void ColourPoints(const PointCloud& cloud, ColourMode mode, std::size_t begin, std::span<std::uint32_t> out,
                  const ColourRange& range, std::uint32_t uniformRgba, const Eigen::Vector3f& u) {
    const std::size_t m = out.size();
    switch (mode) {
        case ColourMode::Rgb: break;
        case ColourMode::Uniform:
            std::fill(out.begin(), out.end(), uniformRgba);
            break;
        case ColourMode::Intensity: {
            const double lo = range.lo, k = 255.0 / (range.hi - range.lo);
            std::visit([&](const auto& values) {
                for (std::size_t i = 0; i < m; ++i) {
                    const double v = (double(values[begin + i]) - lo) * k;
                    const auto g = std::uint8_t(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 255.0));
                    out[i] = PackRgb(g, g, g);
                }
            }, cloud.FindAttribute("intensity")->values);
            break;
        }
        case ColourMode::Height: {
            const float base = float(range.lo), k = float(1.0 / (range.hi - range.lo));
            for (std::size_t i = 0; i < m; ++i) {
                const std::size_t p = begin + i;
                out[i] = ViridisColour((HeightAlong(u, cloud.x[p], cloud.y[p], cloud.z[p]) - base) * k);
            }
            break;
        }
        case ColourMode::Class: {
            const Attribute* classes = cloud.FindAttribute("classification");
            for (std::size_t i = 0; i < m; ++i) {
                const double c = classes->Get(begin + i);
                out[i] = c >= 0 && c < double(kClassColours.size()) ? kClassColours[std::size_t(c)] : PackRgb(128, 128, 128);
            }
            break;
        }
    }
}

// The column the mode colours by, where the cloud lacks it.
Result<void> CheckColumnFor(const PointCloud& cloud, ColourMode mode) {
    if (mode == ColourMode::Rgb && !cloud.HasColour())
        return Fail("no colour in the cloud to render as rgb; try color intensity, height or uniform");
    if (mode == ColourMode::Intensity && !cloud.FindAttribute("intensity")) return Fail("no intensity column to colour by");
    if (mode == ColourMode::Class && !cloud.FindAttribute("classification"))
        return Fail("no classification column to colour by");
    return {};
}

}  // namespace

Result<void> Colourize(PointCloud& cloud, ColourMode mode, std::size_t first, std::size_t count,
                       std::uint32_t uniformRgba, const Eigen::Vector3d& up) {
    LUCENT_TRY(CheckColumnFor(cloud, mode));
    if (mode == ColourMode::Rgb) return {};
    const std::size_t n = cloud.Size();
    const std::size_t begin = std::min(first, n), end = begin + std::min(count, n - begin), m = end - begin;
    const Eigen::Vector3f u = up.normalized().cast<float>();
    ColourRange range;
    if (mode == ColourMode::Intensity || mode == ColourMode::Height) {
        const Attribute* intensity = cloud.FindAttribute("intensity");
        const std::size_t step = ColourSampleStep(m);
        std::vector<double> sample;
        sample.reserve(m / step + 1);
        for (std::size_t p = begin; p < end; p += step)
            sample.push_back(mode == ColourMode::Intensity ? intensity->Get(p)
                                                           : double(HeightAlong(u, cloud.x[p], cloud.y[p], cloud.z[p])));
        range = ColourRangeOf(std::move(sample));
    }
    cloud.rgba.resize(n, uniformRgba);
    ColourPoints(cloud, mode, begin, std::span(cloud.rgba.data() + begin, m), range, uniformRgba, u);
    return {};
}

Result<void> ColourizeInRange(PointCloud& cloud, ColourMode mode, const ColourRange& range, std::uint32_t uniformRgba,
                              const Eigen::Vector3d& up) {
    LUCENT_TRY(CheckColumnFor(cloud, mode));
    if (mode == ColourMode::Rgb) return {};
    cloud.rgba.resize(cloud.Size(), uniformRgba);
    ColourPoints(cloud, mode, 0, cloud.rgba, range, uniformRgba, up.normalized().cast<float>());
    return {};
}

}  // namespace lucent
