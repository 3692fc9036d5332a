#include "lucent/io/PfmFile.h"

#include <bit>
#include <charconv>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "lucent/io/AtomicFile.h"
#include "lucent/io/MappedFile.h"

namespace lucent::io {
namespace {

float SwapFloat(float v) {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    u = __builtin_bswap32(u);
    std::memcpy(&v, &u, 4);
    return v;
}

}  // namespace

Result<void> WritePfm(const ImageRGB& image, const std::filesystem::path& path) {
    const std::string file = path.string();
    LUCENT_TRY(CheckImageShape(image, file));
    auto out = AtomicFile::Create(path);
    if (!out) return Fail(out.error());
    LUCENT_TRY(out->Write("PF\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n-1.0\n"));
    const std::size_t rowValues = std::size_t(image.width) * 3;
    std::vector<float> row(rowValues);
    for (int y = image.height - 1; y >= 0; --y) {  // PFM stores the bottom row first
        const float* src = image.rgb.data() + std::size_t(y) * rowValues;
        if constexpr (std::endian::native == std::endian::little) {
            std::memcpy(row.data(), src, rowValues * sizeof(float));
        } else {
            for (std::size_t i = 0; i < rowValues; ++i) row[i] = SwapFloat(src[i]);
        }
        LUCENT_TRY(out->Write(std::as_bytes(std::span(row))));
    }
    return out->Commit();
}

Result<ImageRGB> ReadPfm(const std::filesystem::path& path) {
    const std::string file = path.string();
    auto mapped = MappedFile::Open(path);
    if (!mapped) return Fail(mapped.error());
    const std::string_view text(reinterpret_cast<const char*>(mapped->Bytes().data()), mapped->Size());

    // Header: three whitespace-separated tokens after the magic, then exactly one
    // whitespace character before the pixels.
    std::size_t pos = 0;
    auto isSpace = [](char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; };
    auto token = [&]() {
        while (pos < text.size() && isSpace(text[pos])) ++pos;
        const std::size_t start = pos;
        while (pos < text.size() && !isSpace(text[pos]) && pos - start < 64) ++pos;
        return text.substr(start, pos - start);
    };
    const std::string_view magic = token();
    if (magic != "PF" && magic != "Pf") return Fail(file + ": not a pfm file (missing \"PF\" magic)");
    const int channels = magic == "PF" ? 3 : 1;
    long long width = 0, height = 0;
    double scale = 0;
    auto parse = [](std::string_view t, auto& value) {
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
        return ec == std::errc() && end == t.data() + t.size() && !t.empty();
    };
    const std::string_view w = token(), h = token(), s = token();
    if (!parse(w, width) || !parse(h, height) || width <= 0 || height <= 0 ||
        width > std::numeric_limits<int>::max() || height > std::numeric_limits<int>::max())
        return Fail(file + ": bad pfm size '" + std::string(w) + " " + std::string(h) + "'");
    if (!parse(s, scale) || scale == 0) return Fail(file + ": bad pfm scale '" + std::string(s) + "'");
    if (pos >= text.size() || !isSpace(text[pos])) return Fail(file + ": pfm header ends without pixels");
    ++pos;

    const std::size_t available = (text.size() - pos) / (sizeof(float) * std::size_t(channels));
    // Checked before multiplying in size_t, so a hostile size cannot overflow.
    if (double(width) * double(height) > double(available))
        return Fail(file + ": header promises " + std::to_string(width) + "x" + std::to_string(height) +
                    " pixels, file ends after " + std::to_string(available));
    const bool swap = (scale > 0) != (std::endian::native == std::endian::big);  // scale < 0: little endian

    ImageRGB image(static_cast<int>(width), static_cast<int>(height));
    const std::byte* pixels = mapped->Bytes().data() + pos;
    const std::size_t rowValues = std::size_t(width) * std::size_t(channels);
    for (std::size_t row = 0; row < std::size_t(height); ++row) {
        float* dst = image.rgb.data() + (std::size_t(height) - 1 - row) * std::size_t(width) * 3;
        const std::byte* src = pixels + row * rowValues * sizeof(float);
        for (std::size_t i = 0; i < rowValues; ++i) {
            float v;
            std::memcpy(&v, src + i * sizeof(float), sizeof v);
            if (swap) v = SwapFloat(v);
            if (channels == 3) dst[i] = v;
            else dst[3 * i] = dst[3 * i + 1] = dst[3 * i + 2] = v;
        }
    }
    return image;
}

}  // namespace lucent::io
