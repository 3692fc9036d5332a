#pragma once
// Colour for scans that carry none: many laser scans have intensity only. Colourize
// fills cloud.rgba from another column:
//   rgb        keep the file's colour (fails without one)
//   intensity  grey ramp over the "intensity" column, stretched between its 1st and
//              99th percentile so that a few specular returns do not darken the rest
//   height     height along the world up (+Z unless told) through a viridis-like map,
//              stretched between its 1st and 99th percentile
//   class      ASPRS LAS classes (ground brown, vegetation greens, buildings orange-red,
//              water blue, ...) from the "classification" column; unknown classes grey
//   uniform    one colour for every point (default light grey)
// Percentiles come from a fixed sample of at most 100000 points (every k-th), so the
// result does not depend on threads or runs. Memory: the rgba column (4 bytes/point).
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"

namespace lucent {

enum class ColourMode { Rgb, Intensity, Height, Class, Uniform };

// "rgb", "intensity", "height", "class", "uniform"; the error lists them.
Result<ColourMode> ParseColourMode(std::string_view text);
std::string_view Name(ColourMode mode);

// What the default colour mode looks at: whether the colour and the intensity columns
// exist and vary. Min/max per channel over the points measured, so the statistics of
// parts of a cloud merge exactly (Merge) into those of the whole.
struct ColourStats {
    std::size_t points = 0;
    bool hasRgb = false, hasIntensity = false;
    std::array<std::uint8_t, 3> rgbMin{255, 255, 255}, rgbMax{0, 0, 0};
    double intensityMin = std::numeric_limits<double>::infinity();  // finite values only
    double intensityMax = -std::numeric_limits<double>::infinity();

    // A constant column shows nothing: every point would get the same colour (black for
    // the common all-zero fields, or for an intensity stretched over an empty range).
    bool RgbVaries() const { return hasRgb && rgbMin != rgbMax; }
    bool IntensityVaries() const { return hasIntensity && intensityMin < intensityMax; }
    void Merge(const ColourStats& other);
};

// Points [first, first + count) of the cloud (clamped to its size).
ColourStats MeasureColour(const PointCloud& cloud, std::size_t first = 0,
                          std::size_t count = std::numeric_limits<std::size_t>::max());

// rgb when the colour varies between points, else intensity when the "intensity" column
// varies, else uniform (grey). Greyscale colour (R = G = B, varying) is a colour.
ColourMode DefaultColourMode(const ColourStats& stats);
ColourMode DefaultColourMode(const PointCloud& cloud);

// Why the default mode set a present column aside, for a warning: "rgb is (0,0,0) at
// every point" or "intensity is 65535 at every point" (both, joined by " and "); empty
// when no present column was constant.
std::string ConstantColumnsNote(const ColourStats& stats);

// Overwrites cloud.rgba (unless mode is rgb, which only checks). Fails when the column
// the mode needs is missing: "no intensity column to colour by".
Result<void> Colourize(PointCloud& cloud, ColourMode mode, std::uint32_t uniformRgba = PackRgb(200, 200, 200),
                       const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// The same for points [first, first + count) only, their percentiles taken over those
// points (one input of a merged scene), height along `up` as above; rgba is created
// (uniformRgba) if missing.
Result<void> Colourize(PointCloud& cloud, ColourMode mode, std::size_t first, std::size_t count,
                       std::uint32_t uniformRgba = PackRgb(200, 200, 200),
                       const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// The stretch of the intensity and height ramps, found from a sample of every
// ColourSampleStep(n)-th point of n from the first (at most about 100000 of them): an
// out-of-core pass draws the same sample by index as the points go by, and colours each
// block in the range found (ColourizeInRange).
struct ColourRange {
    double lo = 0.0, hi = 1.0;
};
std::size_t ColourSampleStep(std::size_t n);
// The 1st and 99th percentiles of the sample's finite values (in any order), or its whole
// range where those coincide, or a unit span from its one value; [0, 1] when it has none.
ColourRange ColourRangeOf(std::vector<double> sample);
// What the height ramp measures: the height along `u` (unit, as floats).
inline float HeightAlong(const Eigen::Vector3f& u, float x, float y, float z) { return u.x() * x + u.y() * y + u.z() * z; }
// Colourize over the whole cloud with the intensity or height range given (the other
// modes take none), e.g. a block of a larger cloud in that cloud's range.
Result<void> ColourizeInRange(PointCloud& cloud, ColourMode mode, const ColourRange& range,
                              std::uint32_t uniformRgba = PackRgb(200, 200, 200),
                              const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

// The map height uses: t in [0, 1] (clamped) to 8-bit RGB.
std::uint32_t ViridisColour(float t);

}  // namespace lucent
