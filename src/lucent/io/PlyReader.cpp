#include "lucent/io/PlyReader.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include <sys/mman.h>

#include <omp.h>

#include "lucent/core/RecycledMemory.h"
#include "lucent/io/MappedFile.h"
#include "lucent/io/PlyFormat.h"

namespace lucent::io {
namespace {

enum class Encoding { Ascii, BinaryLittleEndian, BinaryBigEndian };

struct Property {
    std::string name;
    ScalarType type = ScalarType::Float32;  // the value type, or a list's item type
    std::optional<ScalarType> listCount;    // the count type of a list property
    bool IsList() const { return listCount.has_value(); }
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> properties;

    bool HasLists() const {
        return std::any_of(properties.begin(), properties.end(), [](const Property& p) { return p.IsList(); });
    }
    // Bytes of the scalar properties plus the count fields of the lists: the least a
    // binary record can take.
    std::size_t MinimumBinarySize() const {
        std::size_t size = 0;
        for (const Property& p : properties) size += SizeOf(p.IsList() ? *p.listCount : p.type);
        return size;
    }
};

struct Header {
    Encoding encoding = Encoding::Ascii;
    std::vector<Element> elements;
    std::size_t bodyOffset = 0;  // first byte after "end_header\n"
    std::size_t bodyLine = 0;    // 1-based number of the first body line (for ascii errors)
};

std::vector<std::string_view> SplitWords(std::string_view text) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
        const std::size_t start = i;
        while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
        if (i > start) words.push_back(text.substr(start, i - start));
    }
    return words;
}

// Quotes a piece of the input for an error message, cut short and made printable.
std::string Quote(std::string_view text) {
    std::string out = "'";
    for (char c : text.substr(0, 40)) out += (c >= 32 && c < 127) ? c : '?';
    if (text.size() > 40) out += "...";
    return out + "'";
}

std::string Plural(const Element& e) {
    if (e.name == "vertex") return "vertices";
    if (e.name == "face") return "faces";
    return "'" + e.name + "' elements";
}

Error Truncated(const std::string& file, const Element& e, std::uint64_t found) {
    return Fail(file + ": header promises " + std::to_string(e.count) + " " + Plural(e) + ", file ends after " +
                std::to_string(found));
}

// The first line is "ply"; trailing blanks (as some writers leave, "ply ") are allowed.
bool HasPlyMagic(std::string_view text) {
    if (!text.starts_with("ply")) return false;
    const std::size_t newline = text.substr(0, 256).find('\n');
    if (newline == std::string_view::npos) return false;
    return text.substr(3, newline - 3).find_first_not_of(" \t\r") == std::string_view::npos;
}

Result<Header> ParseHeader(std::string_view text, const std::string& file) {
    if (!HasPlyMagic(text)) return Fail(file + ": not a ply file (missing \"ply\" magic)");
    Header header;
    bool haveFormat = false;
    std::unordered_set<std::string> propertyNames;  // of the current element
    std::size_t pos = 0, line = 0;
    while (pos < text.size()) {
        const std::size_t newline = text.find('\n', pos);
        if (newline == std::string_view::npos) break;  // a header line always ends in '\n'
        std::string_view content = text.substr(pos, newline - pos);
        pos = newline + 1;
        ++line;
        if (!content.empty() && content.back() == '\r') content.remove_suffix(1);
        if (line == 1) continue;  // "ply"
        const std::string at = file + ":" + std::to_string(line) + ": ";
        const std::vector<std::string_view> words = SplitWords(content);
        if (words.empty()) continue;
        const std::string_view keyword = words[0];
        if (keyword == "comment" || keyword == "obj_info") continue;
        if (keyword == "end_header") {
            if (!haveFormat) return Fail(file + ": missing format line");
            header.bodyOffset = pos;
            header.bodyLine = line + 1;
            return header;
        }
        if (keyword == "format") {
            if (words.size() != 3) return Fail(at + "expected 'format <encoding> 1.0'");
            if (words[1] == "ascii") header.encoding = Encoding::Ascii;
            else if (words[1] == "binary_little_endian") header.encoding = Encoding::BinaryLittleEndian;
            else if (words[1] == "binary_big_endian") header.encoding = Encoding::BinaryBigEndian;
            else
                return Fail(at + "unknown format " + Quote(words[1]) +
                            " (expected ascii, binary_little_endian or binary_big_endian)");
            haveFormat = true;
        } else if (keyword == "element") {
            if (words.size() != 3) return Fail(at + "expected 'element <name> <count>'");
            Element e;
            e.name = std::string(words[1]);
            const auto [end, ec] = std::from_chars(words[2].data(), words[2].data() + words[2].size(), e.count);
            if (ec != std::errc() || end != words[2].data() + words[2].size())
                return Fail(at + "bad count " + Quote(words[2]) + " for element '" + e.name + "'");
            header.elements.push_back(std::move(e));
            propertyNames.clear();
        } else if (keyword == "property") {
            if (header.elements.empty()) return Fail(at + "property before any element");
            Element& e = header.elements.back();
            Property p;
            if (words.size() >= 2 && words[1] == "list") {
                if (words.size() != 5) return Fail(at + "expected 'property list <count type> <item type> <name>'");
                const auto countType = ply::ParseType(words[2]);
                if (!countType) return Fail(at + "unknown property type " + Quote(words[2]));
                if (IsFloatingPoint(*countType)) return Fail(at + "list count type must be an integer type");
                const auto itemType = ply::ParseType(words[3]);
                if (!itemType) return Fail(at + "unknown property type " + Quote(words[3]));
                p.listCount = *countType;
                p.type = *itemType;
                p.name = std::string(words[4]);
            } else {
                if (words.size() != 3) return Fail(at + "expected 'property <type> <name>'");
                const auto type = ply::ParseType(words[1]);
                if (!type) return Fail(at + "unknown property type " + Quote(words[1]));
                p.type = *type;
                p.name = std::string(words[2]);
            }
            // A set, not a scan of the earlier names: a hostile header may list millions.
            if (!propertyNames.insert(p.name).second)
                return Fail(at + "property '" + p.name + "' appears twice in element '" + e.name + "'");
            e.properties.push_back(std::move(p));
        } else {
            return Fail(at + "unexpected header line " + Quote(content));
        }
    }
    return Fail(file + ": missing end_header");
}

template <class T, bool Swap>
inline T Load(const std::byte* p) {
    if constexpr (!Swap || sizeof(T) == 1) {
        T v;
        std::memcpy(&v, p, sizeof v);
        return v;
    } else {
        using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                     std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
        U u;
        std::memcpy(&u, p, sizeof u);
        if constexpr (sizeof(T) == 2) u = __builtin_bswap16(u);
        else if constexpr (sizeof(T) == 4) u = __builtin_bswap32(u);
        else u = __builtin_bswap64(u);
        T v;
        std::memcpy(&v, &u, sizeof v);
        return v;
    }
}

// Calls f.operator()<T, Swap>() for the C++ type of `type`; the per-property loops are
// instantiated once per (type, byte order), so no branch runs per value.
template <class F>
void Dispatch(ScalarType type, bool swap, F&& f) {
    auto withType = [&]<class T>() {
        if (swap) f.template operator()<T, true>();
        else f.template operator()<T, false>();
    };
    switch (type) {
        case ScalarType::Int8: withType.template operator()<std::int8_t>(); break;
        case ScalarType::UInt8: withType.template operator()<std::uint8_t>(); break;
        case ScalarType::Int16: withType.template operator()<std::int16_t>(); break;
        case ScalarType::UInt16: withType.template operator()<std::uint16_t>(); break;
        case ScalarType::Int32: withType.template operator()<std::int32_t>(); break;
        case ScalarType::UInt32: withType.template operator()<std::uint32_t>(); break;
        case ScalarType::Float32: withType.template operator()<float>(); break;
        case ScalarType::Float64: withType.template operator()<double>(); break;
    }
}

double LoadAsDouble(ScalarType type, bool swap, const std::byte* p) {
    double v = 0;
    Dispatch(type, swap, [&]<class T, bool Swap>() { v = double(Load<T, Swap>(p)); });
    return v;
}

// An 8-bit channel from a colour value: 8-bit as is, 16-bit scaled (round(v / 257)),
// floating point as [0, 1]; anything else clamped to [0, 255].
template <class T>
inline std::uint32_t ColourByte(T v) {
    if constexpr (std::is_same_v<T, std::uint8_t>) {
        return v;
    } else if constexpr (std::is_floating_point_v<T>) {
        if (!(v > T(0))) return 0;  // also NaN
        if (v >= T(1)) return 255;
        return std::uint32_t(v * T(255) + T(0.5));
    } else if constexpr (sizeof(T) == 2) {
        const std::int32_t w = std::max<std::int32_t>(std::int32_t(v), 0);
        return std::uint32_t(w + 128) / 257u;
    } else {
        return std::uint32_t(std::clamp<std::int64_t>(std::int64_t(v), 0, 255));
    }
}

enum class Role { PositionFloat, PositionOffset, Normal, Colour, Attribute };

// One scalar vertex property: where it sits in a compact record (lists removed), and
// which column it fills.
struct Column {
    std::size_t offset = 0;
    ScalarType type = ScalarType::Float32;
    Role role = Role::Attribute;
    int axis = 0;              // x/y/z, nx/ny/nz or red/green/blue
    std::size_t attribute = 0;  // index into cloud.attributes
};

struct VertexLayout {
    std::vector<Column> columns;        // in file order
    std::vector<std::size_t> compactOffset;  // per property; for lists unused
    std::size_t compactStride = 0;      // bytes of the scalar properties
    bool positionsDouble = false;       // any of x/y/z is not float32
    bool hasColour = false, hasNormals = false;
    std::size_t xColumn = 0, yColumn = 0, zColumn = 0;
};

// Finds the first scalar property named one of `names`; -1 if none.
template <class Names>
int FindProperty(const Element& e, const Names& names) {
    for (std::size_t i = 0; i < e.properties.size(); ++i)
        if (!e.properties[i].IsList() &&
            std::find(names.begin(), names.end(), e.properties[i].name) != names.end())
            return int(i);
    return -1;
}

Result<VertexLayout> PlanVertexColumns(const Element& vertex, const std::string& file, const ReadOptions& options,
                                       PointCloud& cloud) {
    VertexLayout layout;
    int position[3], colour[3], normal[3];
    for (int a = 0; a < 3; ++a) {
        const std::string_view name = ply::kPosition[std::size_t(a)];
        position[a] = FindProperty(vertex, std::array{name});
        if (position[a] < 0) {
            for (const Property& p : vertex.properties)
                if (p.name == name) return Fail(file + ": vertex property '" + p.name + "' is a list, not a coordinate");
            return Fail(file + ": vertex element has no '" + std::string(name) + "' property");
        }
        if (vertex.properties[std::size_t(position[a])].type != ScalarType::Float32) layout.positionsDouble = true;
        colour[a] = FindProperty(vertex, ply::kColour[std::size_t(a)]);
        normal[a] = FindProperty(vertex, ply::kNormal[std::size_t(a)]);
    }
    layout.hasColour = colour[0] >= 0 && colour[1] >= 0 && colour[2] >= 0;
    layout.hasNormals = normal[0] >= 0 && normal[1] >= 0 && normal[2] >= 0;

    layout.compactOffset.assign(vertex.properties.size(), 0);
    for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
        const Property& p = vertex.properties[i];
        if (p.IsList()) {
            if (options.warn) options.warn(file + ": vertex list property '" + p.name + "' skipped");
            continue;
        }
        Column c;
        c.offset = layout.compactStride;
        c.type = p.type;
        layout.compactOffset[i] = layout.compactStride;
        layout.compactStride += SizeOf(p.type);
        const int index = int(i);
        bool assigned = false;
        for (int a = 0; a < 3 && !assigned; ++a) {
            if (index == position[a]) {
                c.role = layout.positionsDouble ? Role::PositionOffset : Role::PositionFloat;
                c.axis = a;
                (a == 0 ? layout.xColumn : a == 1 ? layout.yColumn : layout.zColumn) = layout.columns.size();
                assigned = true;
            } else if (layout.hasColour && index == colour[a]) {
                c.role = Role::Colour, c.axis = a, assigned = true;
            } else if (layout.hasNormals && index == normal[a]) {
                c.role = Role::Normal, c.axis = a, assigned = true;
            }
        }
        if (!assigned) {
            c.role = Role::Attribute;
            c.attribute = cloud.attributes.size();
            cloud.attributes.emplace_back(p.name, p.type);
        }
        layout.columns.push_back(c);
    }
    return layout;
}

void ResizeColumns(PointCloud& cloud, const VertexLayout& layout, std::size_t n) {
    cloud.x.resize(n), cloud.y.resize(n), cloud.z.resize(n);
    if (layout.hasColour) cloud.rgba.resize(n, 0xFF000000u);  // channels are OR-ed in
    if (layout.hasNormals) cloud.nx.resize(n), cloud.ny.resize(n), cloud.nz.resize(n);
    for (Attribute& a : cloud.attributes) a.Resize(n);
}

// Reserves a column and asks for transparent huge pages on it before anything touches
// it: first-touch page faults on fresh memory were most of the read time (one fault per
// 4 KiB; with 2 MiB pages, 512 times fewer).
template <class T>
void ReserveColumn(std::vector<T>& column, std::size_t n) {
    column.reserve(n);
#ifdef MADV_HUGEPAGE
    constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
    const auto begin = (reinterpret_cast<std::uintptr_t>(column.data()) + kHuge - 1) & ~(kHuge - 1);
    const auto end = (reinterpret_cast<std::uintptr_t>(column.data() + column.capacity())) & ~(kHuge - 1);
    if (column.empty() && end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
    // The resize after this touches the column first, on one thread: fault it in on all.
    if (column.empty()) PrefaultInParallel(column.data(), column.capacity() * sizeof(T));
}

void ReserveColumns(PointCloud& cloud, const VertexLayout& layout, std::size_t n) {
    ReserveColumn(cloud.x, n), ReserveColumn(cloud.y, n), ReserveColumn(cloud.z, n);
    if (layout.hasColour) ReserveColumn(cloud.rgba, n);
    if (layout.hasNormals) ReserveColumn(cloud.nx, n), ReserveColumn(cloud.ny, n), ReserveColumn(cloud.nz, n);
    for (Attribute& a : cloud.attributes) std::visit([n](auto& v) { ReserveColumn(v, n); }, a.values);
}

std::vector<float>& Axis(std::vector<float>& x, std::vector<float>& y, std::vector<float>& z, int axis) {
    return axis == 0 ? x : axis == 1 ? y : z;
}

// Decodes n records at `records` (stride bytes apart, properties at the columns'
// offsets) into points [first, first + n) of the cloud, one tight loop per column.
void DecodeRecords(const std::byte* records, std::size_t stride, std::size_t n, bool swap,
                   const VertexLayout& layout, PointCloud& cloud, std::size_t first) {
    for (const Column& c : layout.columns) {
        const std::byte* src = records + c.offset;
        Dispatch(c.type, swap, [&]<class T, bool Swap>() {
            switch (c.role) {
                case Role::PositionFloat: {
                    float* dst = Axis(cloud.x, cloud.y, cloud.z, c.axis).data() + first;
                    for (std::size_t i = 0; i < n; ++i) dst[i] = float(Load<T, Swap>(src + i * stride));
                    break;
                }
                case Role::PositionOffset: {
                    float* dst = Axis(cloud.x, cloud.y, cloud.z, c.axis).data() + first;
                    const double origin = cloud.origin[c.axis];
                    for (std::size_t i = 0; i < n; ++i)
                        dst[i] = float(double(Load<T, Swap>(src + i * stride)) - origin);
                    break;
                }
                case Role::Normal: {
                    float* dst = Axis(cloud.nx, cloud.ny, cloud.nz, c.axis).data() + first;
                    for (std::size_t i = 0; i < n; ++i) dst[i] = float(Load<T, Swap>(src + i * stride));
                    break;
                }
                case Role::Colour: {
                    std::uint32_t* dst = cloud.rgba.data() + first;
                    const int shift = 8 * c.axis;
                    for (std::size_t i = 0; i < n; ++i) dst[i] |= ColourByte(Load<T, Swap>(src + i * stride)) << shift;
                    break;
                }
                case Role::Attribute: {
                    T* dst = cloud.attributes[c.attribute].As<T>().data() + first;
                    for (std::size_t i = 0; i < n; ++i) dst[i] = Load<T, Swap>(src + i * stride);
                    break;
                }
            }
        });
    }
}

// The layout most point PLY files have: float x y z, then optionally uchar red green
// blue, then optionally float nx ny nz, nothing else, in the machine's byte order. One
// pass per record instead of one per column: about twice as fast on it.
enum class CommonLayout { None, Xyz, XyzRgb, XyzNormals, XyzRgbNormals };

CommonLayout DetectCommonLayout(const VertexLayout& layout, bool swap) {
    if (swap || layout.positionsDouble) return CommonLayout::None;
    struct Expected { Role role; ScalarType type; int axis; std::size_t offset; };
    std::vector<Expected> expected;
    std::size_t offset = 0;
    for (int a = 0; a < 3; ++a, offset += 4) expected.push_back({Role::PositionFloat, ScalarType::Float32, a, offset});
    if (layout.hasColour)
        for (int a = 0; a < 3; ++a, offset += 1) expected.push_back({Role::Colour, ScalarType::UInt8, a, offset});
    if (layout.hasNormals)
        for (int a = 0; a < 3; ++a, offset += 4) expected.push_back({Role::Normal, ScalarType::Float32, a, offset});
    if (layout.columns.size() != expected.size()) return CommonLayout::None;
    for (std::size_t k = 0; k < expected.size(); ++k) {
        const Column& c = layout.columns[k];
        const Expected& e = expected[k];
        if (c.role != e.role || c.type != e.type || c.axis != e.axis || c.offset != e.offset) return CommonLayout::None;
    }
    if (layout.hasColour) return layout.hasNormals ? CommonLayout::XyzRgbNormals : CommonLayout::XyzRgb;
    return layout.hasNormals ? CommonLayout::XyzNormals : CommonLayout::Xyz;
}

template <bool Colour, bool Normals>
void DecodeCommon(const std::byte* records, std::size_t stride, std::size_t n, PointCloud& cloud, std::size_t first) {
    float* x = cloud.x.data() + first;
    float* y = cloud.y.data() + first;
    float* z = cloud.z.data() + first;
    std::uint32_t* rgba = Colour ? cloud.rgba.data() + first : nullptr;
    float* nx = Normals ? cloud.nx.data() + first : nullptr;
    float* ny = Normals ? cloud.ny.data() + first : nullptr;
    float* nz = Normals ? cloud.nz.data() + first : nullptr;
    constexpr std::size_t kNormalOffset = Colour ? 15 : 12;
    for (std::size_t i = 0; i < n; ++i) {
        const std::byte* p = records + i * stride;
        std::memcpy(x + i, p, 4), std::memcpy(y + i, p + 4, 4), std::memcpy(z + i, p + 8, 4);
        if constexpr (Colour)
            rgba[i] = PackRgb(std::uint8_t(p[12]), std::uint8_t(p[13]), std::uint8_t(p[14]));
        if constexpr (Normals) {
            std::memcpy(nx + i, p + kNormalOffset, 4);
            std::memcpy(ny + i, p + kNormalOffset + 4, 4);
            std::memcpy(nz + i, p + kNormalOffset + 8, 4);
        }
    }
}

void DecodeBlock(const std::byte* records, std::size_t stride, std::size_t n, bool swap, const VertexLayout& layout,
                 CommonLayout common, PointCloud& cloud, std::size_t first) {
    switch (common) {
        case CommonLayout::Xyz: return DecodeCommon<false, false>(records, stride, n, cloud, first);
        case CommonLayout::XyzRgb: return DecodeCommon<true, false>(records, stride, n, cloud, first);
        case CommonLayout::XyzNormals: return DecodeCommon<false, true>(records, stride, n, cloud, first);
        case CommonLayout::XyzRgbNormals: return DecodeCommon<true, true>(records, stride, n, cloud, first);
        case CommonLayout::None: return DecodeRecords(records, stride, n, swap, layout, cloud, first);
    }
}

// The double origin: the first point rounded to whole units, so offsets of a cloud a
// few kilometres across stay exact to a fraction of a millimetre.
void ChooseOrigin(const std::byte* record, bool swap, const VertexLayout& layout, PointCloud& cloud) {
    if (!layout.positionsDouble) return;
    const std::size_t index[3] = {layout.xColumn, layout.yColumn, layout.zColumn};
    for (int a = 0; a < 3; ++a) {
        const Column& c = layout.columns[index[a]];
        const double v = std::round(LoadAsDouble(c.type, swap, record + c.offset));
        cloud.origin[a] = std::isfinite(v) ? v : 0.0;
    }
}

// Records per block: a block's bytes stay in cache while each column loop runs over it.
std::size_t BlockRecords(std::size_t stride) { return std::max<std::size_t>(1, (std::size_t(256) << 10) / std::max<std::size_t>(stride, 1)); }

// Decodes n fixed-size records (`stride` bytes apart) into rows [0, n) of `cloud`, in
// cache-sized blocks on every thread, each block into its own rows. rowsDone, if given,
// is called on the first thread after each of its blocks with the rows up to that
// block's end (a progress bar's pace, not a count of the rows finished).
void DecodeBlocksInParallel(const std::byte* records, std::size_t stride, std::size_t n, bool swap,
                            const VertexLayout& layout, CommonLayout common, PointCloud& cloud,
                            const std::function<void(std::size_t)>& rowsDone = {}) {
    const std::size_t block = BlockRecords(stride);
    const std::int64_t blocks = std::int64_t((n + block - 1) / block);
#pragma omp parallel for schedule(dynamic, 4)
    for (std::int64_t b = 0; b < blocks; ++b) {
        const std::size_t first = std::size_t(b) * block, count = std::min(block, n - first);
        DecodeBlock(records + first * stride, stride, count, swap, layout, common, cloud, first);
        if (rowsDone && omp_get_thread_num() == 0) rowsDone(first + count);
    }
}

// Walks one binary record with list properties; returns its end, or null if it runs
// past `end`. If `compact` is given, copies the scalar properties there.
const std::byte* WalkRecord(const Element& e, const std::byte* p, const std::byte* end, bool swap,
                            const std::vector<std::size_t>* compactOffset, std::byte* compact) {
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& prop = e.properties[k];
        if (prop.IsList()) {
            const std::size_t countSize = SizeOf(*prop.listCount);
            if (std::size_t(end - p) < countSize) return nullptr;
            const double count = LoadAsDouble(*prop.listCount, swap, p);
            p += countSize;
            if (count < 0) return nullptr;
            const std::size_t itemSize = SizeOf(prop.type);
            if (count > double(std::size_t(end - p) / itemSize)) return nullptr;
            p += std::size_t(count) * itemSize;
        } else {
            const std::size_t size = SizeOf(prop.type);
            if (std::size_t(end - p) < size) return nullptr;
            if (compact) std::memcpy(compact + (*compactOffset)[k], p, size);
            p += size;
        }
    }
    return p;
}

Result<const std::byte*> SkipBinaryElement(const Element& e, const std::byte* p, const std::byte* end, bool swap,
                                           const std::string& file) {
    if (!e.HasLists()) {
        const std::size_t size = e.MinimumBinarySize();
        if (size == 0) return p;
        const std::uint64_t available = std::uint64_t(end - p) / size;
        if (e.count > available) return Truncated(file, e, available);
        return p + e.count * size;
    }
    for (std::uint64_t i = 0; i < e.count; ++i) {
        p = WalkRecord(e, p, end, swap, nullptr, nullptr);
        if (!p) return Truncated(file, e, i);
    }
    return p;
}

Result<void> ReadBinaryVertices(const Element& vertex, const std::byte* p, const std::byte* end, bool swap,
                                const VertexLayout& layout, const std::string& file, const std::string& stage,
                                const ReadOptions& options, std::size_t fileSize, const std::byte* fileStart,
                                PointCloud& cloud) {
    const std::size_t block = BlockRecords(layout.compactStride);
    auto progress = [&](const std::byte* at) {
        ReportProgress(options.progress, stage, double(at - fileStart) / double(std::max<std::size_t>(fileSize, 1)));
    };
    if (!vertex.HasLists()) {
        // Fixed-size records decode straight from the mapping; the count is checked
        // against the file's size before anything is allocated.
        const std::size_t stride = layout.compactStride;
        const std::uint64_t available = std::uint64_t(end - p) / stride;
        if (vertex.count > available) return Truncated(file, vertex, available);
        const std::size_t n = std::size_t(vertex.count);
        ReserveColumns(cloud, layout, n);
        ResizeColumns(cloud, layout, n);
        if (n > 0) ChooseOrigin(p, swap, layout, cloud);
        const CommonLayout common = DetectCommonLayout(layout, swap);
        DecodeBlocksInParallel(p, stride, n, swap, layout, common, cloud,
                               [&](std::size_t rows) { progress(p + rows * stride); });
        progress(p + n * stride);
        return {};
    }
    // Records with lists: copy each record's scalars into a compact block, then decode
    // the block as above. Reserve only what the remaining bytes can hold.
    const std::size_t minimum = std::max<std::size_t>(vertex.MinimumBinarySize(), 1);
    ReserveColumns(cloud, layout, std::size_t(std::min<std::uint64_t>(vertex.count, std::size_t(end - p) / minimum)));
    std::vector<std::byte> compact(block * layout.compactStride);
    const CommonLayout common = DetectCommonLayout(layout, swap);
    std::uint64_t done = 0;
    while (done < vertex.count) {
        const std::size_t count = std::size_t(std::min<std::uint64_t>(block, vertex.count - done));
        for (std::size_t i = 0; i < count; ++i) {
            p = WalkRecord(vertex, p, end, swap, &layout.compactOffset, compact.data() + i * layout.compactStride);
            if (!p) return Truncated(file, vertex, done + i);
        }
        if (done == 0) ChooseOrigin(compact.data(), swap, layout, cloud);
        ResizeColumns(cloud, layout, std::size_t(done) + count);
        DecodeBlock(compact.data(), layout.compactStride, count, swap, layout, common, cloud, std::size_t(done));
        done += count;
        progress(p);
    }
    return {};
}

// Separators within a line; '\n' ends the line (and the record).
inline bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
inline bool EndsToken(char c) { return IsSpace(c) || c == '\n'; }

// Walks the body over the mapped text: one record per line (as every PLY writer does),
// blank lines skipped. Records are parsed in place, up to their '\n', so the text is
// scanned once.
class AsciiCursor {
public:
    AsciiCursor(std::string_view text, std::size_t firstLine)
        : p_(text.data()), end_(text.data() + text.size()), begin_(text.data()), line_(firstLine) {}

    // Moves to the start of the next non-blank line; false at the end of the file.
    bool SkipBlankLines() {
        while (p_ != end_) {
            const char* q = p_;
            while (q != end_ && IsSpace(*q)) ++q;
            if (q == end_) break;
            if (*q != '\n') return true;
            p_ = q + 1;
            ++line_;
        }
        p_ = end_;
        return false;
    }
    // Skips the rest of the current line and its '\n'.
    void SkipLine() {
        const void* newline = std::memchr(p_, '\n', std::size_t(end_ - p_));
        p_ = newline ? static_cast<const char*>(newline) + 1 : end_;
        if (newline) ++line_;
    }
    // After a record parsed up to `at` (its '\n' or the end of the file).
    void FinishLine(const char* at) {
        p_ = at;
        if (p_ != end_) ++p_, ++line_;
    }
    const char* Here() const { return p_; }
    const char* End() const { return end_; }
    std::size_t Line() const { return line_; }  // the line Here() is on, 1-based
    std::size_t Offset() const { return std::size_t(p_ - begin_); }

private:
    const char* p_;
    const char* end_;
    const char* begin_;
    std::size_t line_;
};

// Parses the number at p (not at a separator, before end) as T into dst and moves p
// past it; false if the token there is not a number of that type or is out of range.
template <class T>
bool ParseValue(const char*& p, const char* end, std::byte* dst) {
    const char* begin = p + (*p == '+');  // from_chars rejects a leading '+'
    T value;
    std::from_chars_result r;
    if constexpr (std::is_floating_point_v<T>) {
        r = std::from_chars(begin, end, value);  // 1e999 is an error here, as it should be
    } else {
        std::int64_t wide = 0;
        r = std::from_chars(begin, end, wide);
        if (r.ec == std::errc() &&
            (wide < std::int64_t(std::numeric_limits<T>::min()) || wide > std::int64_t(std::numeric_limits<T>::max())))
            return false;
        value = T(wide);
    }
    if (r.ec != std::errc() || (r.ptr != end && !EndsToken(*r.ptr))) return false;
    std::memcpy(dst, &value, sizeof value);
    p = r.ptr;
    return true;
}

using ParseFn = bool (*)(const char*&, const char*, std::byte*);

ParseFn ParserFor(ScalarType type) {
    ParseFn fn = nullptr;
    Dispatch(type, false, [&]<class T, bool>() { fn = &ParseValue<T>; });
    return fn;
}

Result<void> SkipAsciiElement(const Element& e, AsciiCursor& cursor, const std::string& file) {
    if (e.properties.empty()) return {};  // its records are empty lines, which we skip anyway
    for (std::uint64_t i = 0; i < e.count; ++i) {
        if (!cursor.SkipBlankLines()) return Truncated(file, e, i);
        cursor.SkipLine();
    }
    return {};
}

// The per-property parsers, chosen once per file.
struct AsciiParsers {
    std::vector<ParseFn> parse;  // per property; null for lists
    bool hasLists = false;
};

AsciiParsers MakeAsciiParsers(const Element& vertex) {
    AsciiParsers parsers;
    for (const Property& p : vertex.properties) parsers.parse.push_back(p.IsList() ? nullptr : ParserFor(p.type));
    parsers.hasLists = vertex.HasLists();
    return parsers;
}

// Parses the record on the cursor's line into `compact`; on success returns where the
// line ends (its '\n' or the end of the file).
Result<const char*> ParseAsciiRecord(const Element& vertex, const VertexLayout& layout, const AsciiParsers& parsers,
                                     const AsciiCursor& cursor, const std::string& file, std::byte* compact) {
    // Built only for an error: this runs once per line.
    auto at = [&]() { return file + ":" + std::to_string(cursor.Line()) + ": "; };
    const char* p = cursor.Here();
    const char* const end = cursor.End();
    auto skipSpaces = [&]() {
        while (p != end && IsSpace(*p)) ++p;
    };
    auto lineEnds = [&]() { return p == end || *p == '\n'; };
    auto tokenAt = [&](const char* start) {
        const char* stop = start;
        while (stop != end && !EndsToken(*stop)) ++stop;
        return std::string_view(start, std::size_t(stop - start));
    };
    auto countRest = [&]() {
        std::size_t n = 0;
        for (skipSpaces(); !lineEnds(); skipSpaces()) p += tokenAt(p).size(), ++n;
        return n;
    };
    const std::size_t properties = vertex.properties.size();
    for (std::size_t k = 0; k < properties; ++k) {
        skipSpaces();
        if (lineEnds()) {
            if (parsers.hasLists) return Fail(at() + "line ends before property '" + vertex.properties[k].name + "'");
            return Fail(at() + "expected " + std::to_string(properties) + " values, got " + std::to_string(k));
        }
        const char* start = p;
        if (!parsers.parse[k]) {  // a list: its length, then that many items
            const Property& prop = vertex.properties[k];
            std::uint32_t count = 0;
            std::byte lengthBytes[4];
            if (!ParseValue<std::uint32_t>(p, end, lengthBytes))
                return Fail(at() + "bad list length " + Quote(tokenAt(start)) + " for '" + prop.name + "'");
            std::memcpy(&count, lengthBytes, 4);
            for (std::uint32_t j = 0; j < count; ++j) {
                skipSpaces();
                if (lineEnds())
                    return Fail(at() + "list '" + prop.name + "' has fewer than " + std::to_string(count) + " items");
                p += tokenAt(p).size();
            }
            continue;
        }
        if (!parsers.parse[k](p, end, compact + layout.compactOffset[k])) {
            const Property& prop = vertex.properties[k];
            return Fail(at() + "bad value " + Quote(tokenAt(start)) + " for " + std::string(ply::TypeName(prop.type)) +
                        " property '" + prop.name + "'");
        }
    }
    skipSpaces();
    if (!lineEnds()) {
        if (parsers.hasLists) return Fail(at() + "extra values after the last property");
        return Fail(at() + "expected " + std::to_string(properties) + " values, got " +
                    std::to_string(properties + countRest()));
    }
    return p;
}

Result<void> ReadAsciiVertices(const Element& vertex, AsciiCursor& cursor, std::size_t bytesLeft,
                               const VertexLayout& layout, const std::string& file, const std::string& stage,
                               const ReadOptions& options, std::size_t bodyOffset, std::size_t fileSize,
                               PointCloud& cloud) {
    // Each value takes at least two bytes (a digit and a separator), which bounds what
    // a lying count can make us reserve.
    const std::size_t minimumLine = 2 * std::max<std::size_t>(vertex.properties.size(), 1);
    ReserveColumns(cloud, layout, std::size_t(std::min<std::uint64_t>(vertex.count, bytesLeft / minimumLine + 1)));
    const std::size_t block = BlockRecords(layout.compactStride);
    std::vector<std::byte> compact(block * layout.compactStride);
    const CommonLayout common = DetectCommonLayout(layout, false);
    const AsciiParsers parsers = MakeAsciiParsers(vertex);
    std::uint64_t done = 0;
    while (done < vertex.count) {
        const std::size_t count = std::size_t(std::min<std::uint64_t>(block, vertex.count - done));
        for (std::size_t i = 0; i < count; ++i) {
            if (!cursor.SkipBlankLines()) return Truncated(file, vertex, done + i);
            auto lineEnd = ParseAsciiRecord(vertex, layout, parsers, cursor, file, compact.data() + i * layout.compactStride);
            if (!lineEnd) return Fail(lineEnd.error());
            cursor.FinishLine(*lineEnd);
        }
        if (done == 0) ChooseOrigin(compact.data(), false, layout, cloud);
        ResizeColumns(cloud, layout, std::size_t(done) + count);
        DecodeBlock(compact.data(), layout.compactStride, count, false, layout, common, cloud, std::size_t(done));
        done += count;
        ReportProgress(options.progress, stage,
                       double(bodyOffset + cursor.Offset()) / double(std::max<std::size_t>(fileSize, 1)));
    }
    return {};
}

}  // namespace

namespace {

// Swap when the file's byte order is not the machine's.
bool SwapsBytes(const Header& header) {
    return (header.encoding == Encoding::BinaryBigEndian) != (std::endian::native == std::endian::big);
}

// Where a binary body's vertex records start: past the elements before them.
Result<const std::byte*> SkipToVertices(const Header& header, std::vector<Element>::const_iterator vertex,
                                        std::span<const std::byte> bytes, const std::string& file) {
    const std::byte* p = bytes.data() + header.bodyOffset;
    const std::byte* end = bytes.data() + bytes.size();
    for (auto e = header.elements.begin(); e != vertex; ++e) {
        auto next = SkipBinaryElement(*e, p, end, SwapsBytes(header), file);
        if (!next) return Fail(next.error());
        p = *next;
    }
    return p;
}

}  // namespace

Result<std::uint64_t> ReadPlyVertexCount(const std::filesystem::path& path) {
    auto mapped = MappedFile::Open(path);
    if (!mapped) return Fail(mapped.error());
    const std::string_view text(reinterpret_cast<const char*>(mapped->Bytes().data()), mapped->Size());
    auto header = ParseHeader(text, path.string());
    if (!header) return Fail(header.error());
    for (const Element& e : header->elements)
        if (e.name == "vertex") return e.count;
    return std::uint64_t(0);
}

Result<void> StreamPly(const std::filesystem::path& path, const ReadOptions& options, const BlockVisitor& visit) {
    auto mapped = MappedFile::Open(path);
    if (!mapped) return Fail(mapped.error());
    const std::span<const std::byte> bytes = mapped->Bytes();
    const std::string file = path.string();
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    auto header = ParseHeader(text, file);
    if (!header) return Fail(header.error());
    const auto vertexIt = std::find_if(header->elements.begin(), header->elements.end(),
                                       [](const Element& e) { return e.name == "vertex"; });
    if (vertexIt == header->elements.end()) return Fail(file + ": no vertex element, so no points to read");
    const Element& vertex = *vertexIt;
    if (header->encoding == Encoding::Ascii || vertex.HasLists())
        return Fail(file + ": read in blocks only from binary PLY without vertex list properties "
                           "(lucent convert it to .las or binary .ply first)");
    PointCloud block;
    auto layout = PlanVertexColumns(vertex, file, options, block);
    if (!layout) return Fail(layout.error());
    const bool swap = SwapsBytes(*header);
    const std::byte* end = bytes.data() + bytes.size();
    auto start = SkipToVertices(*header, vertexIt, bytes, file);
    if (!start) return Fail(start.error());
    const std::byte* p = *start;
    const std::size_t stride = layout->compactStride;
    const std::uint64_t available = std::uint64_t(end - p) / stride;
    if (vertex.count > available) return Truncated(file, vertex, available);
    const std::uint64_t n = vertex.count;
    if (n > 0) ChooseOrigin(p, swap, *layout, block);
    const CommonLayout common = DetectCommonLayout(*layout, swap);
    const std::string stage = "reading " + path.filename().string();
    // Blocks of about 8 MiB of records: large enough for the passes' loops, small in memory.
    const std::size_t blockPoints = BlockRecords(stride) * 32;
    const std::uint64_t rangeEnd = std::min(n, options.endRecord);
    for (std::uint64_t first = std::min(options.firstRecord, rangeEnd); first < rangeEnd; first += blockPoints) {
        const std::size_t count = std::size_t(std::min<std::uint64_t>(blockPoints, rangeEnd - first));
        ResizeColumns(block, *layout, count);
        if (layout->hasColour) std::fill(block.rgba.begin(), block.rgba.end(), 0xFF000000u);  // channels are OR-ed in
        const std::byte* records = p + first * stride;
        DecodeBlocksInParallel(records, stride, count, swap, *layout, common, block);
        LUCENT_TRY(visit(block, first));
        mapped->Release(std::size_t(records - bytes.data()), count * stride);
        ReportProgress(options.progress, stage,
                       double(first + count - options.firstRecord) / double(rangeEnd - options.firstRecord));
    }
    return {};
}

Result<PointCloud> ReadPly(const std::filesystem::path& path, const ReadOptions& options) {
    auto mapped = MappedFile::Open(path);
    if (!mapped) return Fail(mapped.error());
    return ReadPlyBytes(mapped->Bytes(), path.string(), options);
}

Result<PointCloud> ReadPlyBytes(std::span<const std::byte> bytes, const std::string& file, const ReadOptions& options) {
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    auto header = ParseHeader(text, file);
    if (!header) return Fail(header.error());

    const auto vertexIt = std::find_if(header->elements.begin(), header->elements.end(),
                                       [](const Element& e) { return e.name == "vertex"; });
    if (vertexIt == header->elements.end()) {
        std::string elements;
        for (std::size_t i = 0; i < std::min<std::size_t>(header->elements.size(), 4); ++i)
            elements += (i ? ", " : "") + header->elements[i].name + " " + std::to_string(header->elements[i].count);
        if (header->elements.size() > 4) elements += ", ...";
        return Fail(file + ": no vertex element, so no points to read (elements: " + (elements.empty() ? "none" : elements) + ")");
    }
    const Element& vertex = *vertexIt;

    PointCloud cloud;
    auto layout = PlanVertexColumns(vertex, file, options, cloud);
    if (!layout) return Fail(layout.error());
    const std::string stage = "reading " + std::filesystem::path(file).filename().string();
    ReportProgress(options.progress, stage, 0.0);

    if (header->encoding == Encoding::Ascii) {
        AsciiCursor cursor(text.substr(header->bodyOffset), header->bodyLine);
        for (auto e = header->elements.begin(); e != vertexIt; ++e) LUCENT_TRY(SkipAsciiElement(*e, cursor, file));
        LUCENT_TRY(ReadAsciiVertices(vertex, cursor, bytes.size() - header->bodyOffset - cursor.Offset(), *layout,
                                     file, stage, options, header->bodyOffset, bytes.size(), cloud));
    } else {
        const bool swap = SwapsBytes(*header);
        const std::byte* end = bytes.data() + bytes.size();
        auto start = SkipToVertices(*header, vertexIt, bytes, file);
        if (!start) return Fail(start.error());
        const std::byte* p = *start;
        LUCENT_TRY(ReadBinaryVertices(vertex, p, end, swap, *layout, file, stage, options, bytes.size(), bytes.data(),
                                      cloud));
    }
    ReportProgress(options.progress, stage, 1.0);
    return cloud;
}

}  // namespace lucent::io
