#include "lucent/io/PngFile.h"

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstring>

#include <png.h>

#include "lucent/io/AtomicFile.h"
#include "lucent/io/MappedFile.h"

namespace lucent::io {
namespace {

// libpng reports errors by longjmp to the setjmp in Encode/Decode. Those functions
// hold only trivially destructible locals, so the jump skips no destructor.
struct PngContext {
    std::string error;            // libpng's message, or ours from the I/O callbacks
    AtomicFile* out = nullptr;    // writing
    const std::byte* in = nullptr;  // reading: the mapped file
    std::size_t inSize = 0, inPos = 0;
};

void OnError(png_structp png, png_const_charp message) {
    auto* ctx = static_cast<PngContext*>(png_get_error_ptr(png));
    if (ctx->error.empty()) ctx->error = message;
    png_longjmp(png, 1);
}

void OnWarning(png_structp, png_const_charp) {}  // the library never prints

void OnWrite(png_structp png, png_bytep data, png_size_t length) {
    auto* ctx = static_cast<PngContext*>(png_get_io_ptr(png));
    bool ok = true;
    {  // the Result must be destroyed before png_error jumps
        auto written = ctx->out->Write(std::as_bytes(std::span(data, length)));
        if (!written) ctx->error = written.error(), ok = false;
    }
    if (!ok) png_error(png, "write failed");
}

void OnFlush(png_structp) {}

void OnRead(png_structp png, png_bytep data, png_size_t length) {
    auto* ctx = static_cast<PngContext*>(png_get_io_ptr(png));
    if (ctx->inSize - ctx->inPos < length) png_error(png, "file ends inside the image data");
    std::memcpy(data, ctx->in + ctx->inPos, length);
    ctx->inPos += length;
}

bool EncodeHeader(png_structp png, png_infop info, int width, int height, png_textp texts, int textCount, double dpi) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (textCount > 0) png_set_text(png, info, texts, textCount);
    if (dpi > 0) {
        const auto perMetre = png_uint_32(std::lround(dpi / 0.0254));
        png_set_pHYs(png, info, perMetre, perMetre, PNG_RESOLUTION_METER);
    }
    png_write_info(png, info);
    return true;
}

bool EncodeRows(png_structp png, const std::uint8_t* rgb, std::size_t rows, std::size_t rowBytes) {
    if (setjmp(png_jmpbuf(png))) return false;
    for (std::size_t y = 0; y < rows; ++y) png_write_row(png, rgb + y * rowBytes);
    return true;
}

bool EncodeEnd(png_structp png, png_infop info) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_write_end(png, info);
    return true;
}

// Reads the header, sets up conversion to 8-bit RGB; returns false on error.
bool DecodeHeader(png_structp png, png_infop info, png_uint_32* width, png_uint_32* height) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_read_info(png, info);
    *width = png_get_image_width(png, info);
    *height = png_get_image_height(png, info);
    png_set_expand(png);  // palette and low-bit grey to 8 bits, tRNS to alpha
    png_set_strip_16(png);
    png_set_strip_alpha(png);
    png_set_gray_to_rgb(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    return png_get_rowbytes(png, info) == std::size_t(*width) * 3;
}

bool DecodePixels(png_structp png, png_infop info, png_bytepp rows) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_read_image(png, rows);
    png_read_end(png, info);
    return true;
}

}  // namespace

struct PngRowWriter::State {
    std::string file;
    AtomicFile out;
    PngContext ctx;
    png_structp png = nullptr;
    png_infop info = nullptr;
    std::size_t rowBytes = 0, rowsLeft = 0;

    explicit State(AtomicFile file_) : out(std::move(file_)) {}
    ~State() {
        if (png) png_destroy_write_struct(&png, &info);
    }
    // libpng's message as our one line (an I/O error already names the file).
    std::string Error() const {
        if (ctx.error.starts_with(file)) return ctx.error;
        return file + ": cannot write png (" + ctx.error + ")";
    }
};

PngRowWriter::PngRowWriter(std::unique_ptr<State> state) : state_(std::move(state)) {}
PngRowWriter::PngRowWriter(PngRowWriter&&) noexcept = default;
PngRowWriter& PngRowWriter::operator=(PngRowWriter&&) noexcept = default;
PngRowWriter::~PngRowWriter() = default;

Result<PngRowWriter> PngRowWriter::Create(const std::filesystem::path& path, int width, int height, const PngText& text,
                                          double dpi) {
    const std::string file = path.string();
    if (width <= 0 || height <= 0)
        return Fail(file + ": cannot write an empty image (" + std::to_string(width) + "x" + std::to_string(height) + ")");
    std::vector<png_text> texts;
    for (const auto& [key, value] : text) {
        const bool printable = std::all_of(key.begin(), key.end(), [](char c) { return c >= 32 && c < 127; });
        if (key.empty() || key.size() > 79 || !printable || key.front() == ' ' || key.back() == ' ')
            return Fail(file + ": png text key '" + key + "' must be 1-79 printable characters");
        png_text t{};
        t.compression = PNG_TEXT_COMPRESSION_NONE;
        t.key = const_cast<char*>(key.c_str());
        t.text = const_cast<char*>(value.c_str());
        t.text_length = value.size();
        texts.push_back(t);
    }

    auto out = AtomicFile::Create(path);
    if (!out) return Fail(out.error());
    auto state = std::make_unique<State>(std::move(*out));
    state->file = file;
    state->ctx.out = &state->out;
    state->png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state->ctx, OnError, OnWarning);
    if (!state->png) return Fail(file + ": cannot start libpng");
    state->info = png_create_info_struct(state->png);
    if (!state->info) return Fail(file + ": cannot start libpng");
    png_set_write_fn(state->png, &state->ctx, OnWrite, OnFlush);
    if (!EncodeHeader(state->png, state->info, width, height, texts.data(), int(texts.size()), dpi))
        return Fail(state->Error());
    state->rowBytes = std::size_t(width) * 3;
    state->rowsLeft = std::size_t(height);
    return PngRowWriter(std::move(state));
}

Result<void> PngRowWriter::WriteRows(std::span<const std::uint8_t> rgb) {
    State& s = *state_;
    const std::size_t rows = rgb.size() / s.rowBytes;
    if (rgb.size() % s.rowBytes != 0 || rows > s.rowsLeft)
        return Fail(s.file + ": png rows do not match the image (" + std::to_string(rgb.size()) + " bytes, " +
                    std::to_string(s.rowsLeft) + " rows of " + std::to_string(s.rowBytes) + " left)");
    if (!EncodeRows(s.png, rgb.data(), rows, s.rowBytes)) return Fail(s.Error());
    s.rowsLeft -= rows;
    return {};
}

Result<void> PngRowWriter::Commit() {
    State& s = *state_;
    if (s.rowsLeft > 0) return Fail(s.file + ": png ends " + std::to_string(s.rowsLeft) + " rows short");
    if (!EncodeEnd(s.png, s.info)) return Fail(s.Error());
    return s.out.Commit();
}

Result<void> WritePng(const ImageRGB& image, const std::filesystem::path& path, const PngText& text, double dpi) {
    LUCENT_TRY(CheckImageShape(image, path.string()));
    auto writer = PngRowWriter::Create(path, image.width, image.height, text, dpi);
    if (!writer) return Fail(writer.error());
    std::vector<std::uint8_t> row(std::size_t(image.width) * 3);
    for (int y = 0; y < image.height; ++y) {
        const float* src = image.rgb.data() + std::size_t(y) * row.size();
        for (std::size_t i = 0; i < row.size(); ++i) row[i] = DisplayByte(src[i]);
        LUCENT_TRY(writer->WriteRows(row));
    }
    return writer->Commit();
}

Result<PngImage> ReadPng(const std::filesystem::path& path) {
    auto mapped = MappedFile::Open(path);
    if (!mapped) return Fail(mapped.error());
    return DecodePng(mapped->Bytes(), path.string());
}

Result<PngImage> DecodePng(std::span<const std::byte> encoded, const std::string& file) {
    if (encoded.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(encoded.data()), 0, 8) != 0)
        return Fail(file + ": not a png file (bad signature)");

    PngContext ctx;
    ctx.in = encoded.data();
    ctx.inSize = encoded.size();
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &ctx, OnError, OnWarning);
    if (!png) return Fail(file + ": cannot start libpng");
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        return Fail(file + ": cannot start libpng");
    }
    png_set_read_fn(png, &ctx, OnRead);

    png_uint_32 width = 0, height = 0;
    if (!DecodeHeader(png, info, &width, &height)) {
        png_destroy_read_struct(&png, &info, nullptr);
        return Fail(file + ": bad png (" + (ctx.error.empty() ? "unsupported layout" : ctx.error) + ")");
    }
    // zlib expands at most ~1032:1, which bounds what an honest header can claim.
    const double pixels = double(width) * double(height);
    if (pixels * 3 > 1100.0 * double(encoded.size()) + 65536.0 || width > 1u << 30 || height > 1u << 30) {
        png_destroy_read_struct(&png, &info, nullptr);
        return Fail(file + ": png header claims " + std::to_string(width) + "x" + std::to_string(height) +
                    " pixels, more than the file can hold");
    }
    PngImage result;
    std::vector<png_byte> bytes(std::size_t(width) * std::size_t(height) * 3);
    std::vector<png_bytep> rows(height);
    for (png_uint_32 y = 0; y < height; ++y) rows[y] = bytes.data() + std::size_t(y) * std::size_t(width) * 3;
    if (!DecodePixels(png, info, rows.data())) {
        png_destroy_read_struct(&png, &info, nullptr);
        return Fail(file + ": bad png (" + ctx.error + ")");
    }
    png_textp texts = nullptr;
    const int textCount = png_get_text(png, info, &texts, nullptr);
    for (int i = 0; i < textCount; ++i)
        result.text.emplace_back(texts[i].key, std::string(texts[i].text, texts[i].text_length));
    png_uint_32 resX = 0, resY = 0;
    int unit = 0;
    if (png_get_pHYs(png, info, &resX, &resY, &unit) && unit == PNG_RESOLUTION_METER && resX > 0)
        result.dpi = double(resX) * 0.0254;
    png_destroy_read_struct(&png, &info, nullptr);

    result.image = ImageRGB(int(width), int(height));
    for (std::size_t i = 0; i < bytes.size(); ++i) result.image.rgb[i] = float(bytes[i]) / 255.f;
    return result;
}

}  // namespace lucent::io
