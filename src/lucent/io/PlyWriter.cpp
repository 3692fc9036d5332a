#include "lucent/io/PlyWriter.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include "lucent/io/AtomicFile.h"
#include "lucent/io/PlyFormat.h"
#include "lucent/io/PositionalIo.h"

namespace lucent::io {
namespace {

// Writes v little endian at p.
template <class T>
inline void StoreLittle(std::byte* p, T v) {
    if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
        std::byte tmp[sizeof(T)];
        std::memcpy(tmp, &v, sizeof v);
        for (std::size_t i = 0; i < sizeof(T); ++i) p[i] = tmp[sizeof(T) - 1 - i];
    } else {
        std::memcpy(p, &v, sizeof v);
    }
}

// Appends v as shortest round-trip text (integers as integers).
template <class T>
inline void AppendText(std::string& out, T v) {
    char buffer[32];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
    out.append(buffer, end);
}

// Attributes must read back as attributes: no clash with a written column's name, and
// no set of attribute names that the reader would take as colour or normals (a lone
// "r" is fine, "r", "g" and "b" together are not).
Result<void> CheckAttributeNames(const PointCloud& cloud, const std::string& file) {
    std::vector<std::string_view> written = {"x", "y", "z"};
    if (cloud.HasColour()) written.insert(written.end(), {"red", "green", "blue"});
    if (cloud.HasNormals()) written.insert(written.end(), {"nx", "ny", "nz"});
    for (const Attribute& a : cloud.attributes) {
        if (a.name.empty()) return Fail(file + ": cannot write an attribute without a name");
        for (char c : a.name)
            if (c <= ' ' || c >= 127)
                return Fail(file + ": attribute name '" + a.name + "' is not a ply property name (space or control character)");
        if (ply::IsOneOf(a.name, written))
            return Fail(file + ": attribute '" + a.name + "' has the name of a position, colour or normal column");
    }
    auto completes = [&](const auto& channels) {
        for (const auto& aliases : channels) {
            const bool found = std::any_of(cloud.attributes.begin(), cloud.attributes.end(),
                                           [&](const Attribute& a) { return ply::IsOneOf(a.name, aliases); });
            if (!found) return false;
        }
        return true;
    };
    if (!cloud.HasColour() && completes(ply::kColour))
        return Fail(file + ": attributes would be read back as colour (one per channel of red/green/blue or an alias)");
    if (!cloud.HasNormals() && completes(ply::kNormal))
        return Fail(file + ": attributes would be read back as normals (one per axis of nx/ny/nz or an alias)");
    return {};
}

std::string MakeHeader(const PointCloud& cloud, bool binary, bool positionsDouble, std::uint64_t count) {
    std::string h = "ply\nformat ";
    h += binary ? "binary_little_endian" : "ascii";
    h += " 1.0\ncomment written by lucent\nelement vertex " + std::to_string(count) + "\n";
    const char* positionType = positionsDouble ? "double" : "float";
    for (const char* axis : {"x", "y", "z"}) h += std::string("property ") + positionType + " " + axis + "\n";
    if (cloud.HasColour()) h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (cloud.HasNormals()) h += "property float nx\nproperty float ny\nproperty float nz\n";
    for (const Attribute& a : cloud.attributes)
        h += "property " + std::string(ply::TypeName(a.Type())) + " " + a.name + "\n";
    h += "end_header\n";
    return h;
}

constexpr std::size_t kBlockPoints = std::size_t(1) << 14;

// Fills a block of binary records column by column: points [first, first + n).
void FillBinaryBlock(const PointCloud& cloud, bool positionsDouble, std::size_t stride, std::size_t first,
                     std::size_t n, std::byte* out) {
    std::size_t offset = 0;
    const std::vector<float>* axes[3] = {&cloud.x, &cloud.y, &cloud.z};
    for (int a = 0; a < 3; ++a) {
        const float* src = axes[a]->data() + first;
        if (positionsDouble) {
            const double origin = cloud.origin[a];
            for (std::size_t i = 0; i < n; ++i) StoreLittle(out + i * stride + offset, origin + double(src[i]));
            offset += 8;
        } else {
            for (std::size_t i = 0; i < n; ++i) StoreLittle(out + i * stride + offset, src[i]);
            offset += 4;
        }
    }
    if (cloud.HasColour()) {
        const std::uint32_t* src = cloud.rgba.data() + first;
        for (std::size_t i = 0; i < n; ++i) {
            std::byte* p = out + i * stride + offset;
            p[0] = std::byte(Red(src[i])), p[1] = std::byte(Green(src[i])), p[2] = std::byte(Blue(src[i]));
        }
        offset += 3;
    }
    if (cloud.HasNormals()) {
        for (const std::vector<float>* column : {&cloud.nx, &cloud.ny, &cloud.nz}) {
            const float* src = column->data() + first;
            for (std::size_t i = 0; i < n; ++i) StoreLittle(out + i * stride + offset, src[i]);
            offset += 4;
        }
    }
    for (const Attribute& a : cloud.attributes) {
        std::visit(
            [&](const auto& values) {
                const auto* src = values.data() + first;
                for (std::size_t i = 0; i < n; ++i) StoreLittle(out + i * stride + offset, src[i]);
                offset += sizeof(src[0]);
            },
            a.values);
    }
}

void AppendAsciiRecord(const PointCloud& cloud, bool positionsDouble, std::size_t i, std::string& out) {
    const float local[3] = {cloud.x[i], cloud.y[i], cloud.z[i]};
    for (int a = 0; a < 3; ++a) {
        if (a > 0) out += ' ';
        if (positionsDouble) AppendText(out, cloud.origin[a] + double(local[a]));
        else AppendText(out, local[a]);
    }
    if (cloud.HasColour()) {
        const std::uint32_t c = cloud.rgba[i];
        for (unsigned channel : {unsigned(Red(c)), unsigned(Green(c)), unsigned(Blue(c))}) {
            out += ' ';
            AppendText(out, channel);
        }
    }
    if (cloud.HasNormals()) {
        for (float v : {cloud.nx[i], cloud.ny[i], cloud.nz[i]}) {
            out += ' ';
            AppendText(out, v);
        }
    }
    for (const Attribute& a : cloud.attributes) {
        out += ' ';
        std::visit(
            [&](const auto& values) {
                using T = std::decay_t<decltype(values[0])>;
                // int8/uint8 would print as characters; widen them.
                if constexpr (sizeof(T) == 1) AppendText(out, int(values[i]));
                else AppendText(out, values[i]);
            },
            a.values);
    }
    out += '\n';
}

std::size_t BinaryStride(const PointCloud& cloud, bool positionsDouble) {
    std::size_t stride = (positionsDouble ? 8 : 4) * 3 + (cloud.HasColour() ? 3 : 0) + (cloud.HasNormals() ? 12 : 0);
    for (const Attribute& a : cloud.attributes) stride += SizeOf(a.Type());
    return stride;
}

}  // namespace

Result<void> WritePly(const PointCloud& cloud, const std::filesystem::path& path, const WriteOptions& options) {
    const std::string file = path.string();
    if (auto valid = cloud.Validate(); !valid) return Fail(file + ": cannot write: " + valid.error());
    LUCENT_TRY(CheckAttributeNames(cloud, file));
    // Double positions carry the origin; a cloud at the zero origin loses nothing as float.
    const bool positionsDouble = !cloud.origin.isZero();

    auto out = AtomicFile::Create(path);
    if (!out) return Fail(out.error());
    LUCENT_TRY(out->Write(MakeHeader(cloud, options.binary, positionsDouble, cloud.Size())));

    const std::string stage = "writing " + path.filename().string();
    const std::size_t n = cloud.Size();
    ReportProgress(options.progress, stage, 0.0);
    if (options.binary) {
        const std::size_t stride = BinaryStride(cloud, positionsDouble);
        std::vector<std::byte> block(kBlockPoints * stride);
        for (std::size_t first = 0; first < n; first += kBlockPoints) {
            const std::size_t count = std::min(kBlockPoints, n - first);
            FillBinaryBlock(cloud, positionsDouble, stride, first, count, block.data());
            LUCENT_TRY(out->Write(std::span(block.data(), count * stride)));
            ReportProgress(options.progress, stage, double(first + count) / double(n));
        }
    } else {
        std::string text;
        for (std::size_t first = 0; first < n; first += kBlockPoints) {
            const std::size_t count = std::min(kBlockPoints, n - first);
            text.clear();
            for (std::size_t i = first; i < first + count; ++i) AppendAsciiRecord(cloud, positionsDouble, i, text);
            LUCENT_TRY(out->Write(text));
            ReportProgress(options.progress, stage, double(first + count) / double(n));
        }
    }
    LUCENT_TRY(out->Commit());
    ReportProgress(options.progress, stage, 1.0);
    return {};
}

PlyBinaryLayout::PlyBinaryLayout(const PointCloud& layout)
    : positionsDouble(!layout.origin.isZero()), colour(layout.HasColour()), normals(layout.HasNormals()),
      origin(layout.origin) {
    for (const Attribute& a : layout.attributes) attributes.emplace_back(a.name, a.Type());
    stride = BinaryStride(layout, positionsDouble);
}

bool PlyBinaryLayout::Fits(const PointCloud& block) const {
    bool same = block.HasColour() == colour && block.HasNormals() == normals && block.origin == origin &&
                block.attributes.size() == attributes.size();
    for (std::size_t a = 0; same && a < attributes.size(); ++a)
        same = block.attributes[a].name == attributes[a].first && block.attributes[a].Type() == attributes[a].second;
    return same;
}

namespace {

// The checks every written block passes: the file's columns, within its count, valid.
Result<void> CheckBlock(const PlyBinaryLayout& layout, const PointCloud& block, std::uint64_t first, std::uint64_t count,
                        const std::string& name) {
    if (!layout.Fits(block)) return Fail(name + ": a block's columns differ from the file's");
    if (first > count || block.Size() > count - first) return Fail(name + ": more points than the header promises");
    if (auto valid = block.Validate(); !valid) return Fail(name + ": cannot write: " + valid.error());
    return {};
}

// The block's binary records kBlockPoints at a time in `buffer`, each piece handed to
// put(first point of the piece, its bytes).
template <class Put>
Result<void> EncodeInPieces(const PointCloud& block, const PlyBinaryLayout& layout, std::vector<std::byte>& buffer, Put&& put) {
    buffer.resize(kBlockPoints * layout.stride);
    for (std::size_t first = 0; first < block.Size(); first += kBlockPoints) {
        const std::size_t n = std::min(kBlockPoints, block.Size() - first);
        FillBinaryBlock(block, layout.positionsDouble, layout.stride, first, n, buffer.data());
        LUCENT_TRY(put(first, std::span<const std::byte>(buffer.data(), n * layout.stride)));
    }
    return {};
}

}  // namespace

PlyStreamWriter::PlyStreamWriter(AtomicFile file, const PointCloud& layout, std::uint64_t count, std::string name)
    : file_(std::move(file)), layout_(layout), count_(count), name_(std::move(name)) {}

Result<PlyStreamWriter> PlyStreamWriter::Create(const PointCloud& layout, std::uint64_t count,
                                                const std::filesystem::path& path) {
    LUCENT_TRY(CheckAttributeNames(layout, path.string()));
    auto file = AtomicFile::Create(path);
    if (!file) return Fail(file.error());
    PlyStreamWriter writer(std::move(*file), layout, count, path.string());
    LUCENT_TRY(writer.file_.Write(MakeHeader(layout, true, writer.layout_.positionsDouble, count)));
    return writer;
}

Result<void> PlyStreamWriter::Append(const PointCloud& block) {
    LUCENT_TRY(CheckBlock(layout_, block, written_, count_, name_));
    LUCENT_TRY(EncodeInPieces(block, layout_, buffer_, [&](std::size_t, std::span<const std::byte> bytes) {
        return file_.Write(bytes);
    }));
    written_ += block.Size();
    return {};
}

Result<void> PlyStreamWriter::Commit() {
    if (written_ != count_)
        return Fail(name_ + ": " + std::to_string(written_) + " points written, the header promises " + std::to_string(count_));
    return file_.Commit();
}

Result<std::filesystem::path> PlyStreamWriter::OpenForParts() {
    LUCENT_TRY(file_.Flush());
    return file_.TemporaryPath();
}

Result<void> PlyStreamWriter::CommitParts(std::uint64_t written) {
    written_ = written;
    return Commit();
}

PlyPartWriter::PlyPartWriter(int fd, const PointCloud& layout, std::uint64_t count, std::string name)
    : fd_(fd), layout_(layout), headerBytes_(MakeHeader(layout, true, layout_.positionsDouble, count).size()),
      count_(count), name_(std::move(name)) {}

Result<PlyPartWriter> PlyPartWriter::Open(const std::filesystem::path& temporary, const PointCloud& layout,
                                          std::uint64_t count, std::string name) {
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CLOEXEC);  // the owner's file: never created here
    if (fd < 0) return Fail(name + ": cannot open its temporary file " + temporary.string() + " (" + std::strerror(errno) + ")");
    return PlyPartWriter(fd, layout, count, std::move(name));
}

PlyPartWriter::PlyPartWriter(PlyPartWriter&& other) noexcept
    : fd_(other.fd_), layout_(other.layout_), headerBytes_(other.headerBytes_), count_(other.count_),
      written_(other.written_), name_(std::move(other.name_)), buffer_(std::move(other.buffer_)) {
    other.fd_ = -1;
}

PlyPartWriter::~PlyPartWriter() {
    if (fd_ >= 0) ::close(fd_);
}

Result<void> PlyPartWriter::WriteAt(std::uint64_t firstPoint, const PointCloud& block) {
    LUCENT_TRY(CheckBlock(layout_, block, firstPoint, count_, name_));
    LUCENT_TRY(EncodeInPieces(block, layout_, buffer_, [&](std::size_t first, std::span<const std::byte> bytes) -> Result<void> {
        const PositionalIo io = WriteFullyAt(fd_, bytes.data(), bytes.size(), headerBytes_ + (firstPoint + first) * layout_.stride);
        if (io.Complete(bytes.size())) return {};
        return Fail(name_ + ": cannot write (" + std::strerror(io.error ? io.error : EIO) + ")");
    }));
    written_ += block.Size();
    return {};
}

}  // namespace lucent::io
