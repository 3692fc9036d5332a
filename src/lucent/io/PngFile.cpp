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

bool Encode(png_structp png, png_infop info, const ImageRGB& image, png_textp texts, int textCount, double dpi,
            png_bytep row) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (textCount > 0) png_set_text(png, info, texts, textCount);
    if (dpi > 0) {
        const auto perMetre = png_uint_32(std::lround(dpi / 0.0254));
        png_set_pHYs(png, info, perMetre, perMetre, PNG_RESOLUTION_METER);
    }
    png_write_info(png, info);
    const std::size_t rowValues = std::size_t(image.width) * 3;
    for (int y = 0; y < image.height; ++y) {
        const float* src = image.rgb.data() + std::size_t(y) * rowValues;
        for (std::size_t i = 0; i < rowValues; ++i) row[i] = DisplayByte(src[i]);
        png_write_row(png, row);
    }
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

Result<void> WritePng(const ImageRGB& image, const std::filesystem::path& path, const PngText& text, double dpi) {
    const std::string file = path.string();
    LUCENT_TRY(CheckImageShape(image, file));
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
    PngContext ctx;
    ctx.out = &*out;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &ctx, OnError, OnWarning);
    if (!png) return Fail(file + ": cannot start libpng");
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        return Fail(file + ": cannot start libpng");
    }
    png_set_write_fn(png, &ctx, OnWrite, OnFlush);
    std::vector<png_byte> row(std::size_t(image.width) * 3);
    const bool ok = Encode(png, info, image, texts.data(), int(texts.size()), dpi, row.data());
    png_destroy_write_struct(&png, &info);
    if (!ok) {
        // An I/O error already names the file.
        if (ctx.error.starts_with(file)) return Fail(ctx.error);
        return Fail(file + ": cannot write png (" + ctx.error + ")");
    }
    return out->Commit();
}

Result<PngImage> ReadPng(const std::filesystem::path& path) {
    const std::string file = path.string();
    auto mapped = MappedFile::Open(path);
    if (!mapped) return Fail(mapped.error());
    if (mapped->Size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(mapped->Bytes().data()), 0, 8) != 0)
        return Fail(file + ": not a png file (bad signature)");

    PngContext ctx;
    ctx.in = mapped->Bytes().data();
    ctx.inSize = mapped->Size();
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
    if (pixels * 3 > 1100.0 * double(mapped->Size()) + 65536.0 || width > 1u << 30 || height > 1u << 30) {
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
