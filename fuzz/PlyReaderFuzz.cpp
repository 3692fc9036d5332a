// libFuzzer target: any bytes given to the PLY reader either read as a valid cloud or
// fail with a message naming the file; never a crash, a hang or a huge allocation
// (run with -rss_limit_mb and -malloc_limit_mb to hold it to that).
//   scripts/fuzz.sh 60 ply      (or by hand:)
//   build-fuzz/fuzz/fuzz_ply -dict=fuzz/ply.dict -max_total_time=60 <scratch folder> fuzz/corpus
#include <cstddef>
#include <cstdint>

#include "lucent/core/Check.h"
#include "lucent/io/PlyReader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(data), size);
    auto cloud = lucent::io::ReadPlyBytes(bytes, "fuzz.ply");
    if (cloud) {
        LUCENT_CHECK(cloud->Validate().has_value());
    } else {
        LUCENT_CHECK(cloud.error().starts_with("fuzz.ply"));
        LUCENT_CHECK(cloud.error().find('\n') == std::string::npos);
    }
    return 0;
}
