#pragma once
// Point counts a benchmark binary runs at: LUCENT_BENCH_POINTS="1000000,10000000" (the
// default), so one binary serves quick runs and the 100M-point runs we report.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace lucent::bench {

inline std::vector<std::int64_t> PointCounts(const char* fallback = "1000000,10000000") {
    std::vector<std::int64_t> sizes;
    const char* env = std::getenv("LUCENT_BENCH_POINTS");
    std::stringstream in(env ? env : fallback);
    for (std::string item; std::getline(in, item, ',');) sizes.push_back(std::stoll(item));
    return sizes;
}

}  // namespace lucent::bench
