// The images are bit-exact (integer sums, counter-based randomness, no FMA), so a hash
// of a few small renders per platform catches any unintended change to what Lucent
// draws. A change that is meant to alter images updates render_hashes.txt in the same
// commit: run this test with LUCENT_UPDATE_RENDER_HASHES=1 and commit the file.
//
// A platform (compiler, version, architecture flags) with no stored hashes skips,
// printing the line to add.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <fmt/core.h>
#include <gtest/gtest.h>

#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent {
namespace {

const char* const kHashFile = LUCENT_RENDER_HASH_FILE;

// The build (compiler, version, -march) and the CPU features that pick code paths at run
// time (the AVX2 clones of the splat loops, glibc's FMA variants of log/exp/cos): a
// machine that differs in them gets its own hashes, or skips.
std::string Platform() {
    std::string p = LUCENT_RENDER_PLATFORM;
#if defined(__x86_64__) && defined(__GNUC__)
    p += __builtin_cpu_supports("avx2") ? "-avx2" : "-noavx2";
    p += __builtin_cpu_supports("fma") ? "-fma" : "-nofma";
#endif
    return p;
}
const std::string kPlatform = Platform();

// FNV-1a over the image's float bits.
std::uint64_t HashImage(const ImageRGB& image) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const float v : image.rgb) {
        std::uint32_t bits;
        std::memcpy(&bits, &v, 4);
        for (int b = 0; b < 4; ++b) h = (h ^ ((bits >> (8 * b)) & 0xFF)) * 0x100000001b3ull;
    }
    return h;
}

PointCloud Scene(scene::SceneKind kind, std::size_t points, bool normals) {
    scene::SceneOptions o;
    o.kind = kind, o.points = points, o.seed = 3, o.normals = normals;
    return *scene::GenerateScene(o);
}

// name -> hash of the renders, in a fixed order.
std::map<std::string, std::uint64_t> RenderAll() {
    std::map<std::string, std::uint64_t> hashes;
    auto render = [&](const std::string& name, PointCloud cloud, pipelines::RenderRequest r) {
        r.threads = 2;
        auto result = pipelines::RenderCloud(std::move(cloud), r);
        ASSERT_TRUE(result) << name << ": " << result.error();
        hashes[name] = HashImage(result->image);
    };
    pipelines::RenderRequest natural;
    natural.width = 160, natural.height = 120, natural.repeat = 16, natural.opacity.reset();
    render("building-natural", Scene(scene::SceneKind::Building, 60000, true), natural);
    pipelines::RenderRequest opacity;
    opacity.width = 160, opacity.height = 120, opacity.repeat = 16, opacity.opacity = 0.4;
    opacity.light = *shading::ParseLight("top", shading::LightSpace::World, Eigen::Vector3d::UnitZ());
    render("building-opacity-world-light", Scene(scene::SceneKind::Building, 60000, true), opacity);
    pipelines::RenderRequest ortho = natural;
    ortho.orthographic = true, ortho.pointSizePx = 2.5, ortho.background = {1, 1, 1};
    render("building-ortho-point-size", Scene(scene::SceneKind::Building, 60000, true), ortho);
    pipelines::RenderRequest odd;
    odd.width = 97, odd.height = 131, odd.repeat = 7, odd.pointSizePx = 1.7, odd.opacity = 0.5;
    render("cube-odd-size-estimated-normals", Scene(scene::SceneKind::Cube, 20000, false), odd);
    return hashes;
}

std::map<std::string, std::uint64_t> Stored() {
    std::map<std::string, std::uint64_t> stored;
    std::ifstream in(kHashFile);
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream fields(line);
        std::string platform, name, hex;
        if (line.empty() || line[0] == '#' || !(fields >> platform >> name >> hex) || platform != kPlatform) continue;
        stored[name] = std::stoull(hex, nullptr, 16);
    }
    return stored;
}

TEST(RenderHashes, SmallRendersAreBitForBitTheStoredOnes) {
    const auto hashes = RenderAll();
    if (std::getenv("LUCENT_UPDATE_RENDER_HASHES")) {
        // Keep the other platforms' lines, replace this platform's.
        std::ifstream in(kHashFile);
        std::string kept, line;
        while (std::getline(in, line))
            if (line.rfind(kPlatform + " ", 0) != 0) kept += line + "\n";
        std::ofstream out(kHashFile);
        out << kept;
        for (const auto& [name, h] : hashes) out << fmt::format("{} {} {:016x}\n", kPlatform, name, h);
        GTEST_SKIP() << "wrote " << hashes.size() << " hashes for " << kPlatform << " to " << kHashFile;
    }
    const auto stored = Stored();
    if (stored.empty()) {
        std::string lines;
        for (const auto& [name, h] : hashes) lines += fmt::format("{} {} {:016x}\n", kPlatform, name, h);
        GTEST_SKIP() << "no stored hashes for platform " << kPlatform << "; to add them:\n" << lines;
    }
    for (const auto& [name, h] : hashes) {
        ASSERT_TRUE(stored.count(name)) << name << " has no stored hash for " << kPlatform;
        EXPECT_EQ(fmt::format("{:016x}", stored.at(name)), fmt::format("{:016x}", h))
            << name << " changed: if on purpose, rerun with LUCENT_UPDATE_RENDER_HASHES=1 and commit " << kHashFile;
    }
}

}  // namespace
}  // namespace lucent
