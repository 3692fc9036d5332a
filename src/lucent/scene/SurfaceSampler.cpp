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

// Where density varies, surfaces are proposed in tiles of at most this edge: within a
// metre the 1/d^2 weight changes little, so most proposals are kept.
constexpr double kTileEdgeM = 1.0;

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

// A piece of a surface as the hot loop proposes it: the surface itself, or one tile of
// it where the density varies (a tight weight bound per tile keeps rejections rare).
struct Piece {
    Eigen::Vector3d corner, edgeU, edgeV;
    bool triangle;
    double maxWeight;      // upper bound of the density weight over the piece
    std::uint32_t surface; // index into the scene's surfaces
};

// Cuts a parallelogram into a grid, a triangle into four by its edge midpoints, until no
// edge is longer than maxEdgeM.
void Tile(const Surface& s, std::uint32_t index, double maxEdgeM, std::vector<Piece>& out) {
    if (s.shape == Shape::Parallelogram) {
        const int nu = std::max(1, int(std::ceil(s.edgeU.norm() / maxEdgeM)));
        const int nv = std::max(1, int(std::ceil(s.edgeV.norm() / maxEdgeM)));
        const Eigen::Vector3d du = s.edgeU / nu, dv = s.edgeV / nv;
        for (int i = 0; i < nu; ++i)
            for (int j = 0; j < nv; ++j) out.push_back({s.corner + i * du + j * dv, du, dv, false, 0.0, index});
        return;
    }
    const auto split = [&](auto&& self, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) -> void {
        if (std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()}) <= maxEdgeM) {
            out.push_back({a, b - a, c - a, true, 0.0, index});
            return;
        }
        const Eigen::Vector3d ab = 0.5 * (a + b), bc = 0.5 * (b + c), ca = 0.5 * (c + a);
        self(self, a, ab, ca), self(self, ab, b, bc), self(self, ca, bc, c), self(self, ab, bc, ca);
    };
    split(split, s.corner, s.corner + s.edgeU, s.corner + s.edgeV);
}

// Walker's alias table (Vose's construction): draws index i with probability
// weight[i] / sum in O(1) from one uniform number, where a binary search over thousands
// of tiles cost more than everything else per point.
class AliasTable {
public:
    explicit AliasTable(const std::vector<double>& weight) : entries_(weight.size()) {
        const std::size_t n = weight.size();
        double total = 0.0;
        for (double w : weight) total += w;
        std::vector<double> scaled(n);
        std::vector<std::uint32_t> small, large;
        for (std::size_t i = 0; i < n; ++i) {
            scaled[i] = weight[i] * double(n) / total;
            (scaled[i] < 1.0 ? small : large).push_back(std::uint32_t(i));
        }
        while (!small.empty() && !large.empty()) {
            const std::uint32_t s = small.back(), l = large.back();
            small.pop_back();
            entries_[s] = {scaled[s], l};
            scaled[l] += scaled[s] - 1.0;
            if (scaled[l] < 1.0) large.pop_back(), small.push_back(l);
        }
        for (std::uint32_t i : large) entries_[i] = {1.0, i};
        for (std::uint32_t i : small) entries_[i] = {1.0, i};  // left over by rounding
    }

    // u uniform in [0, 1): its integer part picks a column, the fraction tosses the coin.
    std::size_t Draw(double u) const {
        const double x = u * double(entries_.size());
        const std::size_t i = std::min(std::size_t(x), entries_.size() - 1);
        return x - double(i) < entries_[i].keep ? i : entries_[i].alias;
    }

private:
    struct Entry {
        double keep = 1.0;
        std::uint32_t alias = 0;
    };
    std::vector<Entry> entries_;
};

double PieceArea(const Piece& p) {
    const double a = p.edgeU.cross(p.edgeV).norm();
    return p.triangle ? 0.5 * a : a;
}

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

namespace {

// What every chunk draws from: the surfaces cut into pieces, each proposed by its area
// times its density bound.
struct Proposal {
    DensityWeight weight;
    std::vector<Eigen::Vector3d> normals;  // per surface
    std::vector<Piece> pieces;
    AliasTable pickPiece;
};

Result<Proposal> MakeProposal(const SceneDescription& scene, const SampleOptions& options) {
    const std::string& name = scene.name;
    if (options.points == 0) return Fail(fmt::format("{}: point count must be positive, got 0", name));
    if (!(options.noiseSigmaM >= 0.0) || !std::isfinite(options.noiseSigmaM))
        return Fail(fmt::format("{}: noise sigma must be a non-negative number of metres, got {}", name, options.noiseSigmaM));
    if (scene.surfaces.empty()) return Fail(fmt::format("{}: scene has no surfaces", name));
    if (options.threads < 0)
        return Fail(fmt::format("{}: thread count must be 0 (all) or positive, got {}", name, options.threads));

    const DensityWeight weight(scene.density);
    std::vector<Eigen::Vector3d> normals;
    normals.reserve(scene.surfaces.size());
    std::vector<Piece> pieces;
    for (std::size_t i = 0; i < scene.surfaces.size(); ++i) {
        const Surface& s = scene.surfaces[i];
        const double area = s.Area();
        if (!(area > 1e-12) || !std::isfinite(area)) return Fail(fmt::format("{}: surface {} has no area", name, i));
        normals.push_back(s.Normal());
        if (weight.Uniform())
            pieces.push_back({s.corner, s.edgeU, s.edgeV, s.shape == Shape::Triangle, 1.0, std::uint32_t(i)});
        else
            Tile(s, std::uint32_t(i), kTileEdgeM, pieces);
    }
    std::vector<double> proposal;  // area x weight bound
    proposal.reserve(pieces.size());
    for (Piece& p : pieces) {
        if (!weight.Uniform()) {
            Eigen::Vector3d lo = p.corner.cwiseMin(p.corner + p.edgeU).cwiseMin(p.corner + p.edgeV);
            Eigen::Vector3d hi = p.corner.cwiseMax(p.corner + p.edgeU).cwiseMax(p.corner + p.edgeV);
            if (!p.triangle) {
                lo = lo.cwiseMin(p.corner + p.edgeU + p.edgeV);
                hi = hi.cwiseMax(p.corner + p.edgeU + p.edgeV);
            }
            p.maxWeight = weight.Bound(lo, hi);
        }
        proposal.push_back(PieceArea(p) * p.maxWeight);
    }
    AliasTable pickPiece(proposal);
    return Proposal{weight, std::move(normals), std::move(pieces), std::move(pickPiece)};
}

// The columns of `n` generated points.
PointCloud GeneratedColumns(std::size_t n, bool normals) {
    PointCloud cloud;
    cloud.x.resize(n), cloud.y.resize(n), cloud.z.resize(n);
    cloud.rgba.resize(n);
    if (normals) cloud.nx.resize(n), cloud.ny.resize(n), cloud.nz.resize(n);
    cloud.attributes.emplace_back(kPartAttribute, ScalarType::UInt8, n);
    return cloud;
}

// Chunks [c0, c1) of the n points into `cloud`, chunk c0's first point at row 0.
void FillChunks(const SceneDescription& scene, const Proposal& pr, const SampleOptions& options, std::int64_t c0,
                std::int64_t c1, PointCloud& cloud, const std::function<void(std::int64_t)>& chunkDone) {
    const std::size_t n = options.points;
    std::uint8_t* part = cloud.attributes.back().As<std::uint8_t>().data();
    float *x = cloud.x.data(), *y = cloud.y.data(), *z = cloud.z.data();
    float *nx = cloud.nx.data(), *ny = cloud.ny.data(), *nz = cloud.nz.data();
    std::uint32_t* rgba = cloud.rgba.data();
    const std::size_t base = std::size_t(c0) * kChunkPoints;
    const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
    const bool uniform = pr.weight.Uniform();
    const double sigma = options.noiseSigmaM, jitter = scene.colourJitter;
    const bool wantNormals = options.normals;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::int64_t c = c0; c < c1; ++c) {
        Random random(HashIndex(options.seed, std::uint64_t(c)));
        const std::size_t begin = std::size_t(c) * kChunkPoints, end = std::min(n, begin + kChunkPoints);
        for (std::size_t at = begin; at < end; ++at) {
            const std::size_t i = at - base;
            // Rejection sampling: propose a surface by area x weight bound and a uniform
            // point on it, keep it with probability weight / bound.
            const Piece* piece;
            Eigen::Vector3d p;
            for (;;) {
                piece = &pr.pieces[pr.pickPiece.Draw(random.Uniform())];
                double a = random.Uniform(), b = random.Uniform();
                if (piece->triangle && a + b > 1.0) a = 1.0 - a, b = 1.0 - b;  // fold into the triangle
                p = piece->corner + a * piece->edgeU + b * piece->edgeV;
                if (uniform || random.Uniform() * piece->maxWeight < pr.weight.At(p)) break;
            }
            const Material& material = scene.surfaces[piece->surface].material;
            const Eigen::Vector3d& normal = pr.normals[piece->surface];
            double tone = PatternTone(material, p);
            if (sigma > 0.0) p += (sigma * random.Gaussian()) * normal;
            if (jitter > 0.0) tone *= 1.0 + jitter * (2.0 * random.Uniform() - 1.0);
            x[i] = float(p.x()), y[i] = float(p.y()), z[i] = float(p.z());
            rgba[i] = tone == 1.0 ? material.rgba : Shade(material.rgba, tone);
            part[i] = std::uint8_t(material.part);
            if (wantNormals) nx[i] = float(normal.x()), ny[i] = float(normal.y()), nz[i] = float(normal.z());
        }
        if (chunkDone && omp_get_thread_num() == 0) chunkDone(c);
    }
}

}  // namespace

Result<PointCloud> SampleSurfaces(const SceneDescription& scene, const SampleOptions& options,
                                  const ProgressFn& progress) {
    auto proposal = MakeProposal(scene, options);
    if (!proposal) return Fail(proposal.error());
    const std::size_t n = options.points;
    PointCloud cloud = GeneratedColumns(n, options.normals);
    const std::int64_t chunks = std::int64_t((n + kChunkPoints - 1) / kChunkPoints);
    const std::string stage = "generating " + scene.name;
    std::atomic<std::int64_t> chunksDone{0};
    ReportProgress(progress, stage, 0.0);
    FillChunks(scene, *proposal, options, 0, chunks, cloud, [&](std::int64_t) {
        ReportProgress(progress, stage, double(chunksDone.fetch_add(1) + 1) / double(chunks));
    });
    ReportProgress(progress, stage, 1.0);
    return cloud;
}

Result<void> SampleSurfacesInBlocks(const SceneDescription& scene, const SampleOptions& options,
                                    const std::function<Result<void>(const PointCloud& block)>& visit,
                                    const ProgressFn& progress) {
    auto proposal = MakeProposal(scene, options);
    if (!proposal) return Fail(proposal.error());
    const std::size_t n = options.points;
    const std::int64_t chunks = std::int64_t((n + kChunkPoints - 1) / kChunkPoints);
    const std::string stage = "generating " + scene.name;
    constexpr std::int64_t kBlockChunks = 32;  // 2M points, 58 MB with normals
    PointCloud block;
    ReportProgress(progress, stage, 0.0);
    for (std::int64_t c0 = 0; c0 < chunks; c0 += kBlockChunks) {
        const std::int64_t c1 = std::min(chunks, c0 + kBlockChunks);
        const std::size_t count = std::min(n, std::size_t(c1) * kChunkPoints) - std::size_t(c0) * kChunkPoints;
        if (block.Size() != count) block = GeneratedColumns(count, options.normals);
        FillChunks(scene, *proposal, options, c0, c1, block, {});
        LUCENT_TRY(visit(block));
        ReportProgress(progress, stage, double(c1) / double(chunks));
    }
    return {};
}

}  // namespace lucent::scene
