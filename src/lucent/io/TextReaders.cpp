#include "lucent/io/TextReaders.h"

#include <functional>
#include <mutex>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <functional>
#include <mutex>

#include "lucent/io/ByteReader.h"
#include "lucent/io/FilePaths.h"
#include "lucent/io/MappedFile.h"
#include "lucent/io/TextScanner.h"

namespace lucent::io {
namespace {

using Role = TextColumns::Role;
constexpr std::size_t kMaxFields = 64;

std::string Num(std::uint64_t v) { return std::to_string(v); }

std::string Lower(std::string_view s) {
    std::string out(s);
    for (auto& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// An attribute name from a column name: lower case, blanks as '_' ("M3C2 distance" ->
// "m3c2_distance"), since PLY property names cannot hold them.
std::string AttributeName(std::string_view column) {
    std::string out = Lower(column);
    std::replace_if(out.begin(), out.end(), [](char c) { return c == ' ' || c == '\t'; }, '_');
    return out;
}

std::optional<Role> RoleOf(std::string_view word) {
    const std::string w = Lower(word);
    if (w == "x") return Role::X;
    if (w == "y") return Role::Y;
    if (w == "z") return Role::Z;
    if (w == "r" || w == "red") return Role::Red;
    if (w == "g" || w == "green") return Role::Green;
    if (w == "b" || w == "blue") return Role::Blue;
    if (w == "i" || w == "intensity") return Role::Intensity;
    if (w == "nx" || w == "normal_x") return Role::NormalX;
    if (w == "ny" || w == "normal_y") return Role::NormalY;
    if (w == "nz" || w == "normal_z") return Role::NormalZ;
    if (w == "-" || w == "_") return Role::Skip;
    return std::nullopt;
}

bool IsComment(std::string_view line) {
    line = Trim(line);
    return line.empty() || line[0] == '#' || line.substr(0, 2) == "//";
}

// Where a read in blocks may start instead of at the first line (a rank's or a pass's
// record range): after `rows` rows, at byte `offset` and line `lineNumber`, with the
// columns in force there.
struct TextMark {
    std::uint64_t rows = 0;
    std::size_t offset = 0, lineNumber = 0;
    TextColumns layout;
};
// A mark every this many rows (the blocks' size, so a range starts at most a block early).
constexpr std::uint64_t kMarkRows = std::uint64_t(1) << 18;

// The columns a whole text file gives (those its in-core read ends with), so that a read
// in blocks can give every block all of them from its first row; and its rows, origin
// and marks, so that a read of a record range can start near it.
struct TextSchema {
    bool colour = false, normals = false, sixteenBitColour = false;
    std::vector<std::string> attributes;  // in the order the read creates them
    std::uint64_t rows = 0;
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    std::vector<TextMark> marks;  // by rows, one per kMarkRows
};

// Fills the cloud one line at a time. Columns that the layout names are created up
// front, so every row fills each of them.
//
// Three modes: Store (the whole file in one cloud), Discover (parse and check every row,
// store none: the first pass of a read in blocks, which settles the TextSchema: colour
// depth, columns) and Stream (the cloud holds the current block, with the schema's
// columns from the start; rows the in-core read would fill with grey or zero later are
// filled so at once).
class RowSink {
public:
    enum class Mode { Store, Discover, Stream };

    RowSink(PointCloud& cloud, const std::string& name) : cloud_(cloud), name_(name) {}

    void Discover() { mode_ = Mode::Discover; }
    void Stream(const TextSchema& schema) {
        mode_ = Mode::Stream;
        rgbaColumn_ = schema.colour, normalColumn_ = schema.normals, sixteenBit_ = schema.sixteenBitColour;
        for (const std::string& a : schema.attributes) AttributeSlot(a);
        streamedAttributes_ = schema.attributes.size();
    }
    TextSchema Schema() const {
        TextSchema schema{rgbaColumn_, normalColumn_, sixteenBit_, {}, rows_, cloud_.origin, marks_};
        for (const auto& a : cloud_.attributes) schema.attributes.push_back(a.name);
        return schema;
    }
    // Discover: after each row, where the next line starts; a mark every kMarkRows rows.
    void AfterRow(std::size_t offset, std::size_t lineNumber) {
        if (mode_ == Mode::Discover && rows_ % kMarkRows == 0) marks_.push_back({rows_, offset, lineNumber, layout_});
    }
    // Stream: carry on from `mark` as if the rows before it had been read (the block is
    // empty); the origin is the file's.
    Result<void> Resume(const TextMark& mark, const Eigen::Vector3d& origin) {
        rows_ = mark.rows;
        cloud_.origin = origin, originSet_ = true;
        return SetColumns(mark.layout);
    }
    // Rows added so far (in every block).
    std::uint64_t Rows() const { return rows_; }
    // Stream: the cloud's rows were handed on; the next block starts empty.
    void StartBlock() {
        cloud_.x.clear(), cloud_.y.clear(), cloud_.z.clear(), cloud_.rgba.clear();
        cloud_.nx.clear(), cloud_.ny.clear(), cloud_.nz.clear();
        for (auto& a : cloud_.attributes) a.As<float>().clear();
    }

    Result<void> SetColumns(const TextColumns& layout) {
        roles_.clear();
        layout_ = layout;
        bool have[3] = {}, rgb[3] = {}, normal[3] = {};
        for (const auto& c : layout.columns) {
            Slot slot{c.role, 0};
            switch (c.role) {
                case Role::X: case Role::Y: case Role::Z: have[int(c.role)] = true; break;
                case Role::Red: case Role::Green: case Role::Blue: rgb[int(c.role) - int(Role::Red)] = true; break;
                case Role::NormalX: case Role::NormalY: case Role::NormalZ: normal[int(c.role) - int(Role::NormalX)] = true; break;
                case Role::Intensity: slot.attribute = AttributeSlot("intensity"); break;
                case Role::Attribute: slot.attribute = AttributeSlot(c.name); break;
                case Role::Skip: break;
            }
            roles_.push_back(slot);
        }
        if (!have[0] || !have[1] || !have[2]) return Fail(name_ + ": the columns must name x, y and z");
        colour_ = rgb[0] && rgb[1] && rgb[2];
        normals_ = normal[0] && normal[1] && normal[2];
        if ((rgb[0] || rgb[1] || rgb[2]) && !colour_) return Fail(name_ + ": the columns name only part of r, g, b");
        if ((normal[0] || normal[1] || normal[2]) && !normals_) return Fail(name_ + ": the columns name only part of nx, ny, nz");
        if (mode_ == Mode::Stream && cloud_.attributes.size() != streamedAttributes_)
            return Fail(name_ + ": a column the first pass did not see (did the file change?)");
        // A later block may bring colour or normals an earlier one lacked: fill the gap
        // (streamed, the columns were there from the first row).
        if (mode_ == Mode::Stream) return {};
        if (colour_ && rows_ > 0) rgbaColumn_ = true;
        if (normals_ && rows_ > 0) normalColumn_ = true;
        if (mode_ == Mode::Discover) return {};
        const std::size_t n = cloud_.Size();
        if (colour_ && cloud_.rgba.size() < n) cloud_.rgba.resize(n, PackRgb(128, 128, 128));
        if (normals_ && cloud_.nx.size() < n) cloud_.nx.resize(n, 0.f), cloud_.ny.resize(n, 0.f), cloud_.nz.resize(n, 0.f);
        return {};
    }

    std::size_t FieldCount() const { return roles_.size(); }
    void Reserve(std::size_t n) {
        if (mode_ == Mode::Store) cloud_.Reserve(cloud_.Size() + n);
    }
    void SetTransform(const std::array<double, 16>& rowVector) { transform_ = rowVector, transformed_ = true; }
    void ClearTransform() { transformed_ = false; }
    void DropZeroPoints(bool drop) { dropZero_ = drop; }
    std::size_t ZeroPointsDropped() const { return zeroDropped_; }
    bool ColourClamped() const { return clamped_; }
    bool SixteenBitColour() const { return sixteenBit_; }

    // Parses the fields of one line (already split); `line` numbers the error.
    Result<void> Add(const std::string_view* fields, std::size_t count, std::size_t line) {
        if (count != roles_.size())
            return Fail(name_ + ":" + Num(line) + ": expected " + Num(roles_.size()) + " fields, got " + Num(count));
        double p[3] = {}, rgb[3] = {}, normal[3] = {};
        for (std::size_t k = 0; k < count; ++k) {
            const Slot& slot = roles_[k];
            if (slot.role == Role::Skip) continue;
            double v;
            if (!ParseNumber(fields[k], v))
                return Fail(name_ + ":" + Num(line) + ": field " + Num(k + 1) + " '" + std::string(fields[k].substr(0, 40)) + "' is not a number");
            switch (slot.role) {
                case Role::X: case Role::Y: case Role::Z: p[int(slot.role)] = v; break;
                case Role::Red: case Role::Green: case Role::Blue: rgb[int(slot.role) - int(Role::Red)] = v; break;
                case Role::NormalX: case Role::NormalY: case Role::NormalZ: normal[int(slot.role) - int(Role::NormalX)] = v; break;
                default: values_[k] = v; break;
            }
        }
        if (dropZero_ && p[0] == 0 && p[1] == 0 && p[2] == 0) {
            ++zeroDropped_;
            return {};
        }
        if (transformed_) {
            const auto& m = transform_;  // row vector times matrix: rows 0-2 rotate, row 3 translates
            const double q[3] = {p[0] * m[0] + p[1] * m[4] + p[2] * m[8] + m[12],
                                 p[0] * m[1] + p[1] * m[5] + p[2] * m[9] + m[13],
                                 p[0] * m[2] + p[1] * m[6] + p[2] * m[10] + m[14]};
            std::copy(q, q + 3, p);
            if (normals_) {
                const double r[3] = {normal[0] * m[0] + normal[1] * m[4] + normal[2] * m[8],
                                     normal[0] * m[1] + normal[1] * m[5] + normal[2] * m[9],
                                     normal[0] * m[2] + normal[1] * m[6] + normal[2] * m[10]};
                std::copy(r, r + 3, normal);
            }
        }
        if (!originSet_) {
            for (int a = 0; a < 3; ++a) cloud_.origin[a] = std::isfinite(p[a]) ? std::round(p[a]) : 0.0;
            originSet_ = true;
        }
        ++rows_;
        if (mode_ == Mode::Discover) {
            if (colour_) {
                rgbaColumn_ = true;
                for (int a = 0; a < 3; ++a) {
                    const double v = std::isfinite(rgb[a]) ? rgb[a] : 0.0;
                    if (v > 65535.0 || v < 0.0) clamped_ = true;
                    if (std::lround(std::clamp(v, 0.0, 65535.0)) > 255) sixteenBit_ = true;
                }
            }
            if (normals_) normalColumn_ = true;
            return {};
        }
        cloud_.x.push_back(float(p[0] - cloud_.origin[0]));
        cloud_.y.push_back(float(p[1] - cloud_.origin[1]));
        cloud_.z.push_back(float(p[2] - cloud_.origin[2]));
        if (colour_) {
            std::uint32_t c[3];
            for (int a = 0; a < 3; ++a) {
                const double v = std::isfinite(rgb[a]) ? rgb[a] : 0.0;
                if (v > 65535.0 || v < 0.0) clamped_ = true;
                c[a] = std::uint32_t(std::lround(std::clamp(v, 0.0, 65535.0)));
            }
            if (!sixteenBit_ && (c[0] > 255 || c[1] > 255 || c[2] > 255)) {
                if (mode_ == Mode::Stream) return Fail(name_ + ":" + Num(line) + ": 16-bit colour the first pass did not see (did the file change?)");
                SwitchToSixteenBitColour();
            }
            const int shift = sixteenBit_ ? 8 : 0;
            cloud_.rgba.push_back(PackRgb(std::uint8_t(c[0] >> shift), std::uint8_t(c[1] >> shift), std::uint8_t(c[2] >> shift)));
            if (mode_ == Mode::Store) {
                if (!colourRows_.empty() && colourRows_.back().second == cloud_.Size() - 1) ++colourRows_.back().second;
                else colourRows_.push_back({cloud_.Size() - 1, cloud_.Size()});
            }
            rgbaColumn_ = true;
        } else if (mode_ == Mode::Stream ? rgbaColumn_ : !cloud_.rgba.empty()) {
            cloud_.rgba.push_back(PackRgb(128, 128, 128));
        }
        if (normals_) {
            cloud_.nx.push_back(float(normal[0])), cloud_.ny.push_back(float(normal[1])), cloud_.nz.push_back(float(normal[2]));
            normalColumn_ = true;
        } else if (mode_ == Mode::Stream ? normalColumn_ : !cloud_.nx.empty()) {
            cloud_.nx.push_back(0.f), cloud_.ny.push_back(0.f), cloud_.nz.push_back(0.f);
        }
        // Attributes: the ones this layout names get their value, the others 0.
        for (auto& a : cloud_.attributes) a.As<float>().push_back(0.f);
        const std::size_t row = cloud_.Size() - 1;
        for (std::size_t k = 0; k < count; ++k)
            if (roles_[k].role == Role::Intensity || roles_[k].role == Role::Attribute)
                cloud_.attributes[roles_[k].attribute].As<float>()[row] = float(values_[k]);
        return {};
    }

private:
    struct Slot {
        Role role;
        std::size_t attribute;
    };

    // The first value above 255 shows the file holds 16-bit colour: the colours read so
    // far (all 0-255, so kept exactly) become value / 256, as the LAS reader reads them.
    void SwitchToSixteenBitColour() {
        sixteenBit_ = true;
        for (const auto& [begin, end] : colourRows_)
            for (std::size_t i = begin; i < end; ++i) {
                const std::uint32_t c = cloud_.rgba[i];
                cloud_.rgba[i] = PackRgb(std::uint8_t((c & 0xFF) >> 8), std::uint8_t(((c >> 8) & 0xFF) >> 8),
                                         std::uint8_t(((c >> 16) & 0xFF) >> 8));
            }
    }

    std::size_t AttributeSlot(const std::string& attributeName) {
        for (std::size_t i = 0; i < cloud_.attributes.size(); ++i)
            if (cloud_.attributes[i].name == attributeName) return i;
        cloud_.attributes.emplace_back(attributeName, ScalarType::Float32, cloud_.Size());
        return cloud_.attributes.size() - 1;
    }

    PointCloud& cloud_;
    const std::string& name_;
    std::vector<Slot> roles_;
    TextColumns layout_;           // the one roles_ came from
    std::vector<TextMark> marks_;  // Discover
    std::array<double, kMaxFields> values_{};
    std::array<double, 16> transform_{};
    std::vector<std::pair<std::size_t, std::size_t>> colourRows_;  // [begin, end) rows whose colour this sink read
    bool transformed_ = false, colour_ = false, normals_ = false, originSet_ = false, clamped_ = false, dropZero_ = false;
    bool sixteenBit_ = false;
    Mode mode_ = Mode::Store;
    std::uint64_t rows_ = 0;
    std::size_t streamedAttributes_ = 0;
    // Whether the in-core read's cloud has the column by now (Stream: the whole file's).
    bool rgbaColumn_ = false, normalColumn_ = false;
    std::size_t zeroDropped_ = 0;
};

void Warn(const ReadOptions& options, const std::string& message) {
    if (options.warn) options.warn(message);
}

void WarnColour(const RowSink& sink, const std::string& name, const ReadOptions& options) {
    if (sink.SixteenBitColour()) Warn(options, name + ": colour values above 255: read as 16-bit colour (value / 256, as for LAS)");
    if (sink.ColourClamped()) Warn(options, name + ": colour values outside " + (sink.SixteenBitColour() ? "0-65535" : "0-255") + " clamped");
}

// Malformed lines (a wrong field count, a field that is not a number). Strict: the first
// stops the read. Otherwise each is skipped and counted, as PDAL does, and reported once
// at the end; but when they are most of the lines the file is not what the reader takes,
// and the read fails.
class MalformedLines {
public:
    MalformedLines(const std::string& name, const ReadOptions& options) : name_(name), options_(options) {}

    // `error` is "name:line: what"; returns it to stop the read, or nothing to skip the line.
    // `good` is the count of lines read so far.
    Result<void> Skip(const std::string& error, std::size_t good) {
        if (options_.strict) return Fail(error);
        if (count_++ == 0) first_ = error;
        // A long run of nothing but bad lines (a binary file, the wrong format): stop early.
        if (count_ >= kEarlyStop && count_ > 4 * good) return TooMany(good);
        return {};
    }

    // After the last line, with `good` lines read.
    Result<void> Finish(std::size_t good) const {
        if (count_ == 0) return {};
        if (count_ > good) return TooMany(good);
        std::string first = first_;
        if (first.starts_with(name_ + ":")) first = "line " + first.substr(name_.size() + 1);
        Warn(options_, name_ + ": " + Num(count_) + (count_ == 1 ? " malformed line" : " malformed lines") +
                           " skipped (first: " + first + "); --strict stops at the first");
        return {};
    }

private:
    static constexpr std::size_t kEarlyStop = 1000;

    Error TooMany(std::size_t good) const {
        return Fail(first_ + " (" + Num(count_) + " malformed lines, " + Num(good) + " good: not read)");
    }

    const std::string& name_;
    const ReadOptions& options_;
    std::size_t count_ = 0;
    std::string first_;
};

// A line holding one whole number: a PTS/PTX count line.
bool IsCountLine(const std::string_view* fields, std::size_t k, std::uint64_t& count) {
    return k == 1 && ParseNumber(fields[0], count);
}

// Where a read in blocks hands its rows on: the rows [first, end) of the file in blocks
// of `blockRows`, each given to `visit` with its first row's number.
struct BlockOut {
    const BlockVisitor& visit;
    std::uint64_t first, end;
    std::size_t blockRows;
    std::function<void(std::size_t)> passed;  // after each block, with the bytes read so far
    const TextSchema* schema = nullptr;       // its marks let the read start near `first`
    bool done = false;             // row `end` was reached: the read stops

    // The last mark at or before row `first`, or none (start at the first line).
    const TextMark* StartMark() const {
        if (!schema || first == 0) return nullptr;
        const auto& marks = schema->marks;
        auto after = std::upper_bound(marks.begin(), marks.end(), first, [](std::uint64_t r, const TextMark& m) { return r < m.rows; });
        return after == marks.begin() ? nullptr : &*(after - 1);
    }

    // After each row the sink took.
    Result<void> AfterRow(RowSink& sink, PointCloud& block, std::size_t offset) {
        const std::uint64_t rows = sink.Rows();
        if (rows <= first) {  // before the range: parsed (rows are counted in order), not kept
            if (rows == first) sink.StartBlock();
            return {};
        }
        if ((rows - first) % blockRows == 0 || rows == end) LUCENT_TRY(Hand(sink, block, offset));
        done = rows >= end;
        return {};
    }
    // After the last line.
    Result<void> Finish(RowSink& sink, PointCloud& block, std::size_t offset) {
        if (sink.Rows() > first && block.Size() > 0) LUCENT_TRY(Hand(sink, block, offset));
        return {};
    }

private:
    Result<void> Hand(RowSink& sink, PointCloud& block, std::size_t offset) {
        LUCENT_TRY(visit(block, sink.Rows() - block.Size()));
        sink.StartBlock();
        if (passed) passed(offset);
        return {};
    }
};

void ReportRows(const ReadOptions& options, const std::string& name, const TextScanner& text, std::size_t rows) {
    if ((rows & 0xFFFF) == 0) ReportProgress(options.progress, "reading " + name, double(text.Offset()) / double(std::max<std::size_t>(1, text.Size())));
}

}  // namespace

Result<TextColumns> TextColumns::Parse(std::string_view spec) {
    std::string_view fields[kMaxFields + 1];
    const std::size_t k = SplitFields(spec, fields, kMaxFields + 1);
    if (k > kMaxFields) return Fail("--columns: more than " + Num(kMaxFields) + " columns");
    return FromNames(std::span(fields, k));
}

TextColumns TextColumns::FromNames(std::span<const std::string_view> names) {
    TextColumns out;
    for (const std::string_view name : names) {
        const auto role = RoleOf(name);
        out.columns.push_back({role.value_or(Role::Attribute), role ? "" : AttributeName(name)});
    }
    return out;
}

TextColumns TextColumns::Guess(std::span<const std::string_view> fields) {
    auto isByte = [&](std::size_t i) {
        int v;
        return i < fields.size() && ParseNumber(fields[i], v) && v >= 0 && v <= 255;
    };
    const std::size_t k = fields.size();
    std::vector<Role> roles = {Role::X, Role::Y, Role::Z};
    if (k == 4 || k == 5) roles.push_back(Role::Intensity);
    else if (k == 6 && isByte(3) && isByte(4) && isByte(5)) roles.insert(roles.end(), {Role::Red, Role::Green, Role::Blue});
    else if (k == 6) roles.insert(roles.end(), {Role::NormalX, Role::NormalY, Role::NormalZ});
    else if (k == 7 || k == 8) roles.insert(roles.end(), {Role::Intensity, Role::Red, Role::Green, Role::Blue});
    else if (k >= 9) roles.insert(roles.end(), {Role::Red, Role::Green, Role::Blue, Role::NormalX, Role::NormalY, Role::NormalZ});
    TextColumns out;
    for (std::size_t i = 0; i < k; ++i)
        out.columns.push_back({i < roles.size() ? roles[i] : Role::Attribute, i < roles.size() ? "" : "field_" + Num(i + 1)});
    return out;
}

namespace {

// PTS, whole (out == nullptr: the cloud is the file's) or in blocks (the sink's mode says
// which; the cloud holds the current block).
Result<void> DecodePtsRows(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options,
                           PointCloud& cloud, RowSink& sink, BlockOut* out) {
    TextScanner text(bytes);
    MalformedLines bad(name, options);
    std::string_view line, fields[kMaxFields];
    std::uint64_t promised = 0;   // count line of the current block
    std::uint64_t blockStart = 0; // rows when the block began
    bool inBlock = false;
    if (const TextMark* mark = out ? out->StartMark() : nullptr) {
        text.Seek(mark->offset, mark->lineNumber);
        LUCENT_TRY(sink.Resume(*mark, out->schema->origin));
    }
    auto closeBlock = [&] {
        const std::uint64_t got = sink.Rows() - blockStart;
        if (inBlock && got != promised && !out)
            Warn(options, name + ": a count line says " + Num(promised) + " points, the block holds " + Num(got) + "; using " + Num(got));
    };
    while (!(out && out->done) && text.NextLine(line)) {
        if (IsComment(line)) continue;
        const std::size_t k = SplitFields(line, fields, kMaxFields);
        std::uint64_t count;
        if (IsCountLine(fields, k, count)) {
            closeBlock();
            promised = count, blockStart = sink.Rows(), inBlock = true;
            continue;
        }
        if (k != sink.FieldCount()) {
            if (k != 3 && k != 4 && k != 6 && k != 7) {
                LUCENT_TRY(bad.Skip(name + ":" + Num(text.LineNumber()) + ": expected 3, 4, 6 or 7 fields, got " + Num(k), sink.Rows()));
                continue;
            }
            // PTS is x y z [i [r g b]]; a 6-field line is x y z r g b.
            TextColumns layout;
            for (Role r : {Role::X, Role::Y, Role::Z}) layout.columns.push_back({r, ""});
            if (k == 4 || k == 7) layout.columns.push_back({Role::Intensity, ""});
            if (k >= 6) for (Role r : {Role::Red, Role::Green, Role::Blue}) layout.columns.push_back({r, ""});
            if (auto ok = sink.SetColumns(layout); !ok) return Fail(ok.error());
            if (!out && cloud.Empty()) sink.Reserve(std::min<std::size_t>(promised, (text.Size() - text.Offset()) / 6 + 1));
        }
        if (auto ok = sink.Add(fields, k, text.LineNumber()); !ok) {
            LUCENT_TRY(bad.Skip(ok.error(), sink.Rows()));
            continue;
        }
        sink.AfterRow(text.Offset(), text.LineNumber());
        if (out) LUCENT_TRY(out->AfterRow(sink, cloud, text.Offset()));
        ReportRows(options, name, text, sink.Rows());
    }
    if (out) return out->Finish(sink, cloud, text.Offset());
    closeBlock();
    LUCENT_TRY(bad.Finish(sink.Rows()));
    WarnColour(sink, name, options);
    return {};
}

}  // namespace

Result<PointCloud> DecodePts(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options) {
    PointCloud cloud;
    RowSink sink(cloud, name);
    LUCENT_TRY(DecodePtsRows(bytes, name, options, cloud, sink, nullptr));
    return cloud;
}

Result<PointCloud> DecodePtx(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options) {
    TextScanner text(bytes);
    PointCloud cloud;
    RowSink sink(cloud, name);
    MalformedLines bad(name, options);
    sink.DropZeroPoints(true);
    std::string_view line, fields[kMaxFields];
    auto nextData = [&]() -> std::size_t {  // fields of the next non-empty line, 0 at the end
        while (text.NextLine(line))
            if (!IsComment(line)) return SplitFields(line, fields, kMaxFields);
        return 0;
    };
    std::size_t scan = 0;
    while (true) {
        std::size_t k = nextData();
        if (k == 0) break;
        ++scan;
        std::uint64_t columns = 0, rows = 0;
        if (!IsCountLine(fields, k, columns) || nextData() != 1 || !ParseNumber(fields[0], rows))
            return Fail(name + ":" + Num(text.LineNumber()) + ": scan " + Num(scan) + " must start with its column and row counts");
        // Scanner position and axes (4 lines of 3), then the 4x4 transform (4 lines of 4).
        std::array<double, 16> m{};
        for (int l = 0; l < 8; ++l) {
            const std::size_t want = l < 4 ? 3 : 4;
            k = nextData();
            if (k != want)
                return Fail(name + ":" + Num(text.LineNumber()) + ": scan " + Num(scan) + " header line " + Num(std::size_t(l) + 3) +
                            " needs " + Num(want) + " numbers, got " + Num(k));
            for (std::size_t j = 0; j < want; ++j) {
                double v;
                if (!ParseNumber(fields[j], v) || !std::isfinite(v))
                    return Fail(name + ":" + Num(text.LineNumber()) + ": '" + std::string(fields[j].substr(0, 40)) + "' is not a number");
                if (l >= 4) m[std::size_t(l - 4) * 4 + j] = v;
            }
        }
        sink.SetTransform(m);
        const std::uint64_t promised = columns * rows;
        sink.Reserve(std::min<std::uint64_t>(promised, (text.Size() - text.Offset()) / 6 + 1));
        std::uint64_t got = 0;
        // Points until the next scan header (a one-number line) or the end.
        while (true) {
            const std::size_t offset = text.Offset(), lineNumber = text.LineNumber();
            k = nextData();
            if (k == 0) break;
            std::uint64_t count;
            if (IsCountLine(fields, k, count)) {  // the next scan: step back to its first line
                text.Seek(offset, lineNumber);
                break;
            }
            if (k != sink.FieldCount()) {
                if (k != 4 && k != 7) {
                    LUCENT_TRY(bad.Skip(name + ":" + Num(text.LineNumber()) + ": expected 4 or 7 fields, got " + Num(k), got));
                    continue;
                }
                TextColumns layout;
                for (Role r : {Role::X, Role::Y, Role::Z, Role::Intensity}) layout.columns.push_back({r, ""});
                if (k == 7) for (Role r : {Role::Red, Role::Green, Role::Blue}) layout.columns.push_back({r, ""});
                if (auto ok = sink.SetColumns(layout); !ok) return Fail(ok.error());
            }
            if (auto ok = sink.Add(fields, k, text.LineNumber()); !ok) {
                LUCENT_TRY(bad.Skip(ok.error(), got));
                continue;
            }
            ++got;
            ReportRows(options, name, text, cloud.Size());
        }
        if (got != promised)
            Warn(options, name + ": scan " + Num(scan) + " promises " + Num(columns) + " x " + Num(rows) + " = " + Num(promised) +
                              " points, holds " + Num(got) + "; using " + Num(got));
    }
    LUCENT_TRY(bad.Finish(cloud.Size() + sink.ZeroPointsDropped()));
    if (sink.ZeroPointsDropped() > 0) Warn(options, name + ": " + Num(sink.ZeroPointsDropped()) + " points without a return (0 0 0) dropped");
    WarnColour(sink, name, options);
    return cloud;
}

namespace {

// XYZ/TXT/CSV, whole or in blocks, as DecodePtsRows.
Result<void> DecodeXyzRows(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options,
                           const TextColumns* columns, PointCloud& cloud, RowSink& sink, BlockOut* out) {
    TextScanner text(bytes);
    MalformedLines bad(name, options);
    std::string_view line, fields[kMaxFields + 1];
    bool configured = false, firstLine = true;
    if (const TextMark* mark = out ? out->StartMark() : nullptr) {
        text.Seek(mark->offset, mark->lineNumber);
        LUCENT_TRY(sink.Resume(*mark, out->schema->origin));
        configured = true, firstLine = false;
    }
    while (!(out && out->done) && text.NextLine(line)) {
        // CloudCompare names the columns in a comment: "//X,Y,Z,R,G,B".
        if (!configured && !columns && Trim(line).substr(0, 2) == "//") {
            auto named = TextColumns::Parse(Trim(line).substr(2));
            PointCloud probe;
            RowSink check(probe, name);
            if (named && check.SetColumns(*named)) {
                if (auto ok = sink.SetColumns(*named); !ok) return Fail(ok.error());
                configured = true;
            }
            continue;
        }
        if (IsComment(line)) continue;
        const std::size_t k = SplitFields(line, fields, kMaxFields + 1);
        if (k > kMaxFields) {
            LUCENT_TRY(bad.Skip(name + ":" + Num(text.LineNumber()) + ": more than " + Num(kMaxFields) + " fields", sink.Rows()));
            continue;
        }
        double v;
        // The caller's columns replace a header line of names: skip it.
        const bool header = firstLine && !ParseNumber(fields[0], v);
        firstLine = false;
        if (columns && header) continue;
        if (!configured) {
            TextColumns layout;
            if (columns) {
                layout = *columns;
            } else if (header) {
                // A header line of names: "X,Y,Z,Red,Green,Blue" or "X","Y","Z","M3C2 distance".
                const TextColumns named = TextColumns::FromNames(std::span(fields, k));
                if (auto ok = sink.SetColumns(named); !ok)
                    return Fail(name + ":" + Num(text.LineNumber()) + ": header line does not name x, y and z");
                configured = true;
                continue;
            } else {
                layout = TextColumns::Guess(std::span(fields, k));
            }
            if (auto ok = sink.SetColumns(layout); !ok) return Fail(ok.error());
            configured = true;
            // Lines look alike: estimate the count from the first one, but never beyond
            // what the bytes could hold.
            sink.Reserve((text.Size() - text.Offset()) / std::max<std::size_t>(line.size(), 6) + 1);
        }
        if (auto ok = sink.Add(fields, k, text.LineNumber()); !ok) {
            LUCENT_TRY(bad.Skip(ok.error(), sink.Rows()));
            continue;
        }
        sink.AfterRow(text.Offset(), text.LineNumber());
        if (out) LUCENT_TRY(out->AfterRow(sink, cloud, text.Offset()));
        ReportRows(options, name, text, sink.Rows());
    }
    if (out) return out->Finish(sink, cloud, text.Offset());
    LUCENT_TRY(bad.Finish(sink.Rows()));
    WarnColour(sink, name, options);
    return {};
}

}  // namespace

Result<PointCloud> DecodeXyz(std::span<const std::uint8_t> bytes, const std::string& name, const ReadOptions& options,
                             const TextColumns* columns) {
    PointCloud cloud;
    RowSink sink(cloud, name);
    LUCENT_TRY(DecodeXyzRows(bytes, name, options, columns, cloud, sink, nullptr));
    return cloud;
}

namespace {
template <class Decode>
Result<PointCloud> ReadMapped(const std::filesystem::path& path, Decode decode) {
    auto file = MappedFile::Open(path);
    if (!file) return Fail(file.error());
    return decode(AsUnsigned(file->Bytes()), path.string());
}
}  // namespace

Result<PointCloud> ReadPts(const std::filesystem::path& path, const ReadOptions& options) {
    return ReadMapped(path, [&](auto bytes, const std::string& name) { return DecodePts(bytes, name, options); });
}
Result<PointCloud> ReadPtx(const std::filesystem::path& path, const ReadOptions& options) {
    return ReadMapped(path, [&](auto bytes, const std::string& name) { return DecodePtx(bytes, name, options); });
}
Result<PointCloud> ReadXyz(const std::filesystem::path& path, const ReadOptions& options) {
    return ReadMapped(path, [&](auto bytes, const std::string& name) { return DecodeXyz(bytes, name, options); });
}
Result<PointCloud> ReadXyzColumns(const std::filesystem::path& path, const ReadOptions& options, const TextColumns& columns) {
    return ReadMapped(path, [&](auto bytes, const std::string& name) { return DecodeXyz(bytes, name, options, &columns); });
}

namespace {

enum class TextFormat { Pts, Xyz };

struct SchemaKey {
    std::string path;
    std::uintmax_t size;
    std::filesystem::file_time_type modified;
    bool operator==(const SchemaKey&) const = default;
};

// The first pass of a read in blocks: every row parsed and checked as the whole read
// does (so it fails, or warns, as that would), none kept. Remembered per file (path,
// size, time) for the process: an out-of-core job reads its input several times.
Result<TextSchema> SchemaOf(const std::filesystem::path& path, std::span<const std::uint8_t> bytes, TextFormat format,
                            const ReadOptions& options) {
    static std::mutex mutex;
    static std::vector<std::pair<SchemaKey, TextSchema>> known;
    std::error_code error;
    SchemaKey key{std::filesystem::absolute(path, error).string(), std::filesystem::file_size(path, error),
                  std::filesystem::last_write_time(path, error)};
    {
        std::lock_guard lock(mutex);
        for (const auto& [k, schema] : known)
            if (!error && k == key) return schema;
    }
    PointCloud none;
    const std::string name = path.string();
    RowSink sink(none, name);
    sink.Discover();
    ReadOptions first = options;
    first.progress = [&](std::string_view, double f) { ReportProgress(options.progress, "checking " + path.filename().string(), f); };
    LUCENT_TRY(format == TextFormat::Pts ? DecodePtsRows(bytes, name, first, none, sink, nullptr)
                                         : DecodeXyzRows(bytes, name, first, nullptr, none, sink, nullptr));
    const TextSchema schema = sink.Schema();
    std::lock_guard lock(mutex);
    if (!error) known.emplace_back(key, schema);
    return schema;
}

TextFormat FormatOf(const std::filesystem::path& path) { return LowerExtension(path) == ".pts" ? TextFormat::Pts : TextFormat::Xyz; }

}  // namespace

Result<std::uint64_t> TextRowCount(const std::filesystem::path& path, const ReadOptions& options) {
    auto file = MappedFile::Open(path);
    if (!file) return Fail(file.error());
    auto schema = SchemaOf(path, AsUnsigned(file->Bytes()), FormatOf(path), options);
    if (!schema) return Fail(schema.error());
    return schema->rows;
}

Result<void> StreamText(const std::filesystem::path& path, const ReadOptions& options, const BlockVisitor& visit) {
    const TextFormat format = FormatOf(path);
    auto file = MappedFile::Open(path);
    if (!file) return Fail(file.error());
    const auto bytes = AsUnsigned(file->Bytes());
    auto schema = SchemaOf(path, bytes, format, options);
    if (!schema) return Fail(schema.error());
    PointCloud block;
    const std::string name = path.string();
    RowSink sink(block, name);
    sink.Stream(*schema);
    // About 8 MiB of columns a block, as the binary readers give.
    constexpr std::size_t kBlockRows = std::size_t(1) << 18;
    BlockOut out{visit, options.firstRecord, options.endRecord, kBlockRows, {}, &*schema};
    std::size_t released = 0;  // the mapped bytes read are dropped (MADV_DONTNEED), as by the binary readers
    out.passed = [&](std::size_t offset) {
        file->Release(released, offset - released);
        released = offset;
    };
    ReadOptions quiet = options;
    quiet.warn = {};  // the first pass said it
    return format == TextFormat::Pts ? DecodePtsRows(bytes, name, quiet, block, sink, &out)
                                     : DecodeXyzRows(bytes, name, quiet, nullptr, block, sink, &out);
}

}  // namespace lucent::io
