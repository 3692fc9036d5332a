#include "lucent/pipelines/Clipping.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/core.h>
#include <omp.h>

#include "lucent/core/Check.h"

namespace lucent::pipelines {
namespace {

// "a,b,c" -> exactly `count` finite numbers, else false.
bool ParseNumbers(std::string_view text, std::size_t count, double* out) {
    for (std::size_t k = 0; k < count; ++k) {
        const std::size_t comma = text.find(',');
        if ((comma == std::string_view::npos) != (k + 1 == count)) return false;
        const std::string_view item = text.substr(0, comma);
        const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), out[k]);
        if (ec != std::errc() || end != item.data() + item.size() || item.empty() || !std::isfinite(out[k])) return false;
        text = comma == std::string_view::npos ? std::string_view() : text.substr(comma + 1);
    }
    return true;
}

// "x", "y", "z" or "nx,ny,nz".
bool ParseNormal(std::string_view text, Eigen::Vector3d& normal) {
    if (text == "x" || text == "y" || text == "z") {
        normal = Eigen::Vector3d::Unit(text[0] - 'x');
        return true;
    }
    return ParseNumbers(text, 3, normal.data());
}

// The text split at ':' into exactly `count` parts.
bool SplitColons(std::string_view text, std::size_t count, std::string_view* parts) {
    for (std::size_t k = 0; k < count; ++k) {
        const std::size_t colon = text.find(':');
        if ((colon == std::string_view::npos) != (k + 1 == count)) return false;
        parts[k] = text.substr(0, colon);
        text = colon == std::string_view::npos ? std::string_view() : text.substr(colon + 1);
    }
    return true;
}

std::string Vec(const Eigen::Vector3d& v) { return fmt::format("{:.17g},{:.17g},{:.17g}", v.x(), v.y(), v.z()); }

// "z" for a unit axis, so the command reads as typed; else the vector.
std::string NormalText(const Eigen::Vector3d& n) {
    for (int d = 0; d < 3; ++d)
        if (n == Eigen::Vector3d::Unit(d)) return std::string(1, char('x' + d));
    return Vec(n);
}

bool Normal(const Eigen::Vector3d& n) { return n.allFinite() && n.norm() > 0; }

}  // namespace

Result<ClipBox> ParseClipBox(std::string_view text) {
    double v[6];
    if (!ParseNumbers(text, 6, v))
        return Fail(fmt::format("clip_box: expected xmin,ymin,zmin,xmax,ymax,zmax (world units), got '{}'", text));
    ClipBox box{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
    if (!(box.min.array() <= box.max.array()).all())
        return Fail(fmt::format("clip_box: each min must be <= its max, got '{}'", text));
    return box;
}

Result<ClipSlab> ParseClipSlab(std::string_view text) {
    std::string_view parts[3];
    ClipSlab slab;
    if (!SplitColons(text, 3, parts) || !ParseNormal(parts[0], slab.normal) || !ParseNumbers(parts[1], 1, &slab.offset) ||
        !ParseNumbers(parts[2], 1, &slab.thickness))
        return Fail(fmt::format("clip_slab: expected AXIS:OFFSET:THICKNESS or nx,ny,nz:OFFSET:THICKNESS (AXIS x, y or "
                                "z), got '{}'", text));
    if (!Normal(slab.normal)) return Fail(fmt::format("clip_slab: the normal must not be zero, got '{}'", text));
    if (!(slab.thickness >= 0)) return Fail(fmt::format("clip_slab: the thickness must be >= 0, got '{}'", text));
    return slab;
}

Result<ClipSection> ParseSection(std::string_view text) {
    std::string_view parts[2];
    ClipSection section;
    if (!SplitColons(text, 2, parts) || !ParseNormal(parts[0], section.normal) || !ParseNumbers(parts[1], 1, &section.offset))
        return Fail(fmt::format("section: expected nx,ny,nz:OFFSET or AXIS:OFFSET (keeps n.p <= OFFSET), got '{}'", text));
    if (!Normal(section.normal)) return Fail(fmt::format("section: the normal must not be zero, got '{}'", text));
    return section;
}

std::string FormatClipBox(const ClipBox& b) { return Vec(b.min) + "," + Vec(b.max); }
std::string FormatClipSlab(const ClipSlab& s) {
    return fmt::format("{}:{:.17g}:{:.17g}", NormalText(s.normal), s.offset, s.thickness);
}
std::string FormatSection(const ClipSection& s) { return fmt::format("{}:{:.17g}", NormalText(s.normal), s.offset); }

Result<void> ValidateClip(const ClipRegion& clip) {
    for (const ClipBox& b : clip.boxes)
        if (!b.min.allFinite() || !b.max.allFinite() || !(b.min.array() <= b.max.array()).all())
            return Fail(fmt::format("clip_box: each min must be <= its max (finite), got {}", FormatClipBox(b)));
    for (const ClipSlab& s : clip.slabs)
        if (!Normal(s.normal) || !std::isfinite(s.offset) || !(s.thickness >= 0) || !std::isfinite(s.thickness))
            return Fail(fmt::format("clip_slab: needs a non-zero normal and a finite thickness >= 0, got {}",
                                    FormatClipSlab(s)));
    for (const ClipSection& s : clip.sections)
        if (!Normal(s.normal) || !std::isfinite(s.offset))
            return Fail(fmt::format("section: needs a non-zero normal and a finite offset, got {}", FormatSection(s)));
    if (clip.invert && !clip.Active()) return Fail("clip_invert: there is no clip box, slab or section to invert");
    return {};
}

std::string ClipOptions(const ClipRegion& clip) {
    std::string s;
    for (const ClipBox& b : clip.boxes) s += " --clip-box " + FormatClipBox(b);
    for (const ClipSlab& slab : clip.slabs) s += " --clip-slab " + FormatClipSlab(slab);
    for (const ClipSection& section : clip.sections) s += " --section " + FormatSection(section);
    if (clip.invert && clip.Active()) s += " --clip-invert";
    return s;
}

bool KeepsPoint(const ClipRegion& clip, const Eigen::Vector3d& p) {
    bool kept = clip.boxes.empty();
    for (const ClipBox& b : clip.boxes)
        if ((p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all()) kept = true;
    for (const ClipSlab& s : clip.slabs) {
        const double d = s.normal.dot(p);
        kept = kept && d >= s.offset && d <= s.offset + s.thickness;
    }
    for (const ClipSection& s : clip.sections) kept = kept && s.normal.dot(p) <= s.offset;
    return kept != clip.invert;
}

std::vector<char> KeptMask(const PointCloud& cloud, const ClipRegion& clip, int threads) {
    const std::size_t n = cloud.Size();
    std::vector<char> keep(n);
    const int threadCount = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(static) num_threads(threadCount)
    for (std::size_t i = 0; i < n; ++i) keep[i] = KeepsPoint(clip, cloud.World(i));
    return keep;
}

namespace {

// to = the values of `from` whose flag is set, in order; `to` may be `from` itself (the
// writes then trail the reads).
template <class T>
void GatherKept(const std::vector<T>& from, std::vector<T>& to, std::span<const char> keep, std::size_t kept) {
    if (from.empty()) {
        to.clear();
        return;
    }
    if (&from != &to) to.resize(kept);
    std::size_t out = 0;
    for (std::size_t i = 0; i < keep.size(); ++i)
        if (keep[i]) to[out++] = from[i];
    to.resize(kept);
    to.shrink_to_fit();
}

// Every column of `from` gathered into `to` (which may be `from`), and the range ends and
// ids moved to the kept points.
std::size_t GatherKeptPoints(const PointCloud& from, PointCloud& to, std::span<const char> keep,
                             std::span<std::size_t> rangeEnds, std::vector<std::uint64_t>& ids) {
    const std::size_t n = from.Size();
    LUCENT_CHECK(keep.size() == n && (ids.empty() || ids.size() == n));
    if (ids.empty()) {
        ids.resize(n);
        for (std::size_t i = 0; i < n; ++i) ids[i] = i;
    }
    std::size_t kept = 0, range = 0;
    for (std::size_t i = 0; i < n; ++i) {
        for (; range < rangeEnds.size() && rangeEnds[range] <= i; ++range) rangeEnds[range] = kept;
        kept += keep[i] != 0;
    }
    for (; range < rangeEnds.size(); ++range) rangeEnds[range] = kept;
    if (&from != &to) {
        to.origin = from.origin, to.crs = from.crs, to.depthCameraImage = from.depthCameraImage;
        to.attributes.clear();
        for (const Attribute& a : from.attributes) to.attributes.emplace_back(a.name, a.Type());
    }
    GatherKept(from.x, to.x, keep, kept), GatherKept(from.y, to.y, keep, kept), GatherKept(from.z, to.z, keep, kept);
    GatherKept(from.rgba, to.rgba, keep, kept);
    GatherKept(from.nx, to.nx, keep, kept), GatherKept(from.ny, to.ny, keep, kept), GatherKept(from.nz, to.nz, keep, kept);
    for (std::size_t k = 0; k < from.attributes.size(); ++k)
        std::visit([&](const auto& values) {
            GatherKept(values, std::get<std::decay_t<decltype(values)>>(to.attributes[k].values), keep, kept);
        }, from.attributes[k].values);
    GatherKept(ids, ids, keep, kept);
    return kept;
}

}  // namespace

std::size_t KeepPoints(PointCloud& cloud, std::span<const char> keep, std::span<std::size_t> rangeEnds,
                       std::vector<std::uint64_t>& ids) {
    return GatherKeptPoints(cloud, cloud, keep, rangeEnds, ids);
}

std::size_t CopyKeptPoints(const PointCloud& cloud, std::span<const char> keep, PointCloud& kept,
                           std::span<std::size_t> rangeEnds, std::vector<std::uint64_t>& ids) {
    LUCENT_CHECK(&cloud != &kept);
    return GatherKeptPoints(cloud, kept, keep, rangeEnds, ids);
}

std::string NothingKeptMessage(const ClipRegion& clip, std::size_t points) {
    const std::string_view field = !clip.boxes.empty() ? "clip_box" : !clip.slabs.empty() ? "clip_slab" : "section";
    return fmt::format("{}: keeps none of the cloud's {} points (coordinates are world ones, as `lucent info` prints "
                       "the bounds){}", field, points, clip.invert ? ", with clip_invert" : "");
}

Result<std::size_t> ClipCloud(PointCloud& cloud, const ClipRegion& clip, std::span<std::size_t> rangeEnds,
                              std::vector<std::uint64_t>& ids, int threads) {
    LUCENT_TRY(ValidateClip(clip));
    const std::size_t n = cloud.Size();
    const std::vector<char> keep = KeptMask(cloud, clip, threads);
    const std::size_t kept = std::size_t(std::count(keep.begin(), keep.end(), char(1)));
    if (kept == 0) return Fail(NothingKeptMessage(clip, n));
    ids.clear();
    if (kept == n) return kept;
    return KeepPoints(cloud, keep, rangeEnds, ids);
}

}  // namespace lucent::pipelines
