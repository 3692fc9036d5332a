// Lucent's LAZ writer and reader together: synthesised LAS records of point formats 0-3,
// with and without extra bytes, over several chunks with a short last one, encode and
// decode to the same bytes (1 and 2 threads, identical files); every format-0-3 LAS in
// ../shared/data goes LAS -> LAZ -> LAS with identical records; a cloud written as LAZ
// reads back as the same cloud written as LAS.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "lucent/io/LasFileWriter.h"
#include "lucent/io/LasFormat.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/LasTranscode.h"
#include "lucent/io/LasWriter.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::io {
namespace {

namespace fs = std::filesystem;

template <class T>
void Put(std::uint8_t* p, T v) {
    std::memcpy(p, &v, sizeof(T));
}

// A LAS 1.2 header for `count` records of `format` with `extra` extra bytes.
std::vector<std::uint8_t> Header(int format, std::size_t extra, std::size_t count) {
    std::vector<std::uint8_t> h(227, 0);
    std::memcpy(h.data(), "LASF", 4);
    h[24] = 1, h[25] = 2;
    Put<std::uint16_t>(h.data() + 94, 227);
    h[104] = std::uint8_t(format);
    Put<std::uint16_t>(h.data() + 105, std::uint16_t(LasLayout::For(format).size + extra));
    Put<std::uint32_t>(h.data() + 107, std::uint32_t(count));
    for (int a = 0; a < 3; ++a) {
        Put<double>(h.data() + 131 + 8 * a, 0.001);
        Put<double>(h.data() + 179 + 16 * a, 1000.0);  // max
        Put<double>(h.data() + 187 + 16 * a, -1000.0);
    }
    return h;
}

// Records of an airborne-like scan: smooth lines of x, y, z with jumps between lines,
// returns 1..n, slowly varying intensity and classes, GPS time in steps (sometimes
// repeated, sometimes jumping to another flight line), 16-bit colour, extra bytes
// that mostly repeat.
std::vector<std::uint8_t> ScanRecords(int format, std::size_t extra, std::size_t count, unsigned seed) {
    const LasLayout layout = LasLayout::For(format);
    const std::size_t stride = layout.size + extra;
    std::vector<std::uint8_t> r(count * stride, 0);
    std::mt19937 rng(seed);
    auto uniform = [&](int lo, int hi) { return lo + int(rng() % unsigned(hi - lo + 1)); };
    std::int32_t x = 0, y = 0, z = 5000;
    double gps = 300000.0;
    int returns = 1, ret = 1;
    std::uint16_t red = 20000, green = 30000, blue = 40000;
    for (std::size_t i = 0; i < count; ++i) {
        std::uint8_t* p = r.data() + i * stride;
        if (i % 700 == 0) x = uniform(-500000, 500000), y += uniform(-3000, 3000);
        x += uniform(40, 60);
        y += uniform(-3, 3);
        z += uniform(-20, 20);
        if (ret >= returns) returns = uniform(1, 4), ret = 1;
        else ++ret;
        Put<std::int32_t>(p, x);
        Put<std::int32_t>(p + 4, y);
        Put<std::int32_t>(p + 8, z - 300 * (ret - 1));
        Put<std::uint16_t>(p + 12, std::uint16_t(uniform(0, 10) == 0 ? uniform(0, 65535) : 300 + uniform(-5, 5)));
        p[14] = std::uint8_t(ret | (returns << 3) | ((i / 700) % 2) << 6 | (i % 700 == 699 ? 0x80 : 0));
        p[15] = std::uint8_t(uniform(0, 20) == 0 ? uniform(0, 255) : 2);
        p[16] = std::uint8_t(std::int8_t(std::clamp(int(x / 20000), -90, 90)));
        p[17] = std::uint8_t(uniform(0, 50) == 0 ? uniform(0, 255) : 0);
        Put<std::uint16_t>(p + 18, std::uint16_t(i / 30000 + 7));
        if (layout.gpsTime >= 0) {
            if (ret == 1) gps += uniform(0, 30) == 0 ? double(uniform(0, 3)) * 1e-5 : 1.25e-5;
            if (uniform(0, 5000) == 0) gps += 1e6;  // another flight line
            const double t = uniform(0, 3000) == 0 ? gps - 4e6 : gps;  // an interleaved sequence
            Put<double>(p + layout.gpsTime, t);
        }
        if (layout.rgb >= 0) {
            if (uniform(0, 3) == 0) red = std::uint16_t(red + uniform(-900, 900));
            if (uniform(0, 3) == 0) green = std::uint16_t(green + uniform(-900, 900));
            if (uniform(0, 3) == 0) blue = std::uint16_t(blue + uniform(-900, 900));
            const bool grey = uniform(0, 10) == 0;
            Put<std::uint16_t>(p + layout.rgb, red);
            Put<std::uint16_t>(p + layout.rgb + 2, grey ? red : green);
            Put<std::uint16_t>(p + layout.rgb + 4, grey ? red : blue);
        }
        for (std::size_t e = 0; e < extra; ++e) p[layout.size + e] = std::uint8_t(uniform(0, 8) == 0 ? rng() : e * 3);
    }
    return r;
}

std::vector<std::uint8_t> FileBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::vector<std::uint8_t> Records(const fs::path& path) {
    std::vector<std::uint8_t> all;
    const std::size_t stride = ReadLasHeader(path)->recordLength;
    auto ok = ReadLasRecords(path, [&](const std::uint8_t* r, std::size_t count) -> Result<void> {
        all.insert(all.end(), r, r + count * stride);
        return {};
    }, {});
    EXPECT_TRUE(ok) << ok.error();
    return all;
}

// Writes the records in pieces of `piece` records, as LAZ or LAS.
void Write(const fs::path& path, int format, std::size_t extra, const std::vector<std::uint8_t>& records, bool compress,
           std::size_t piece = 7777) {
    const std::size_t stride = LasLayout::For(format).size + extra;
    const std::size_t count = records.size() / stride;
    LasFileParts parts;
    parts.header = Header(format, extra, count);
    auto writer = LasFileWriter::Create(path, std::move(parts), compress, {});
    ASSERT_TRUE(writer) << writer.error();
    for (std::size_t at = 0; at < count; at += piece) {
        auto ok = writer->Append(records.data() + at * stride, std::min(piece, count - at));
        ASSERT_TRUE(ok) << ok.error();
    }
    auto ok = writer->Finish();
    ASSERT_TRUE(ok) << ok.error();
}

TEST(LazRoundTrip, SynthesisedFormatsZeroToThreeDecodeToTheirRecords) {
    const fs::path dir = fs::path(::testing::TempDir()) / "laz_round_trip";
    fs::create_directories(dir);
    constexpr std::size_t kCount = 2 * kLazChunkPoints + 12345;  // two full chunks and a short one
    for (int format = 0; format <= 3; ++format) {
        for (std::size_t extra : {std::size_t(0), std::size_t(5)}) {
            SCOPED_TRACE(::testing::Message() << "format " << format << ", " << extra << " extra bytes");
            const std::vector<std::uint8_t> records = ScanRecords(format, extra, kCount, unsigned(format * 10 + extra));
            std::vector<std::vector<std::uint8_t>> files;
            for (int threads : {1, 2}) {
                omp_set_num_threads(threads);
                std::string file = "f";
                file += std::to_string(format);
                file += std::to_string(threads);
                const fs::path laz = dir / (file + ".laz");
                Write(laz, format, extra, records, true);
                files.push_back(FileBytes(laz));
                const std::vector<std::uint8_t> got = Records(laz);
                ASSERT_EQ(got.size(), records.size());
                EXPECT_TRUE(got == records) << threads << " threads";
                // Compression happened: well under the raw size.
                EXPECT_LT(files.back().size(), records.size() / 2);
            }
            EXPECT_TRUE(files[0] == files[1]) << "1 and 2 threads wrote different files";
        }
    }
    omp_set_num_threads(omp_get_num_procs());
}

TEST(LazRoundTrip, TinyFilesRoundTrip) {
    const fs::path dir = fs::path(::testing::TempDir()) / "laz_round_trip";
    fs::create_directories(dir);
    for (std::size_t count : {std::size_t(0), std::size_t(1), std::size_t(2), std::size_t(kLazChunkPoints),
                              std::size_t(kLazChunkPoints + 1)}) {
        SCOPED_TRACE(::testing::Message() << count << " points");
        const std::vector<std::uint8_t> records = ScanRecords(3, 2, count, 5);
        const fs::path laz = dir / "tiny.laz";
        Write(laz, 3, 2, records, true, 3);
        EXPECT_TRUE(Records(laz) == records);
    }
}

TEST(LazRoundTrip, ACloudWrittenAsLazReadsAsTheSameCloudWrittenAsLas) {
    const fs::path dir = fs::path(::testing::TempDir()) / "laz_round_trip";
    fs::create_directories(dir);
    const std::vector<std::uint8_t> records = ScanRecords(3, 0, 60000, 9);
    Write(dir / "source.las", 3, 0, records, false);
    auto cloud = ReadLas(dir / "source.las", {});
    ASSERT_TRUE(cloud) << cloud.error();
    ASSERT_TRUE(WriteLas(*cloud, dir / "cloud.las", {}));
    ASSERT_TRUE(WriteLaz(*cloud, dir / "cloud.laz", {}));
    EXPECT_TRUE(Records(dir / "cloud.las") == Records(dir / "cloud.laz"));
    auto a = ReadLas(dir / "cloud.las", {}), b = ReadLas(dir / "cloud.laz", {});
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->x, b->x);
    EXPECT_EQ(a->z, b->z);
    EXPECT_EQ(a->rgba, b->rgba);
    EXPECT_EQ(a->attributes.size(), b->attributes.size());
    EXPECT_EQ(ReadLasHeader(dir / "cloud.laz")->laszip,
              "compressor 2 (pointwise chunked), coder 0, version 3.4r3, options 0x00000000, chunk size 50000, "
              "items POINT10/20B/v2 GPSTIME11/8B/v2 RGB12/6B/v2");
}

TEST(LazRoundTrip, NormalsAndCurvatureTravelAsExtraBytes) {
    const fs::path dir = fs::path(::testing::TempDir()) / "laz_round_trip";
    fs::create_directories(dir);
    PointCloud cloud;
    const std::size_t n = 70000;
    cloud.Resize(n);
    cloud.nx.resize(n), cloud.ny.resize(n), cloud.nz.resize(n);
    cloud.attributes.emplace_back("curvature", ScalarType::Float32, n);
    std::mt19937 rng(2);
    for (std::size_t i = 0; i < n; ++i) {
        cloud.x[i] = float(i % 300) * 0.01f, cloud.y[i] = float(i / 300) * 0.01f, cloud.z[i] = 0.5f;
        const float a = float(rng() % 6283) * 1e-3f;
        cloud.nx[i] = std::cos(a) * 0.6f, cloud.ny[i] = std::sin(a) * 0.6f, cloud.nz[i] = 0.8f;
        cloud.attributes[0].As<float>()[i] = float(rng() % 1000) * 1e-4f;
    }
    for (const char* file : {"normals.las", "normals.laz"}) {
        SCOPED_TRACE(file);
        const fs::path path = dir / file;
        ASSERT_TRUE(WritePointCloud(cloud, path, {}));
        EXPECT_EQ(ReadLasHeader(path)->recordLength, 20u + 16u);  // format 0 + four float32
        auto read = ReadLas(path, {});
        ASSERT_TRUE(read) << read.error();
        EXPECT_EQ(read->nx, cloud.nx);
        EXPECT_EQ(read->ny, cloud.ny);
        EXPECT_EQ(read->nz, cloud.nz);
        const Attribute* curvature = read->FindAttribute("curvature");
        ASSERT_NE(curvature, nullptr);
        EXPECT_TRUE(curvature->values == cloud.attributes[0].values);
    }
}

TEST(LazRoundTrip, SharedLasFilesGoThroughLazUnchanged) {
    const fs::path data = LUCENT_SHARED_DATA_DIR;
    if (!fs::is_directory(data)) GTEST_SKIP() << data << " is absent (shared data lives outside the repo)";
    const fs::path dir = fs::path(::testing::TempDir()) / "laz_round_trip";
    fs::create_directories(dir);
    int tested = 0;
    for (const auto& e : fs::recursive_directory_iterator(data)) {
        const fs::path p = e.path();
        if (p.extension() != ".las") continue;
        auto header = ReadLasHeader(p);
        if (!header || header->pointFormat > 3) continue;
        SCOPED_TRACE(p.string());
        ASSERT_TRUE(TranscodeLas(p, dir / "shared.laz", true, {}, {}));
        ASSERT_TRUE(TranscodeLas(dir / "shared.laz", dir / "shared.las", false, {}, {}));
        const std::vector<std::uint8_t> original = Records(p);
        EXPECT_TRUE(Records(dir / "shared.laz") == original);
        EXPECT_TRUE(Records(dir / "shared.las") == original);
        // Header bytes past the offsets and counts the writer owns are kept.
        const std::vector<std::uint8_t> a = FileBytes(p), b = FileBytes(dir / "shared.las");
        EXPECT_TRUE(std::equal(a.begin(), a.begin() + 96, b.begin()));
        EXPECT_TRUE(std::equal(a.begin() + 105, a.begin() + 227, b.begin() + 105));
        ++tested;
    }
    EXPECT_GT(tested, 5);
}

}  // namespace
}  // namespace lucent::io
