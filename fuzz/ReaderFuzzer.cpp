// libFuzzer target for one reader, chosen at compile time by LUCENT_FUZZ_READER (see
// fuzz/CMakeLists.txt). Any input must give a clean error or a valid cloud: no crash,
// no hang, no sanitizer report, no allocation beyond what the input can fill.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "lucent/core/Check.h"
#include "lucent/io/E57Reader.h"
#include "lucent/io/LasReader.h"
#include "lucent/io/PcdReader.h"
#include "lucent/io/SpbrReader.h"
#include "lucent/io/TextReaders.h"

namespace {

lucent::Result<lucent::PointCloud> Decode(std::span<const std::uint8_t> bytes, const lucent::io::ReadOptions& options) {
    using namespace lucent::io;
#define LUCENT_FUZZ_IS(name) (std::string_view(LUCENT_FUZZ_READER) == name)
    if constexpr (LUCENT_FUZZ_IS("las")) return DecodeLas(bytes, "fuzz.las", options);
    else if constexpr (LUCENT_FUZZ_IS("laz")) return DecodeLas(bytes, "fuzz.laz", options);
    else if constexpr (LUCENT_FUZZ_IS("pcd")) return DecodePcd(bytes, "fuzz.pcd", options);
    else if constexpr (LUCENT_FUZZ_IS("pts")) return DecodePts(bytes, "fuzz.pts", options);
    else if constexpr (LUCENT_FUZZ_IS("ptx")) return DecodePtx(bytes, "fuzz.ptx", options);
    else if constexpr (LUCENT_FUZZ_IS("xyz")) return DecodeXyz(bytes, "fuzz.xyz", options);
    else if constexpr (LUCENT_FUZZ_IS("e57")) return DecodeE57(bytes, "fuzz.e57", options);
    else {
        auto file = DecodeSpbr(bytes, "fuzz.spbr", options);
        if (!file) return lucent::Fail(file.error());
        return std::move(file->cloud);
    }
#undef LUCENT_FUZZ_IS
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    lucent::io::ReadOptions options;
    std::size_t warnings = 0;
    options.warn = [&](std::string_view message) {
        LUCENT_CHECK(!message.empty());
        ++warnings;
    };
    auto cloud = Decode({data, size}, options);
    if (cloud) {
        LUCENT_CHECK(cloud->Validate());
    } else {
        // One line that names the file.
        LUCENT_CHECK(cloud.error().starts_with("fuzz."));
        LUCENT_CHECK(cloud.error().find('\n') == std::string::npos);
    }
    return 0;
}
