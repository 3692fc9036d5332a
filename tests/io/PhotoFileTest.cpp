// Background photos: PNG and JPEG read as 8-bit RGB, and one-line errors naming a file
// that is not a photo, is damaged or ends early.
#include "lucent/io/PhotoFile.h"

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <jpeglib.h>

#include "AllocationProbe.h"
#include "lucent/io/PngFile.h"

namespace lucent::io {
namespace {

std::filesystem::path TempPath(const std::string& name) { return std::filesystem::path(::testing::TempDir()) / name; }

// A w x h JPEG of smooth colours (quality 100, no chroma subsampling), written with libjpeg.
std::vector<unsigned char> EncodeJpeg(int w, int h, const std::vector<std::uint8_t>& rgb) {
    jpeg_compress_struct jpeg{};
    jpeg_error_mgr errors{};
    jpeg.err = jpeg_std_error(&errors);
    jpeg_create_compress(&jpeg);
    unsigned char* buffer = nullptr;
    unsigned long size = 0;
    jpeg_mem_dest(&jpeg, &buffer, &size);
    jpeg.image_width = JDIMENSION(w), jpeg.image_height = JDIMENSION(h);
    jpeg.input_components = 3, jpeg.in_color_space = JCS_RGB;
    jpeg_set_defaults(&jpeg);
    jpeg_set_quality(&jpeg, 100, TRUE);
    for (int c = 0; c < 3; ++c) jpeg.comp_info[c].h_samp_factor = jpeg.comp_info[c].v_samp_factor = 1;
    jpeg_start_compress(&jpeg, TRUE);
    while (jpeg.next_scanline < jpeg.image_height) {
        JSAMPROW row = const_cast<JSAMPROW>(rgb.data() + std::size_t(jpeg.next_scanline) * std::size_t(w) * 3);
        jpeg_write_scanlines(&jpeg, &row, 1);
    }
    jpeg_finish_compress(&jpeg);
    std::vector<unsigned char> out(buffer, buffer + size);
    jpeg_destroy_compress(&jpeg);
    std::free(buffer);
    return out;
}

std::vector<std::uint8_t> Gradient(int w, int h) {
    std::vector<std::uint8_t> rgb(std::size_t(w) * std::size_t(h) * 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* p = &rgb[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3];
            p[0] = std::uint8_t(40 + 4 * x), p[1] = std::uint8_t(200 - 3 * y), p[2] = 128;
        }
    return rgb;
}

void WriteBytes(const std::filesystem::path& path, const void* data, std::size_t size) {
    std::ofstream(path, std::ios::binary).write(static_cast<const char*>(data), std::streamsize(size));
}

TEST(PhotoFile, ReadsAJpegCloseToWhatWasEncoded) {
    const auto rgb = Gradient(40, 30);
    const auto jpeg = EncodeJpeg(40, 30, rgb);
    const auto path = TempPath("gradient.jpg");
    WriteBytes(path, jpeg.data(), jpeg.size());
    auto photo = ReadPhoto(path);
    ASSERT_TRUE(photo) << photo.error();
    EXPECT_EQ(photo->width, 40);
    EXPECT_EQ(photo->height, 30);
    ASSERT_EQ(photo->rgb.size(), rgb.size());
    int worst = 0;
    for (std::size_t i = 0; i < rgb.size(); ++i) worst = std::max(worst, std::abs(int(photo->rgb[i]) - int(rgb[i])));
    EXPECT_LE(worst, 3);  // quality 100, 4:4:4: a smooth gradient comes back within a few levels
}

TEST(PhotoFile, ReadsAPngExactly) {
    ImageRGB image(5, 3);
    for (std::size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = float((i * 37) % 256) / 255.f;
    const auto path = TempPath("exact.png");
    ASSERT_TRUE(WritePng(image, path));
    auto photo = ReadPhoto(path);
    ASSERT_TRUE(photo) << photo.error();
    ASSERT_EQ(photo->rgb.size(), image.rgb.size());
    for (std::size_t i = 0; i < image.rgb.size(); ++i) EXPECT_EQ(photo->rgb[i], std::uint8_t((i * 37) % 256));
}

TEST(PhotoFile, NamesAFileThatIsNoPhoto) {
    const auto path = TempPath("notes.jpg");
    WriteBytes(path, "plain text, not a photo", 23);
    auto photo = ReadPhoto(path);
    ASSERT_FALSE(photo);
    EXPECT_EQ(photo.error(), path.string() + ": not a png or jpeg file (unknown signature)");
}

TEST(PhotoFile, RefusesATruncatedJpeg) {
    const auto jpeg = EncodeJpeg(40, 30, Gradient(40, 30));
    const auto path = TempPath("cut.jpg");
    WriteBytes(path, jpeg.data(), jpeg.size() / 2);
    auto photo = ReadPhoto(path);
    ASSERT_FALSE(photo);
    EXPECT_EQ(photo.error().rfind(path.string() + ": bad jpeg (", 0), 0u) << photo.error();
    EXPECT_EQ(photo.error().find('\n'), std::string::npos);
}

TEST(PhotoFile, RefusesAJpegWhoseHeaderIsCut) {
    const auto jpeg = EncodeJpeg(40, 30, Gradient(40, 30));
    const auto path = TempPath("header.jpg");
    WriteBytes(path, jpeg.data(), 40);
    auto photo = ReadPhoto(path);
    ASSERT_FALSE(photo);
    EXPECT_EQ(photo.error().rfind(path.string() + ": bad jpeg (", 0), 0u) << photo.error();
}

// A 40 x 30 JPEG whose frame header (SOF0) claims width x height.
std::vector<unsigned char> LyingJpeg(int width, int height) {
    auto jpeg = EncodeJpeg(40, 30, Gradient(40, 30));
    for (std::size_t i = 0; i + 8 < jpeg.size(); ++i)
        if (jpeg[i] == 0xFF && jpeg[i + 1] == 0xC0) {
            jpeg[i + 5] = std::uint8_t(height >> 8), jpeg[i + 6] = std::uint8_t(height);
            jpeg[i + 7] = std::uint8_t(width >> 8), jpeg[i + 8] = std::uint8_t(width);
            return jpeg;
        }
    ADD_FAILURE() << "no SOF0 marker";
    return jpeg;
}

TEST(PhotoFile, ALyingJpegHeaderCostsOnlyTheRowsTheFileHolds) {
    const auto jpeg = LyingJpeg(8000, 10000);  // 240 MB promised, a few hundred bytes of data
    const auto path = TempPath("lying.jpg");
    WriteBytes(path, jpeg.data(), jpeg.size());
    test::ResetLargestAllocation();
    auto photo = ReadPhoto(path);
    ASSERT_FALSE(photo);
    EXPECT_EQ(photo.error().rfind(path.string() + ": bad jpeg (", 0), 0u) << photo.error();
    EXPECT_LT(test::LargestAllocation(), std::size_t(16) << 20);
}

TEST(PhotoFile, RefusesAJpegLargerThanAnyPhoto) {
    const auto jpeg = LyingJpeg(65000, 65000);
    const auto path = TempPath("huge.jpg");
    WriteBytes(path, jpeg.data(), jpeg.size());
    auto photo = ReadPhoto(path);
    ASSERT_FALSE(photo);
    EXPECT_EQ(photo.error(), path.string() + ": jpeg of 65000x65000 pixels, more than the 268435456 a background photo may have");
}

TEST(PhotoFile, RefusesATruncatedPng) {
    ImageRGB image(64, 64);
    for (std::size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = float(i % 7) / 7.f;
    const auto path = TempPath("cut.png");
    ASSERT_TRUE(WritePng(image, path));
    std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
    auto photo = ReadPhoto(path);
    ASSERT_FALSE(photo);
    EXPECT_EQ(photo.error().rfind(path.string() + ": ", 0), 0u) << photo.error();
}

TEST(PhotoFile, NamesAMissingFile) {
    auto photo = ReadPhoto(TempPath("no_such_photo.png"));
    ASSERT_FALSE(photo);
    EXPECT_NE(photo.error().find("no_such_photo.png"), std::string::npos) << photo.error();
}

TEST(PngRowWriter, RefusesRowsBeyondTheImageAndAShortImage) {
    const auto path = TempPath("rows.png");
    std::filesystem::remove(path);
    {
        auto writer = PngRowWriter::Create(path, 4, 2);
        ASSERT_TRUE(writer) << writer.error();
        const std::vector<std::uint8_t> row(12, 200);
        ASSERT_TRUE(writer->WriteRows(row));
        const std::vector<std::uint8_t> twoRows(24, 200);
        EXPECT_FALSE(writer->WriteRows(twoRows));  // one row left
        auto committed = writer->Commit();
        ASSERT_FALSE(committed);
        EXPECT_EQ(committed.error(), path.string() + ": png ends 1 rows short");
    }
    EXPECT_FALSE(std::filesystem::exists(path));  // nothing left under the target's name
}

TEST(PngRowWriter, WritesWhatWritePngWrites) {
    ImageRGB image(7, 5);
    for (std::size_t i = 0; i < image.rgb.size(); ++i) image.rgb[i] = float((i * 11) % 256) / 255.f;
    const auto whole = TempPath("whole.png"), rows = TempPath("rows2.png");
    ASSERT_TRUE(WritePng(image, whole, {{"k", "v"}}, 150));
    auto writer = PngRowWriter::Create(rows, 7, 5, {{"k", "v"}}, 150);
    ASSERT_TRUE(writer);
    std::vector<std::uint8_t> bytes(image.rgb.size());
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = DisplayByte(image.rgb[i]);
    ASSERT_TRUE(writer->WriteRows(std::span(bytes).first(21 * 2)));  // two rows, then three
    ASSERT_TRUE(writer->WriteRows(std::span(bytes).subspan(21 * 2)));
    ASSERT_TRUE(writer->Commit());
    std::ifstream a(whole, std::ios::binary), b(rows, std::ios::binary);
    const std::string fa((std::istreambuf_iterator<char>(a)), {}), fb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(fa, fb);
}

}  // namespace
}  // namespace lucent::io
