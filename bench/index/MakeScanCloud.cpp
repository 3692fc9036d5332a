// lucent_make_scan_cloud POINTS OUT.ply [--truth TRUTH.ply] [--seed S]
// Writes the benchmark's scanned-building-like cloud (x, y, z float, binary PLY) and
// prints the radius that gives about 20 neighbours on its surfaces, for the peers'
// radius modes. --truth also writes the cloud with its true normals (zero on tree
// crowns), for accuracy comparisons.
#include <charconv>
#include <cstdio>
#include <cstring>
#include <string>

#include "ScanScene.h"
#include "lucent/io/ReadPointCloud.h"

namespace {

int Usage(const char* program) {
    std::fprintf(stderr, "usage: %s POINTS OUT.ply [--truth TRUTH.ply] [--seed S]\n", program);
    return 2;
}

bool ParseCount(const char* text, std::uint64_t& value) {
    const char* end = text + std::strlen(text);
    const auto [ptr, ec] = std::from_chars(text, end, value);
    return ec == std::errc() && ptr == end;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) return Usage(argv[0]);
    std::uint64_t points = 0, seed = 1;
    std::string truthPath;
    if (!ParseCount(argv[1], points)) return Usage(argv[0]);
    for (int i = 3; i < argc; i += 2) {
        const std::string flag = argv[i];
        if (i + 1 >= argc) return Usage(argv[0]);
        if (flag == "--truth") truthPath = argv[i + 1];
        else if (flag == "--seed" && ParseCount(argv[i + 1], seed)) continue;
        else return Usage(argv[0]);
    }
    lucent::bench::ScanScene scene = lucent::bench::MakeScanScene(std::size_t(points), seed, !truthPath.empty());
    if (!truthPath.empty()) {
        if (auto written = lucent::io::WritePointCloud(scene.cloud, truthPath); !written) {
            std::fprintf(stderr, "%s\n", written.error().c_str());
            return 1;
        }
        scene.cloud.nx.clear(), scene.cloud.ny.clear(), scene.cloud.nz.clear();
    }
    if (auto written = lucent::io::WritePointCloud(scene.cloud, argv[2]); !written) {
        std::fprintf(stderr, "%s\n", written.error().c_str());
        return 1;
    }
    std::printf("%.6g\n", scene.radius);
    return 0;
}
