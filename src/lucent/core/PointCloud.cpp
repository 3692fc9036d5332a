#include "lucent/core/PointCloud.h"

#include <algorithm>
#include <cmath>
#include <set>

namespace lucent {
namespace {

template <std::size_t I = 0>
Attribute::Values MakeValues(ScalarType type, std::size_t n) {
    if constexpr (I < std::variant_size_v<Attribute::Values>) {
        if (std::size_t(type) == I)
            return Attribute::Values(std::in_place_index<I>,
                                     std::variant_alternative_t<I, Attribute::Values>(n));
        return MakeValues<I + 1>(type, n);
    } else {
        LUCENT_CHECK(false);
        return {};
    }
}

template <class T>
T ConvertTo(double v) {
    if constexpr (std::is_floating_point_v<T>) {
        return T(v);
    } else {
        if (std::isnan(v)) return T(0);
        const double lo = double(std::numeric_limits<T>::lowest());
        const double hi = double(std::numeric_limits<T>::max());
        return T(std::llround(std::clamp(v, lo, hi)));
    }
}

}  // namespace

Attribute::Attribute(std::string name_, ScalarType type, std::size_t size)
    : name(std::move(name_)), values(MakeValues(type, size)) {}

std::size_t Attribute::Size() const {
    return std::visit([](const auto& v) { return v.size(); }, values);
}

void Attribute::Resize(std::size_t n) {
    std::visit([n](auto& v) { v.resize(n); }, values);
}

double Attribute::Get(std::size_t i) const {
    return std::visit([i](const auto& v) { return double(v[i]); }, values);
}

void Attribute::Set(std::size_t i, double value) {
    std::visit([&](auto& v) { v[i] = ConvertTo<typename std::decay_t<decltype(v)>::value_type>(value); },
               values);
}

std::string CoordinateSystem::Describe() const {
    // GeoKeyDirectory: a 4-short header (version, revision, minor, key count), then
    // 4 shorts per key (id, location, count, value). ProjectedCSTypeGeoKey = 3072,
    // GeographicTypeGeoKey = 2048; location 0 means the value is inline.
    if (geoKeys.size() >= 4) {
        const std::size_t keys = std::min<std::size_t>(geoKeys[3], (geoKeys.size() - 4) / 4);
        for (std::uint16_t wanted : {std::uint16_t(3072), std::uint16_t(2048)})
            for (std::size_t k = 0; k < keys; ++k) {
                const std::uint16_t* key = &geoKeys[4 + 4 * k];
                if (key[0] == wanted && key[1] == 0 && key[3] != 0 && key[3] != 32767)
                    return "EPSG:" + std::to_string(key[3]);
            }
    }
    if (!wkt.empty()) {
        const std::size_t open = wkt.find('"');
        const std::size_t close = open == std::string::npos ? open : wkt.find('"', open + 1);
        if (close != std::string::npos) return wkt.substr(open + 1, close - open - 1);
        return wkt.substr(0, 80);
    }
    if (!geoKeys.empty()) return "GeoTIFF keys (no EPSG code)";
    return "";
}

Attribute* PointCloud::FindAttribute(std::string_view name) {
    for (auto& a : attributes)
        if (a.name == name) return &a;
    return nullptr;
}

const Attribute* PointCloud::FindAttribute(std::string_view name) const {
    for (const auto& a : attributes)
        if (a.name == name) return &a;
    return nullptr;
}

void PointCloud::Reserve(std::size_t n) {
    x.reserve(n), y.reserve(n), z.reserve(n);
    if (HasColour()) rgba.reserve(n);
    if (HasNormals()) nx.reserve(n), ny.reserve(n), nz.reserve(n);
    for (auto& a : attributes) std::visit([n](auto& v) { v.reserve(n); }, a.values);
}

void PointCloud::Resize(std::size_t n) {
    x.resize(n), y.resize(n), z.resize(n);
    if (HasColour()) rgba.resize(n);
    if (HasNormals()) nx.resize(n), ny.resize(n), nz.resize(n);
    for (auto& a : attributes) a.Resize(n);
}

Result<void> PointCloud::Validate() const {
    const std::size_t n = Size();
    if (y.size() != n || z.size() != n) return Fail("position columns differ in length");
    if (!rgba.empty() && rgba.size() != n) return Fail("colour column has " + std::to_string(rgba.size()) + " values for " + std::to_string(n) + " points");
    if (!nx.empty() && (nx.size() != n || ny.size() != n || nz.size() != n))
        return Fail("normal columns differ in length from positions");
    std::set<std::string_view> names;
    for (const auto& a : attributes) {
        if (a.Size() != n)
            return Fail("attribute '" + a.name + "' has " + std::to_string(a.Size()) + " values for " + std::to_string(n) + " points");
        if (!names.insert(a.name).second) return Fail("attribute '" + a.name + "' appears twice");
    }
    return {};
}

void PointCloud::Append(const PointCloud& other) {
    if (other.Empty()) return;
    if (Empty() && attributes.empty() && !HasColour() && !HasNormals()) {
        *this = other;
        return;
    }
    const std::size_t n0 = Size(), n1 = other.Size(), n = n0 + n1;
    // Offsets are re-based in double, then rounded once to float.
    const Eigen::Vector3d shift = other.origin - origin;
    x.resize(n), y.resize(n), z.resize(n);
    for (std::size_t i = 0; i < n1; ++i) {
        x[n0 + i] = float(double(other.x[i]) + shift.x());
        y[n0 + i] = float(double(other.y[i]) + shift.y());
        z[n0 + i] = float(double(other.z[i]) + shift.z());
    }
    if (HasColour() || other.HasColour()) {
        rgba.resize(n0, PackRgb(128, 128, 128));
        if (other.HasColour()) rgba.insert(rgba.end(), other.rgba.begin(), other.rgba.end());
        else rgba.resize(n, PackRgb(128, 128, 128));
    }
    if (HasNormals() || other.HasNormals()) {
        for (auto [mine, theirs] : {std::pair{&nx, &other.nx}, {&ny, &other.ny}, {&nz, &other.nz}}) {
            mine->resize(n0, 0.f);
            if (!theirs->empty()) mine->insert(mine->end(), theirs->begin(), theirs->end());
            else mine->resize(n, 0.f);
        }
    }
    for (const auto& a : other.attributes)
        if (!FindAttribute(a.name)) attributes.emplace_back(a.name, a.Type(), n0);
    for (auto& a : attributes) {
        const Attribute* theirs = other.FindAttribute(a.name);
        a.Resize(n);
        if (theirs)
            for (std::size_t i = 0; i < n1; ++i) a.Set(n0 + i, theirs->Get(i));
    }
}

std::size_t PointCloud::MemoryBytes() const {
    std::size_t bytes = (x.size() + y.size() + z.size() + nx.size() + ny.size() + nz.size()) * sizeof(float) +
                        rgba.size() * sizeof(std::uint32_t);
    for (const auto& a : attributes) bytes += a.Size() * SizeOf(a.Type());
    return bytes;
}

Bounds ComputeBounds(const PointCloud& cloud) {
    Bounds b;
    for (std::size_t i = 0; i < cloud.Size(); ++i) b.Extend(cloud.Local(i));
    return b;
}

}  // namespace lucent
