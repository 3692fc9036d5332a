#pragma once
// 8-bit RGB PNG files via libpng. Writing maps each linear value to round(clamp(v, 0, 1)
// * 255), with no gamma curve (Lucent applies none anywhere), and stores key/value
// text (the render parameters) as tEXt chunks. Written atomically.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "lucent/core/Image.h"
#include "lucent/core/Result.h"

namespace lucent::io {

// tEXt key/value pairs in file order. Keys: 1-79 printable Latin-1 characters.
using PngText = std::vector<std::pair<std::string, std::string>>;

// dpi > 0: the print resolution, stored as pHYs in pixels per metre.
Result<void> WritePng(const ImageRGB& image, const std::filesystem::path& path, const PngText& text = {},
                      double dpi = 0);

// A PNG written row by row, for images too large to hold (a tiled print): the same
// encoder and chunks as WritePng, so the same pixels give the same file. Memory: libpng's
// row buffers (a few rows) and the AtomicFile's 1 MiB. The target appears only at Commit;
// destroyed before it, the writer leaves the target as it was.
class PngRowWriter {
public:
    static Result<PngRowWriter> Create(const std::filesystem::path& path, int width, int height, const PngText& text = {},
                                       double dpi = 0);
    PngRowWriter(PngRowWriter&&) noexcept;
    PngRowWriter& operator=(PngRowWriter&&) noexcept;
    ~PngRowWriter();

    // Whole rows, top first, 3 bytes per pixel (8-bit RGB); fails past the last row.
    Result<void> WriteRows(std::span<const std::uint8_t> rgb);
    // After the last row: ends the PNG and renames it into place.
    Result<void> Commit();

private:
    struct State;
    explicit PngRowWriter(std::unique_ptr<State> state);
    std::unique_ptr<State> state_;
};

struct PngImage {
    ImageRGB image;  // value = byte / 255
    PngText text;    // tEXt, zTXt and iTXt chunks
    double dpi = 0;  // from pHYs in pixels per metre; 0 when absent
};

// Reads any PNG libpng reads (palette, grey, 16-bit, alpha) as 8-bit RGB; alpha is
// dropped. Errors name the file.
Result<PngImage> ReadPng(const std::filesystem::path& path);
// The same from bytes in memory; errors name `file`.
Result<PngImage> DecodePng(std::span<const std::byte> bytes, const std::string& file);

}  // namespace lucent::io
