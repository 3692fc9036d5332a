// lucent_make_scan_cloud POINTS OUT.ply [SEED]: writes the benchmark's scanned-building-
// like cloud (x, y, z float, binary PLY) and prints the radius that gives about 20
// neighbours on its surfaces, for the peers' radius modes.
#include <charconv>
#include <cstdio>
#include <cstring>
#include <string>

#include "ScanScene.h"
#include "lucent/io/ReadPointCloud.h"

int main(int argc, char** argv) {
    if (argc < 3 || argc > 4) {
        std::fprintf(stderr, "usage: %s POINTS OUT.ply [SEED]\n", argv[0]);
        return 2;
    }
    std::size_t points = 0;
    std::uint64_t seed = 1;
    if (std::from_chars(argv[1], argv[1] + std::strlen(argv[1]), points).ec != std::errc() ||
        (argc == 4 && std::from_chars(argv[3], argv[3] + std::strlen(argv[3]), seed).ec != std::errc())) {
        std::fprintf(stderr, "%s: POINTS and SEED must be whole numbers\n", argv[0]);
        return 2;
    }
    const lucent::bench::ScanScene scene = lucent::bench::MakeScanScene(points, seed);
    if (auto written = lucent::io::WritePointCloud(scene.cloud, argv[2]); !written) {
        std::fprintf(stderr, "%s\n", written.error().c_str());
        return 1;
    }
    std::printf("%.6g\n", scene.radius);
    return 0;
}
