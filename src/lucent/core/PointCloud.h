#pragma once
// The in-memory point cloud: structure of arrays, one column per attribute.
//
// Positions are float32 offsets from a double-precision origin: LAS/UTM coordinates
// (~10^6 m) in float32 would lose everything below a decimetre, offsets keep
// sub-millimetre detail within a few kilometres of the origin.
//
// Memory per point: 12 bytes of position, +4 with colour, +12 with normals, plus the
// size of each extra attribute column (e.g. 2 for a uint16 intensity). A coloured cloud
// with normals takes 28 bytes/point.
// Stable API: PointCloud, Attribute, CoordinateSystem, Bounds.
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/Result.h"
#include "lucent/core/ScalarType.h"

namespace lucent {

// Packs 8-bit RGB as 0xAABBGGRR (alpha = 255), the byte order of an RGBA8 texture.
constexpr std::uint32_t PackRgb(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    return 0xFF000000u | (std::uint32_t(b) << 16) | (std::uint32_t(g) << 8) | r;
}
constexpr std::uint8_t Red(std::uint32_t rgba) { return std::uint8_t(rgba); }
constexpr std::uint8_t Green(std::uint32_t rgba) { return std::uint8_t(rgba >> 8); }
constexpr std::uint8_t Blue(std::uint32_t rgba) { return std::uint8_t(rgba >> 16); }

// A named scalar column the renderer does not interpret (intensity, classification,
// return number, GPS time, ...). Kept in its source type so that writing the cloud back
// loses nothing.
struct Attribute {
    using Values = std::variant<std::vector<std::int8_t>, std::vector<std::uint8_t>,
                                std::vector<std::int16_t>, std::vector<std::uint16_t>,
                                std::vector<std::int32_t>, std::vector<std::uint32_t>,
                                std::vector<float>, std::vector<double>>;
    std::string name;
    Values values;

    Attribute() = default;
    Attribute(std::string name, ScalarType type, std::size_t size = 0);

    ScalarType Type() const { return ScalarType(values.index()); }
    std::size_t Size() const;
    void Resize(std::size_t n);
    double Get(std::size_t i) const;      // widened to double
    void Set(std::size_t i, double v);    // converted (and clamped for integers)

    template <class T> std::vector<T>& As() { return std::get<std::vector<T>>(values); }
    template <class T> const std::vector<T>& As() const { return std::get<std::vector<T>>(values); }
};

// The coordinate reference system as the source file stated it, kept so that writers
// can put it back (LAS VLRs). Either part may be empty; both empty means unknown.
struct CoordinateSystem {
    std::string wkt;                      // OGC WKT (LAS 1.4 VLR 2112, E57 coordinateMetadata)
    std::vector<std::uint16_t> geoKeys;   // GeoTIFF GeoKeyDirectory (LAS VLR 34735), as stored
    std::vector<double> geoDoubles;       // GeoDoubleParams (34736)
    std::string geoAscii;                 // GeoAsciiParams (34737)

    bool Empty() const { return wkt.empty() && geoKeys.empty(); }
    // One line for `lucent info`: "EPSG:26910" from the GeoTIFF keys when they name a
    // code, else the WKT's first name ("NAD83 / UTM zone 10N"), else "" when unknown.
    std::string Describe() const;
};

struct PointCloud {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    std::vector<float> x, y, z;          // offsets from origin
    std::vector<std::uint32_t> rgba;     // empty if the source had no colour
    std::vector<float> nx, ny, nz;       // empty if the source had no normals; unit or zero
    std::vector<Attribute> attributes;   // each of Size() values
    CoordinateSystem crs;                // of origin + offsets; Append keeps this cloud's
    // An organized depth-camera image (a PCD with HEIGHT > 1): its frame is the camera's,
    // y down, which is the up convention used when the data do not show one. Append keeps
    // this cloud's.
    bool depthCameraImage = false;

    std::size_t Size() const { return x.size(); }
    bool Empty() const { return x.empty(); }
    bool HasColour() const { return !rgba.empty(); }
    bool HasNormals() const { return !nx.empty(); }

    Eigen::Vector3f Local(std::size_t i) const { return {x[i], y[i], z[i]}; }
    Eigen::Vector3d World(std::size_t i) const { return origin + Local(i).cast<double>(); }

    Attribute* FindAttribute(std::string_view name);
    const Attribute* FindAttribute(std::string_view name) const;

    // Reserves every present column (and the position columns) for n points.
    void Reserve(std::size_t n);
    void Resize(std::size_t n);

    // Every non-empty column has Size() entries; names of attributes are unique.
    Result<void> Validate() const;

    // Appends `other`, re-expressing its offsets relative to this cloud's origin. Columns
    // present on one side only are filled for the other side: colour with mid grey,
    // normals with zero (drawn unlit), attributes with 0.
    void Append(const PointCloud& other);

    // Bytes held by the columns (capacity excluded), for the memory figures we report.
    std::size_t MemoryBytes() const;
};

// Axis-aligned bounds of the local (origin-relative) positions.
struct Bounds {
    Eigen::Vector3f min = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
    Eigen::Vector3f max = Eigen::Vector3f::Constant(-std::numeric_limits<float>::infinity());
    bool Empty() const { return !(min.x() <= max.x()); }
    Eigen::Vector3f Centre() const { return 0.5f * (min + max); }
    Eigen::Vector3f Extent() const { return max - min; }
    void Extend(const Eigen::Vector3f& p) { min = min.cwiseMin(p); max = max.cwiseMax(p); }
};

Bounds ComputeBounds(const PointCloud& cloud);

}  // namespace lucent
