#pragma once
// Helpers for io tests: per-test temporary folders, hand-made PLY files in any
// encoding (so each reader case states its bytes exactly), warnings collected from a
// reader, and the bounds check of the real scans against their SOURCE.txt.
#include <algorithm>
#include <array>
#include <cmath>
#include <bit>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "lucent/core/PointCloud.h"
#include "lucent/core/ScalarType.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/io/PlyFormat.h"

namespace lucent::io::test {

// Collects a reader's warnings.
struct Warnings {
    std::vector<std::string> seen;
    ReadOptions Options() {
        ReadOptions o;
        o.warn = [this](std::string_view w) { seen.emplace_back(w); };
        return o;
    }
};

// The name of a parameterised test over real files: the file's stem with each character
// gtest does not allow in a name (outside [A-Za-z0-9_]) made '_', so that ctest lists
// SharedData/RealPcdFiles.MatchSourceTxt/room_scan1_binary, not the parameter's bytes.
struct NameByFileStem {
    template <class Param>
    std::string operator()(const ::testing::TestParamInfo<Param>& info) const {
        std::string name = std::filesystem::path(info.param.file).stem().string();
        for (char& c : name) {
            const bool allowed = (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_';
            if (!allowed) c = '_';
        }
        return name;
    }
};

// SOURCE.txt prints 6 significant digits: 1e-5 of each axis's magnitude (at least 1).
inline std::array<double, 3> SixDigitTolerances(const double (&min)[3], const double (&max)[3]) {
    std::array<double, 3> tol;
    for (int a = 0; a < 3; ++a) tol[std::size_t(a)] = 1e-5 * std::max({1.0, std::abs(min[a]), std::abs(max[a])});
    return tol;
}

// The world-space bounds of every point match min/max within tol per axis.
inline void ExpectWorldBounds(const PointCloud& cloud, const double (&min)[3], const double (&max)[3],
                              const std::array<double, 3>& tol) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (std::size_t i = 0; i < cloud.Size(); ++i) lo = lo.cwiseMin(cloud.World(i)), hi = hi.cwiseMax(cloud.World(i));
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(lo[a], min[a], tol[std::size_t(a)]) << "axis " << a;
        EXPECT_NEAR(hi[a], max[a], tol[std::size_t(a)]) << "axis " << a;
    }
}

// A fresh folder under ::testing::TempDir() named after the running test.
inline std::filesystem::path TestDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "lucent_io" /
                                (std::string(info->test_suite_name()) + "." + info->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline void WriteBytes(const std::filesystem::path& path, std::string_view bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

inline std::string ReadBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::vector<std::string> FilesIn(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

enum class Encoding { Ascii, Little, Big };
inline constexpr Encoding kEncodings[] = {Encoding::Ascii, Encoding::Little, Encoding::Big};
inline constexpr ScalarType kTypes[] = {ScalarType::Int8,  ScalarType::UInt8,  ScalarType::Int16,
                                        ScalarType::UInt16, ScalarType::Int32, ScalarType::UInt32,
                                        ScalarType::Float32, ScalarType::Float64};

inline std::string_view EncodingName(Encoding e) {
    return e == Encoding::Ascii ? "ascii" : e == Encoding::Little ? "binary_little_endian" : "binary_big_endian";
}

// One value of `type` in `encoding`, appended to `out` (ascii: with a leading space
// unless first on the line).
inline void AppendValue(std::string& out, ScalarType type, double value, Encoding encoding, bool first) {
    auto put = [&]<class T>() {
        const T v = T(value);
        if (encoding == Encoding::Ascii) {
            if (!first) out += ' ';
            char buffer[64];
            std::to_chars_result r;
            if constexpr (sizeof(T) == 1) r = std::to_chars(buffer, buffer + 64, int(v));
            else r = std::to_chars(buffer, buffer + 64, v);
            out.append(buffer, r.ptr);
        } else {
            char bytes[sizeof(T)];
            std::memcpy(bytes, &v, sizeof v);
            const bool big = encoding == Encoding::Big;
            if (big != (std::endian::native == std::endian::big)) std::reverse(bytes, bytes + sizeof(T));
            out.append(bytes, sizeof(T));
        }
    };
    switch (type) {
        case ScalarType::Int8: put.template operator()<std::int8_t>(); break;
        case ScalarType::UInt8: put.template operator()<std::uint8_t>(); break;
        case ScalarType::Int16: put.template operator()<std::int16_t>(); break;
        case ScalarType::UInt16: put.template operator()<std::uint16_t>(); break;
        case ScalarType::Int32: put.template operator()<std::int32_t>(); break;
        case ScalarType::UInt32: put.template operator()<std::uint32_t>(); break;
        case ScalarType::Float32: put.template operator()<float>(); break;
        case ScalarType::Float64: put.template operator()<double>(); break;
    }
}

// A PLY element: scalar properties (list properties via `lists`: a list property named
// `name` with count uchar and items int, whose rows give the items).
struct TestProperty {
    std::string name;
    ScalarType type = ScalarType::Float32;
    bool list = false;  // list uchar <type>; the row value is the number of items (items = 0, 1, 2...)
};

struct TestElement {
    std::string name;
    std::vector<TestProperty> properties;
    std::vector<std::vector<double>> rows;
    long long declaredCount = -1;  // header count; -1: rows.size()
};

// Builds a whole file: header, then each element's rows in `encoding`.
inline std::string MakePly(Encoding encoding, const std::vector<TestElement>& elements) {
    std::string out = "ply\nformat " + std::string(EncodingName(encoding)) + " 1.0\ncomment made by a test\n";
    for (const TestElement& e : elements) {
        out += "element " + e.name + " " +
               std::to_string(e.declaredCount >= 0 ? (unsigned long long)e.declaredCount : e.rows.size()) + "\n";
        for (const TestProperty& p : e.properties) {
            if (p.list) out += "property list uchar " + std::string(ply::TypeName(p.type)) + " " + p.name + "\n";
            else out += "property " + std::string(ply::TypeName(p.type)) + " " + p.name + "\n";
        }
    }
    out += "end_header\n";
    for (const TestElement& e : elements) {
        for (const auto& row : e.rows) {
            for (std::size_t k = 0; k < e.properties.size(); ++k) {
                const TestProperty& p = e.properties[k];
                if (p.list) {
                    const int items = int(row[k]);
                    AppendValue(out, ScalarType::UInt8, items, encoding, k == 0);
                    for (int j = 0; j < items; ++j) AppendValue(out, p.type, j, encoding, false);
                } else {
                    AppendValue(out, p.type, row[k], encoding, k == 0);
                }
            }
            if (encoding == Encoding::Ascii) out += '\n';
        }
    }
    return out;
}

inline TestElement XyzVertices(std::vector<std::vector<double>> rows, ScalarType type = ScalarType::Float32) {
    return {"vertex", {{"x", type}, {"y", type}, {"z", type}}, std::move(rows)};
}

// Every point record of a LAS or LAZ file as stored (LAZ decoded), back to back.
inline std::vector<std::uint8_t> LasRecords(const std::filesystem::path& path, const ReadOptions& options = {}) {
    std::vector<std::uint8_t> all;
    auto header = ReadLasHeader(path);
    EXPECT_TRUE(header) << header.error();
    if (!header) return all;
    const std::size_t stride = header->recordLength;
    auto ok = ReadLasRecords(path, [&](const std::uint8_t* r, std::size_t count) -> Result<void> {
        all.insert(all.end(), r, r + count * stride);
        return {};
    }, options);
    EXPECT_TRUE(ok) << ok.error();
    return all;
}

}  // namespace lucent::io::test
