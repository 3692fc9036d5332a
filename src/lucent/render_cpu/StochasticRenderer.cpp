#include "lucent/render_cpu/StochasticRenderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include <omp.h>

#include "lucent/core/Check.h"
#include "lucent/core/LargeVector.h"
#include "lucent/core/Random.h"

namespace lucent::render_cpu {
namespace {

constexpr float kEmpty = std::numeric_limits<float>::infinity();
constexpr float kColourScale = 65535.f;  // shaded colour as 16-bit fixed point

// Per-frame constants of the splat loop, all float, derived once from FrameSettings.
struct SplatConstants {
    camera::PixelProjection proj;
    Eigen::Vector3f light;     // world, unit, toward the light
    Eigen::Vector3f background;
    float kd, ka;
    bool shade;
    float sideScale;           // perspective: a = sideScale / depth; ortho: a = sideScale
    float nearDepth;
    int maxSplat;
    int width, height;
    std::uint64_t seed;
};

SplatConstants MakeConstants(const SplatBuffer& buffer, const FrameSettings& s) {
    SplatConstants c;
    c.proj = camera::MakePixelProjection(s.camera, buffer.origin);
    c.light = s.shading.lightWorld.normalized();
    c.background = s.shading.background;
    c.kd = s.shading.kd, c.ka = s.shading.ka;
    c.shade = s.shading.enabled && buffer.hasNormals;
    const double side = std::sqrt(std::max(s.crossSection, 0.0));
    c.sideScale = float(s.camera.orthographic ? side * c.proj.pxPerWorld : side * c.proj.focalPx);
    c.nearDepth = float(1e-6 * std::max(s.camera.LookAtDistance(), 1e-30));
    c.maxSplat = std::max(1, s.maxSplatPx);
    c.width = s.camera.width, c.height = s.camera.height;
    c.seed = s.seed;
    return c;
}

// The 64-bit packed shaded colour of one splat: 16 bits per channel (Eqs. 2, 6, 7).
inline std::uint64_t ShadedColour(const Splat& p, const Eigen::Vector3f& toPoint, const Eigen::Vector3f& viewDir,
                                  bool perspective, const SplatConstants& c) {
    float k = 1.f;
    if (c.shade) {
        if (p.n[0] == 0 && p.n[1] == 0 && p.n[2] == 0) {
            k = c.ka;  // no normal: stray points stay dim
        } else {
            const Eigen::Vector3f n(float(p.n[0]), float(p.n[1]), float(p.n[2]));
            // Eq. 2: flip n so that n.(e - p) > 0; orthographic: n.(-d) > 0.
            const float facing = perspective ? n.dot(toPoint) : n.dot(viewDir);
            const float lDotN = (facing > 0.f ? -1.f : 1.f) * c.light.dot(n) * (1.f / 32767.f);
            k = shading::LambertK(c.kd, c.ka, lDotN);
        }
    }
    const Eigen::Vector3f org(float(Red(p.rgba)), float(Green(p.rgba)), float(Blue(p.rgba)));
    const Eigen::Vector3f col = shading::ShadeColour(k, org * (1.f / 255.f), c.background);
    auto q = [](float v) { return std::uint64_t(std::clamp(v, 0.f, 1.f) * kColourScale + 0.5f); };
    return q(col.x()) | q(col.y()) << 16 | q(col.z()) << 32;
}

// Side k of the k x k square: floor(a) or ceil(a), chosen so that E[k^2] = a^2.
inline int SplatSide(float a, std::uint64_t bits, int maxSplat) {
    if (a >= float(maxSplat)) return maxSplat;
    const float lo = std::floor(a);
    const float pHigh = (a * a - lo * lo) / (2.f * lo + 1.f);
    return int(lo) + (UnitFloat(bits) < pHigh ? 1 : 0);
}

// A depth and colour target the size of the image. `touched` lists the pixels written
// since the last Flush, so clearing costs what was drawn, not the frame size.
struct Target {
    LargeVector<float> depth;
    LargeVector<std::uint64_t> colour;
    std::vector<std::uint32_t> touched;
    std::size_t writes = 0;

    void Allocate(std::size_t pixels) {
        if (depth.size() != pixels) {
            depth.assign(pixels, kEmpty);
            colour.assign(pixels, 0);
        }
        touched.clear();
    }
};

// Draws splats [begin, end) of the buffer as drawn in `subset` into `t`. `preshaded`
// holds each splat's shaded colour for this frame, or is null to shade here.
template <bool kPerspective>
void DrawRange(const SplatBuffer& buffer, std::size_t begin, std::size_t end, int subset, const SplatConstants& c,
               const std::uint64_t* preshaded, Target& t) {
    const auto& pr = c.proj;
    const Eigen::Vector3f viewDir = pr.forward;
    const std::size_t width = std::size_t(c.width);
    for (std::size_t idx = begin; idx < end; ++idx) {
        const Splat& p = buffer.splats[idx];
        const Eigen::Vector3f d = Eigen::Vector3f(p.x, p.y, p.z) - pr.eye;  // eye to point
        const float depth = d.dot(pr.forward);
        if (kPerspective && depth <= c.nearDepth) continue;
        float sx, sy, a;
        if constexpr (kPerspective) {
            const float inv = 1.f / depth;
            sx = pr.cx + pr.focalPx * d.dot(pr.right) * inv;
            sy = pr.cy - pr.focalPx * d.dot(pr.up) * inv;
            a = c.sideScale * inv;
        } else {
            sx = pr.cx + pr.pxPerWorld * d.dot(pr.right);
            sy = pr.cy - pr.pxPerWorld * d.dot(pr.up);
            a = c.sideScale;
        }
        // Cheap reject before the hash: the square cannot reach the image.
        const float reach = float(c.maxSplat);
        if (!(sx > -reach && sy > -reach && sx < float(c.width) + reach && sy < float(c.height) + reach)) continue;
        const int k = SplatSide(a, HashIndex(c.seed, idx, std::uint64_t(subset) + 2), c.maxSplat);
        if (k == 0) continue;
        const int x0 = int(std::floor(sx - 0.5f * float(k) + 0.5f));
        const int y0 = int(std::floor(sy - 0.5f * float(k) + 0.5f));
        const int xa = std::max(x0, 0), xb = std::min(x0 + k, c.width);
        const int ya = std::max(y0, 0), yb = std::min(y0 + k, c.height);
        if (xa >= xb || ya >= yb) continue;
        const std::uint64_t colour = preshaded ? preshaded[idx] : ShadedColour(p, d, viewDir, kPerspective, c);
        for (int yy = ya; yy < yb; ++yy) {
            const std::size_t row = std::size_t(yy) * width;
            for (int xx = xa; xx < xb; ++xx) {
                const std::size_t px = row + std::size_t(xx);
                if (depth < t.depth[px]) {
                    if (t.depth[px] == kEmpty) t.touched.push_back(std::uint32_t(px));
                    t.depth[px] = depth;
                    t.colour[px] = colour;
                    ++t.writes;
                }
            }
        }
    }
}

void DrawRangeAnyCamera(const SplatBuffer& buffer, std::size_t begin, std::size_t end, int subset,
                        const SplatConstants& c, const std::uint64_t* preshaded, Target& t) {
    if (c.proj.orthographic) DrawRange<false>(buffer, begin, end, subset, c, preshaded, t);
    else DrawRange<true>(buffer, begin, end, subset, c, preshaded, t);
}

// Every splat's shaded colour for one frame: shading depends on the point, the eye and
// the light, not on the subset, so a point drawn in m subsets is shaded once, not m times.
void ShadeAll(const SplatBuffer& buffer, const SplatConstants& c, int threads, LargeVector<std::uint64_t>& out) {
    out.resize(buffer.splats.size());
    const bool perspective = !c.proj.orthographic;
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t i = 0; i < buffer.splats.size(); ++i) {
        const Splat& p = buffer.splats[i];
        out[i] = ShadedColour(p, Eigen::Vector3f(p.x, p.y, p.z) - c.proj.eye, c.proj.forward, perspective, c);
    }
}

int ThreadCount(int requested) { return requested > 0 ? requested : omp_get_max_threads(); }

}  // namespace

struct StochasticRenderer::Scratch {
    Target target;
    // Integer sums of the subset images: R, G, B (16-bit units) and subsets covering.
    LargeVector<std::uint32_t> sums;  // 4 per pixel
};

double DefaultCrossSection(const camera::Camera& camera, double pointSizePx) {
    const double side = pointSizePx * camera.PixelFootprintAt(camera.LookAtDistance());
    return side * side;
}

StochasticRenderer::StochasticRenderer(const SplatBuffer& buffer) : buffer_(buffer) {}
StochasticRenderer::~StochasticRenderer() = default;

void StochasticRenderer::Begin(const FrameSettings& settings) {
    settings_ = settings;
    const std::size_t pixels = std::size_t(settings.camera.width) * std::size_t(settings.camera.height);
    LUCENT_CHECK(pixels < std::numeric_limits<std::uint32_t>::max());
    scratch_.resize(std::size_t(ThreadCount(settings.threads)));
    for (auto& s : scratch_) {
        s.target.Allocate(pixels);
        s.sums.assign(pixels * 4, 0u);
    }
    subsetsDone_ = 0;
    stats_ = {};
    // Pre-shading pays when points are drawn in several subsets on average.
    shaded_.clear();
    if (double(buffer_.DrawCount()) > 1.5 * double(buffer_.splats.size()))
        ShadeAll(buffer_, MakeConstants(buffer_, settings_), int(scratch_.size()), shaded_);
}

void StochasticRenderer::RenderSubsets(int first, int count, const ProgressFn& progress) {
    const SplatConstants c = MakeConstants(buffer_, settings_);
    const int last = std::min(first + count, buffer_.repeat);
    // 16-bit colour x L_R must fit the 32-bit sums.
    LUCENT_CHECK(buffer_.repeat <= 65536);
    std::atomic<int> finished{0};
    std::mutex progressMutex;
    std::atomic<std::size_t> draws{0};
    const int total = last - first;
#pragma omp parallel num_threads(int(scratch_.size()))
    {
        Scratch& s = scratch_[std::size_t(omp_get_thread_num())];
        std::size_t myDraws = 0;
#pragma omp for schedule(dynamic, 1)
        for (int j = first; j < last; ++j) {
            buffer_.ForEachRangeOfSubset(j, [&](std::size_t b, std::size_t e) {
                DrawRangeAnyCamera(buffer_, b, e, j, c, shaded_.empty() ? nullptr : shaded_.data(), s.target);
                myDraws += e - b;
            });
            // Sum and clear only the pixels this subset wrote.
            for (const std::uint32_t px : s.target.touched) {
                const std::uint64_t col = s.target.colour[px];
                std::uint32_t* sum = &s.sums[std::size_t(px) * 4];
                sum[0] += std::uint32_t(col & 0xFFFF);
                sum[1] += std::uint32_t((col >> 16) & 0xFFFF);
                sum[2] += std::uint32_t((col >> 32) & 0xFFFF);
                sum[3] += 1;
                s.target.depth[px] = kEmpty;
            }
            s.target.touched.clear();
            const int done = ++finished;
            if (progress) {
                std::lock_guard lock(progressMutex);
                progress("rendering subsets", double(done) / double(total));
            }
        }
        draws += myDraws;
    }
    for (auto& s : scratch_) {
        stats_.pixelWrites += s.target.writes;
        s.target.writes = 0;
    }
    stats_.draws += draws;
    subsetsDone_ += std::max(total, 0);
}

ImageRGB StochasticRenderer::Resolve() const {
    const int width = settings_.camera.width, height = settings_.camera.height;
    ImageRGB image(width, height);
    const std::size_t pixels = std::size_t(width) * std::size_t(height);
    const double subsets = double(std::max(subsetsDone_, 1));
    const Eigen::Vector3d bg = settings_.shading.background.cast<double>();
#pragma omp parallel for schedule(static) num_threads(int(std::max<std::size_t>(scratch_.size(), 1)))
    for (std::size_t px = 0; px < pixels; ++px) {
        std::uint64_t sum[4] = {0, 0, 0, 0};
        for (const auto& s : scratch_)
            for (int ch = 0; ch < 4; ++ch) sum[ch] += s.sums[px * 4 + std::size_t(ch)];
        const double uncovered = double(subsetsDone_ > 0 ? std::uint64_t(subsetsDone_) - sum[3] : 1);
        for (int ch = 0; ch < 3; ++ch)
            image.rgb[px * 3 + std::size_t(ch)] =
                float((double(sum[ch]) / double(kColourScale) + uncovered * bg[ch]) / subsets);
    }
    return image;
}

ImageRGB StochasticRenderer::Render(const FrameSettings& settings, const ProgressFn& progress) {
    Begin(settings);
    RenderSubsets(0, buffer_.repeat, progress);
    return Resolve();
}

ImageRGB RenderOpaque(const SplatBuffer& buffer, const FrameSettings& settings, RenderStats* stats) {
    const SplatConstants c = MakeConstants(buffer, settings);
    const std::size_t pixels = std::size_t(c.width) * std::size_t(c.height);
    const int threads = ThreadCount(settings.threads);
    std::vector<Target> targets(static_cast<std::size_t>(threads));
    const std::size_t n = buffer.splats.size();
#pragma omp parallel num_threads(threads)
    {
        const int t = omp_get_thread_num();
        Target& target = targets[std::size_t(t)];
        target.Allocate(pixels);
        // Contiguous slices keep the Morton order within each thread's share.
        const std::size_t begin = n * std::size_t(t) / std::size_t(threads);
        const std::size_t end = n * std::size_t(t + 1) / std::size_t(threads);
        DrawRangeAnyCamera(buffer, begin, end, 0, c, nullptr, target);
    }
    // Nearest wins across threads; ties go to the smaller colour so the result does not
    // depend on the thread count.
    ImageRGB image(c.width, c.height);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t px = 0; px < pixels; ++px) {
        float best = kEmpty;
        std::uint64_t colour = 0;
        for (const auto& t : targets) {
            if (t.depth[px] < best || (t.depth[px] == best && best != kEmpty && t.colour[px] < colour)) {
                best = t.depth[px];
                colour = t.colour[px];
            }
        }
        for (int ch = 0; ch < 3; ++ch)
            image.rgb[px * 3 + std::size_t(ch)] =
                best == kEmpty ? c.background[ch] : float((colour >> (16 * ch)) & 0xFFFF) / kColourScale;
    }
    if (stats) {
        stats->draws = n;
        stats->pixelWrites = 0;
        for (const auto& t : targets) stats->pixelWrites += t.writes;
    }
    return image;
}

}  // namespace lucent::render_cpu
