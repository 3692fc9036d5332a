#include "lucent/io/PhotoFile.h"

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>

#include <fmt/core.h>
#include <jpeglib.h>

#include "lucent/io/MappedFile.h"
#include "lucent/io/PngFile.h"

namespace lucent::io {
namespace {

// libjpeg reports errors through error_exit, which must not return: it jumps back to
// the setjmp in the decoding functions below, whose locals are trivially destructible.
// Warnings (corrupt data, a file that ends early) are kept too: a damaged photo is
// refused rather than drawn half grey.
struct JpegErrors {
    jpeg_error_mgr base;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX] = {};
    bool warned = false;
};

void OnJpegError(j_common_ptr info) {
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    if (!errors->warned) (*info->err->format_message)(info, errors->message);
    std::longjmp(errors->jump, 1);
}

void OnJpegMessage(j_common_ptr info, int level) {
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    if (level < 0 && !errors->warned) {  // a warning; trace messages (level >= 0) are ignored
        (*info->err->format_message)(info, errors->message);
        errors->warned = true;
    }
}

bool ReadJpegHeader(jpeg_decompress_struct* jpeg, JpegErrors* errors) {
    if (setjmp(errors->jump)) return false;
    jpeg_read_header(jpeg, TRUE);
    jpeg->out_color_space = JCS_RGB;  // libjpeg-turbo converts grey, YCbCr and CMYK/YCCK
    jpeg_start_decompress(jpeg);
    return jpeg->output_components == 3;
}

// The pixels, into `rgb` as they are decoded: it grows row by row (geometrically, as
// vectors do), so a header that lies about the size costs no more memory than the rows the
// file really holds before its data runs out.
bool ReadJpegRows(jpeg_decompress_struct* jpeg, JpegErrors* errors, std::vector<std::uint8_t>* rgb) {
    if (setjmp(errors->jump)) return false;
    const std::size_t stride = std::size_t(jpeg->output_width) * 3;
    while (jpeg->output_scanline < jpeg->output_height) {
        const std::size_t y = jpeg->output_scanline;
        rgb->resize((y + 1) * stride);
        JSAMPROW row = rgb->data() + y * stride;
        jpeg_read_scanlines(jpeg, &row, 1);
        if (errors->warned) return false;
    }
    jpeg_finish_decompress(jpeg);
    return !errors->warned;
}

Result<PhotoRGB8> ReadJpeg(std::span<const std::byte> bytes, const std::string& file) {
    jpeg_decompress_struct jpeg{};
    JpegErrors errors;
    jpeg.err = jpeg_std_error(&errors.base);
    errors.base.error_exit = OnJpegError;
    errors.base.emit_message = OnJpegMessage;
    jpeg_create_decompress(&jpeg);
    jpeg_mem_src(&jpeg, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned long>(bytes.size()));
    const auto fail = [&](const std::string& why) {
        jpeg_destroy_decompress(&jpeg);
        return Fail(fmt::format("{}: bad jpeg ({})", file, why));
    };
    if (!ReadJpegHeader(&jpeg, &errors) || errors.warned)
        return fail(errors.message[0] ? errors.message : "not an RGB, grey or CMYK image");
    const std::int64_t pixels = std::int64_t(jpeg.output_width) * std::int64_t(jpeg.output_height);
    if (pixels > kMaxPhotoPixels) {
        jpeg_destroy_decompress(&jpeg);
        return Fail(fmt::format("{}: jpeg of {}x{} pixels, more than the {} a background photo may have", file,
                                jpeg.output_width, jpeg.output_height, kMaxPhotoPixels));
    }
    PhotoRGB8 photo;
    photo.width = int(jpeg.output_width), photo.height = int(jpeg.output_height);
    if (!ReadJpegRows(&jpeg, &errors, &photo.rgb)) return fail(errors.message);
    jpeg_destroy_decompress(&jpeg);
    return photo;
}

}  // namespace

Result<PhotoRGB8> ReadPhoto(const std::filesystem::path& path) {
    auto mapped = MappedFile::Open(path);
    if (!mapped) return Fail(mapped.error());
    return DecodePhoto(mapped->Bytes(), path.string());
}

Result<PhotoRGB8> DecodePhoto(std::span<const std::byte> data, const std::string& file) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    const std::size_t size = data.size();
    constexpr unsigned char kPngSignature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (size >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) return ReadJpeg(data, file);
    if (size < 8 || std::memcmp(bytes, kPngSignature, 8) != 0)
        return Fail(file + ": not a png or jpeg file (unknown signature)");
    auto png = DecodePng(data, file);  // its errors name the file
    if (!png) return Fail(png.error());
    if (std::int64_t(png->image.width) * png->image.height > kMaxPhotoPixels)
        return Fail(fmt::format("{}: png of {}x{} pixels, more than the {} a background photo may have", file,
                                png->image.width, png->image.height, kMaxPhotoPixels));
    PhotoRGB8 photo;
    photo.width = png->image.width, photo.height = png->image.height;
    photo.rgb.resize(png->image.rgb.size());
    for (std::size_t i = 0; i < photo.rgb.size(); ++i) photo.rgb[i] = DisplayByte(png->image.rgb[i]);  // byte / 255 back
    return photo;
}

}  // namespace lucent::io
