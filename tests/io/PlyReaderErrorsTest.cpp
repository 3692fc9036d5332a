// One test per malformed-input message: each names the file (and the line for ascii
// bodies) and says what is wrong, and none crashes or allocates what the header claims.
#include <chrono>

#include <gtest/gtest.h>

#include "AllocationProbe.h"
#include "TestFiles.h"
#include "lucent/io/PlyReader.h"

namespace lucent::io {
namespace {

using test::Encoding;
using test::MakePly;
using test::XyzVertices;

// Writes `bytes` to a fresh file and returns the reader's error ("" if it succeeded).
std::string ErrorFor(std::string_view bytes, const std::string& name = "bad.ply") {
    const auto path = test::TestDir() / name;
    test::WriteBytes(path, bytes);
    auto cloud = ReadPly(path);
    if (cloud) return "";
    const std::string prefix = path.string();
    // Strip the directory so expectations read like the messages users see.
    const std::string& message = cloud.error();
    EXPECT_TRUE(message.starts_with(prefix)) << message;
    return name + message.substr(std::min(prefix.size(), message.size()));
}

TEST(PlyReaderErrors, MissingFileSaysItCannotOpen) {
    auto cloud = ReadPly(test::TestDir() / "absent.ply");
    ASSERT_FALSE(cloud);
    EXPECT_TRUE(cloud.error().ends_with("absent.ply: cannot open (No such file or directory)")) << cloud.error();
}

TEST(PlyReaderErrors, RejectsMissingMagic) {
    EXPECT_EQ(ErrorFor("plx\nformat ascii 1.0\n"), "bad.ply: not a ply file (missing \"ply\" magic)");
    EXPECT_EQ(ErrorFor(""), "bad.ply: not a ply file (missing \"ply\" magic)");
    EXPECT_EQ(ErrorFor("\x89PNG\r\n\x1a\n"), "bad.ply: not a ply file (missing \"ply\" magic)");
    EXPECT_EQ(ErrorFor("plyx\nformat ascii 1.0\n"), "bad.ply: not a ply file (missing \"ply\" magic)");
    EXPECT_EQ(ErrorFor("ply"), "bad.ply: not a ply file (missing \"ply\" magic)");
}

TEST(PlyReaderErrors, RejectsUnknownFormat) {
    EXPECT_EQ(ErrorFor("ply\nformat binary_middle_endian 1.0\nend_header\n"),
              "bad.ply:2: unknown format 'binary_middle_endian' (expected ascii, binary_little_endian or "
              "binary_big_endian)");
}

TEST(PlyReaderErrors, RejectsMissingFormat) {
    EXPECT_EQ(ErrorFor("ply\nelement vertex 0\nproperty float x\nend_header\n"), "bad.ply: missing format line");
}

TEST(PlyReaderErrors, RejectsUnknownPropertyType) {
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement vertex 1\nproperty float16 x\nend_header\n"),
              "bad.ply:4: unknown property type 'float16'");
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement face 1\nproperty list uchar half vertex_indices\nend_header\n"),
              "bad.ply:4: unknown property type 'half'");
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n"),
              "bad.ply:4: list count type must be an integer type");
}

TEST(PlyReaderErrors, RejectsMissingEndHeader) {
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"), "bad.ply: missing end_header");
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_hea"),
              "bad.ply: missing end_header");
}

TEST(PlyReaderErrors, RejectsHeaderWithoutVertexElement) {
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"),
              "bad.ply: no vertex element, so no points to read (elements: face 0)");
    // With a first line "ply " (trailing blank, which other readers accept) the reason is
    // still the missing vertex element, not the magic.
    EXPECT_EQ(ErrorFor("ply \nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                       "element edge 2\nproperty int a\nend_header\n3 0 1 2\n1\n2\n"),
              "bad.ply: no vertex element, so no points to read (elements: face 1, edge 2)");
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nend_header\n"), "bad.ply: no vertex element, so no points to read (elements: none)");
}

TEST(PlyReaderErrors, RejectsVerticesWithoutX) {
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nend_header\n1 2\n"),
              "bad.ply: vertex element has no 'x' property");
}

TEST(PlyReaderErrors, RejectsAListAsACoordinate) {
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\n"
                       "property float z\nend_header\n1 0 2 3\n"),
              "bad.ply: vertex property 'x' is a list, not a coordinate");
}

TEST(PlyReaderErrors, RejectsDuplicateProperties) {
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n"),
              "bad.ply:5: property 'x' appears twice in element 'vertex'");
}

TEST(PlyReaderErrors, RejectsPropertyBeforeElement) {
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nproperty float x\nend_header\n"),
              "bad.ply:3: property before any element");
}

TEST(PlyReaderErrors, RejectsUnexpectedHeaderLines) {
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n"),
              "bad.ply:3: unexpected header line 'elemnt vertex 1'");
}

TEST(PlyReaderErrors, RejectsCountsThatAreNotNumbers) {
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement vertex -5\nend_header\n"),
              "bad.ply:3: bad count '-5' for element 'vertex'");
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nend_header\n"),
              "bad.ply:3: bad count '99999999999999999999999' for element 'vertex'");
    EXPECT_EQ(ErrorFor("ply\nformat ascii 1.0\nelement vertex 1e6\nend_header\n"),
              "bad.ply:3: bad count '1e6' for element 'vertex'");
}

TEST(PlyReaderErrors, TruncatedBinaryBodySaysHowManyVerticesItHolds) {
    std::vector<std::vector<double>> rows(10, {1, 2, 3});
    std::string bytes = MakePly(Encoding::Little, {XyzVertices(rows)});
    bytes.resize(bytes.size() - 30);  // 10 records of 12 bytes, 30 gone: 7 whole ones left
    EXPECT_EQ(ErrorFor(bytes, "scan.ply"), "scan.ply: header promises 10 vertices, file ends after 7");
}

TEST(PlyReaderErrors, TruncatedAsciiBodySaysHowManyVerticesItHolds) {
    std::string bytes = MakePly(Encoding::Ascii, {XyzVertices({{1, 2, 3}, {4, 5, 6}})});
    bytes += "\n\n";  // trailing blank lines are not vertices
    bytes.replace(bytes.find("vertex 2"), 8, "vertex 5");
    EXPECT_EQ(ErrorFor(bytes, "scan.ply"), "scan.ply: header promises 5 vertices, file ends after 2");
}

TEST(PlyReaderErrors, LyingFaceCountBeforeVerticesIsCaught) {
    test::TestElement faces{"face", {{"vertex_indices", ScalarType::Int32, true}}, {{3}, {3}}, 4};
    for (Encoding encoding : {Encoding::Ascii, Encoding::Little}) {
        const std::string bytes = MakePly(encoding, {faces, XyzVertices({})});
        EXPECT_EQ(ErrorFor(bytes), "bad.ply: header promises 4 faces, file ends after 2");
    }
}

TEST(PlyReaderErrors, BinaryListLongerThanTheFileIsCaught) {
    std::string bytes = MakePly(Encoding::Little, {{"vertex",
                                                    {{"x"}, {"y"}, {"z"}, {"extra", ScalarType::Int32, true}},
                                                    {{1, 2, 3, 0}, {4, 5, 6, 200}}}});
    bytes.resize(bytes.size() - 100);  // the second record's list is cut short
    EXPECT_EQ(ErrorFor(bytes), "bad.ply: header promises 2 vertices, file ends after 1");
}

TEST(PlyReaderErrors, HostileTrillionVertexHeaderAllocatesNothingBig) {
    for (Encoding encoding : test::kEncodings) {
        SCOPED_TRACE(test::EncodingName(encoding));
        for (bool withList : {false, true}) {
            test::TestElement vertex = XyzVertices({{1, 2, 3}, {4, 5, 6}});
            if (withList) {
                vertex.properties.push_back({"extra", ScalarType::UInt8, true});
                for (auto& row : vertex.rows) row.push_back(1);
            }
            vertex.declaredCount = 1000000000000LL;
            const std::string bytes = MakePly(encoding, {vertex});
            test::ResetLargestAllocation();
            EXPECT_EQ(ErrorFor(bytes), "bad.ply: header promises 1000000000000 vertices, file ends after 2");
            EXPECT_LT(test::LargestAllocation(), std::size_t(1) << 20);
        }
    }
}

TEST(PlyReaderErrors, HeaderWithAHundredThousandPropertiesIsReadInLinearTime) {
    std::string bytes = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                        "property float z\n";
    constexpr int kProperties = 100000;
    for (int i = 0; i < kProperties; ++i) bytes += "property uchar p" + std::to_string(i) + "\n";
    bytes += "end_header\n" + std::string(12 + kProperties, '\x01');
    const auto path = test::TestDir() / "wide.ply";
    test::WriteBytes(path, bytes);
    const auto start = std::chrono::steady_clock::now();
    auto cloud = ReadPly(path);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(cloud) << cloud.error();
    EXPECT_EQ(cloud->attributes.size(), std::size_t(kProperties));
    EXPECT_EQ(cloud->attributes.back().Get(0), 1.0);
    EXPECT_LT(seconds, 10.0);  // a scan of the earlier names would make 5e9 comparisons
}

TEST(PlyReaderErrors, BadAsciiTokenNamesLineAndProperty) {
    const std::string bytes = "ply\nformat ascii 1.0\ncomment two good lines follow\nelement vertex 3\n"
                              "property float x\nproperty float y\nproperty uchar red\nproperty float z\n"
                              "end_header\n1 2 3 4\n\n5 6 7 8\n9 abc 10 11\n";
    EXPECT_EQ(ErrorFor(bytes), "bad.ply:13: bad value 'abc' for float property 'y'");
}

TEST(PlyReaderErrors, AsciiLineNumbersCountSkippedElementsAndCrlf) {
    const std::string bytes = "ply\r\nformat ascii 1.0\r\nelement face 2\r\nproperty list uchar int vertex_indices\r\n"
                              "element vertex 2\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
                              "end_header\r\n3 0 1 2\r\n\r\n4 0 1 2 3\r\n1 2 3\r\n4 5 6.5.1\r\n";
    EXPECT_EQ(ErrorFor(bytes), "bad.ply:14: bad value '6.5.1' for float property 'z'");
}

TEST(PlyReaderErrors, OutOfRangeAsciiIntegerIsRejected) {
    const std::string bytes = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                              "property float z\nproperty uchar red\nend_header\n1 2 3 256\n";
    EXPECT_EQ(ErrorFor(bytes), "bad.ply:9: bad value '256' for uchar property 'red'");
}

TEST(PlyReaderErrors, AsciiLineWithTooFewOrTooManyValuesIsRejected) {
    const std::string header = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                               "property float z\nend_header\n1 2 3\n";
    EXPECT_EQ(ErrorFor(header + "4 5\n"), "bad.ply:9: expected 3 values, got 2");
    EXPECT_EQ(ErrorFor(header + "4 5 6 7 8\n"), "bad.ply:9: expected 3 values, got 5");
}

TEST(PlyReaderErrors, AsciiListShorterThanItsLengthIsRejected) {
    const std::string bytes = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                              "property float z\nproperty list uchar int ids\nend_header\n1 2 3 4 7 8\n";
    EXPECT_EQ(ErrorFor(bytes), "bad.ply:9: list 'ids' has fewer than 4 items");
}

TEST(PlyReaderErrors, GarbageAfterTheHeaderNeverCrashes) {
    // Every prefix of a valid file with lists fails cleanly or reads.
    std::string bytes = MakePly(Encoding::Little, {{"face", {{"vertex_indices", ScalarType::Int32, true}}, {{3}, {4}}},
                                                   XyzVertices({{1, 2, 3}, {4, 5, 6}})});
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        const std::string message = ErrorFor(bytes.substr(0, n));
        EXPECT_FALSE(message.empty()) << "prefix " << n;
    }
    EXPECT_EQ(ErrorFor(bytes), "");
}

}  // namespace
}  // namespace lucent::io
