#include "lucent/scene/SurfaceSampler.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>
#include <random>

#include <fmt/core.h>
#include <omp.h>

#include "lucent/core/Random.h"

namespace lucent::scene {
namespace {

// The standard's distributions are implementation-defined; these are not, so a seed
// gives the same cloud with any standard library.
struct Random {
    std::mt19937_64 engine;
    explicit Random(std::uint64_t seed) : engine(seed) {}
    double Uniform() { return double(engine() >> 11) * 0x1.0p-53; }  // [0, 1)
    double Gaussian() {                                               // Box-Muller
        const double u1 = 1.0 - Uniform();                           // (0, 1]
        const double u2 = Uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
};

double DistanceSquaredToBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    const Eigen::Vector3d d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
    return d.squaredNorm();
}

// What the hot loop needs per surface, precomputed once.
struct PreparedSurface {
    Eigen::Vector3d corner, edgeU, edgeV, normal;
    bool triangle;
    double maxWeight;  // upper bound of the density weight over the surface
    Material material;
};

class DensityWeight {
public:
    explicit DensityWeight(const ScanDensity& d)
        : stations_(d.stationsM), radiusSquared_(d.fullDensityRadiusM * d.fullDensityRadiusM), floor_(d.floorWeight) {}

    bool Uniform() const { return stations_.empty(); }

    double At(const Eigen::Vector3d& p) const {
        double w = floor_;
        for (const auto& s : stations_) w += std::min(1.0, radiusSquared_ / std::max((p - s).squaredNorm(), 1e-12));
        return w;
    }

    // The surface lies inside its bounding box, so no point of it is nearer a station
    // than the box is: this bounds At() from above over the whole surface.
    double Bound(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
        double w = floor_;
        for (const auto& s : stations_) w += std::min(1.0, radiusSquared_ / std::max(DistanceSquaredToBox(s, lo, hi), 1e-12));
        return w;
    }

private:
    std::vector<Eigen::Vector3d> stations_;
    double radiusSquared_, floor_;
};

// A tone in [-1, 1] fixed by an integer (the index of a floor board).
double HashTone(std::int64_t i) {
    return double(HashIndex(0x51A4B5ull, std::uint64_t(i)) >> 11) * 0x1.0p-52 - 1.0;
}

double PatternTone(const Material& m, const Eigen::Vector3d& p) {
    if (m.pattern == Pattern::Solid) return 1.0;
    const double along = m.stripeDir.dot(p) / m.periodM;
    const double row = std::floor(along);
    const double frac = along - row;
    if (m.pattern == Pattern::Planks) {
        if (frac < 0.04) return 0.6;  // the seam between boards
        return 1.0 + 0.12 * HashTone(std::int64_t(row));
    }
    return 0.78 + 0.3 * frac;  // Courses: each tile row darkest where the next overlaps it
}

std::uint32_t Shade(std::uint32_t rgba, double tone) {
    auto channel = [tone](std::uint8_t c) {
        return std::uint8_t(std::clamp(std::lround(double(c) * tone), 0l, 255l));
    };
    return PackRgb(channel(Red(rgba)), channel(Green(rgba)), channel(Blue(rgba)));
}

}  // namespace

Result<PointCloud> SampleSurfaces(const SceneDescription& scene, const SampleOptions& options,
                                  const ProgressFn& progress) {
    const std::string& name = scene.name;
    if (options.points == 0) return Fail(fmt::format("{}: point count must be positive, got 0", name));
    if (!(options.noiseSigmaM >= 0.0) || !std::isfinite(options.noiseSigmaM))
        return Fail(fmt::format("{}: noise sigma must be a non-negative number of metres, got {}", name, options.noiseSigmaM));
    if (scene.surfaces.empty()) return Fail(fmt::format("{}: scene has no surfaces", name));
    if (options.threads < 0)
        return Fail(fmt::format("{}: thread count must be 0 (all) or positive, got {}", name, options.threads));

    const DensityWeight weight(scene.density);
    std::vector<PreparedSurface> prepared;
    std::vector<double> cumulative;  // proposal: area x weight bound, running sum
    prepared.reserve(scene.surfaces.size());
    cumulative.reserve(scene.surfaces.size());
    double total = 0.0;
    for (std::size_t i = 0; i < scene.surfaces.size(); ++i) {
        const Surface& s = scene.surfaces[i];
        const double area = s.Area();
        if (!(area > 1e-12) || !std::isfinite(area))
            return Fail(fmt::format("{}: surface {} has no area", name, i));
        const bool triangle = s.shape == Shape::Triangle;
        Eigen::Vector3d lo = s.corner.cwiseMin(s.corner + s.edgeU).cwiseMin(s.corner + s.edgeV);
        Eigen::Vector3d hi = s.corner.cwiseMax(s.corner + s.edgeU).cwiseMax(s.corner + s.edgeV);
        if (!triangle) {
            lo = lo.cwiseMin(s.corner + s.edgeU + s.edgeV);
            hi = hi.cwiseMax(s.corner + s.edgeU + s.edgeV);
        }
        const double maxWeight = weight.Uniform() ? 1.0 : weight.Bound(lo, hi);
        prepared.push_back({s.corner, s.edgeU, s.edgeV, s.Normal(), triangle, maxWeight, s.material});
        total += area * maxWeight;
        cumulative.push_back(total);
    }

    const std::size_t n = options.points;
    PointCloud cloud;
    cloud.x.resize(n), cloud.y.resize(n), cloud.z.resize(n);
    cloud.rgba.resize(n);
    if (options.normals) cloud.nx.resize(n), cloud.ny.resize(n), cloud.nz.resize(n);
    cloud.attributes.emplace_back(kPartAttribute, ScalarType::UInt8, n);
    std::uint8_t* part = cloud.attributes.back().As<std::uint8_t>().data();
    float *x = cloud.x.data(), *y = cloud.y.data(), *z = cloud.z.data();
    float *nx = cloud.nx.data(), *ny = cloud.ny.data(), *nz = cloud.nz.data();
    std::uint32_t* rgba = cloud.rgba.data();

    const std::int64_t chunks = std::int64_t((n + kChunkPoints - 1) / kChunkPoints);
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
    const std::string stage = "generating " + name;
    std::atomic<std::int64_t> chunksDone{0};
    const bool uniform = weight.Uniform();
    const double sigma = options.noiseSigmaM, jitter = scene.colourJitter;
    const bool normals = options.normals;

    ReportProgress(progress, stage, 0.0);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::int64_t c = 0; c < chunks; ++c) {
        Random random(HashIndex(options.seed, std::uint64_t(c)));
        const std::size_t begin = std::size_t(c) * kChunkPoints, end = std::min(n, begin + kChunkPoints);
        for (std::size_t i = begin; i < end; ++i) {
            // Rejection sampling: propose a surface by area x weight bound and a uniform
            // point on it, keep it with probability weight / bound.
            const PreparedSurface* s;
            Eigen::Vector3d p;
            for (;;) {
                const double pick = random.Uniform() * total;
                const std::size_t k = std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin());
                s = &prepared[std::min(k, prepared.size() - 1)];
                double a = random.Uniform(), b = random.Uniform();
                if (s->triangle && a + b > 1.0) a = 1.0 - a, b = 1.0 - b;  // fold into the triangle
                p = s->corner + a * s->edgeU + b * s->edgeV;
                if (uniform || random.Uniform() * s->maxWeight < weight.At(p)) break;
            }
            double tone = PatternTone(s->material, p);
            if (sigma > 0.0) p += (sigma * random.Gaussian()) * s->normal;
            if (jitter > 0.0) tone *= 1.0 + jitter * (2.0 * random.Uniform() - 1.0);
            x[i] = float(p.x()), y[i] = float(p.y()), z[i] = float(p.z());
            rgba[i] = tone == 1.0 ? s->material.rgba : Shade(s->material.rgba, tone);
            part[i] = std::uint8_t(s->material.part);
            if (normals) nx[i] = float(s->normal.x()), ny[i] = float(s->normal.y()), nz[i] = float(s->normal.z());
        }
        const std::int64_t done = chunksDone.fetch_add(1) + 1;
        if (omp_get_thread_num() == 0) ReportProgress(progress, stage, double(done) / double(chunks));
    }
    ReportProgress(progress, stage, 1.0);
    return cloud;
}

}  // namespace lucent::scene
