#include "lucent/spbr/Picking.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lucent/spbr/SplatRules.h"

namespace lucent::spbr {
namespace {

struct Hit {
    float depth = std::numeric_limits<float>::infinity();
    std::size_t index = 0;
};

}  // namespace

PickResult PickLayers(const SplatBuffer& buffer, const FrameSettings& frame, int px, int py,
                      double neighbourRadius, int slackPx) {
    PickResult result;
    const SplatConstants c = MakeSplatConstants(buffer, frame);
    const auto& pr = c.proj;
    const double side = std::sqrt(std::max(frame.crossSection, 0.0));
    const int maxSplat = c.maxSplat;
    std::vector<Hit> hits(std::size_t(buffer.repeat));

#pragma omp parallel for schedule(dynamic, 1)
    for (int j = 0; j < buffer.repeat; ++j) {
        const SplatSizeDraw draw(c.seed, j);
        Hit best;
        buffer.ForEachRangeOfSubset(j, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                const auto& p = buffer.splats[i];
                const Eigen::Vector3f d = Eigen::Vector3f(p.x, p.y, p.z) - pr.eye;
                const float depth = d.dot(pr.forward);
                if (depth >= best.depth) continue;
                float sx, sy, a;
                if (pr.orthographic) {
                    sx = pr.cx + pr.pxPerWorld * d.dot(pr.right), sy = pr.cy - pr.pxPerWorld * d.dot(pr.up);
                    a = c.sideScale;
                } else {
                    if (depth <= c.nearDepth) continue;
                    const float inv = 1.f / depth;
                    sx = pr.cx + pr.focalPx * d.dot(pr.right) * inv, sy = pr.cy - pr.focalPx * d.dot(pr.up) * inv;
                    a = c.sideScale * inv;
                }
                const float reach = float(maxSplat + slackPx);
                if (std::abs(sx - (float(px) + 0.5f)) > reach || std::abs(sy - (float(py) + 0.5f)) > reach)
                    continue;
                const int k = DrawnSide(SplatSideFor(a, float(maxSplat)), draw(p.drawKey));
                if (k == 0) continue;
                const int x0 = int(SquareStart(sx, float(k))), y0 = int(SquareStart(sy, float(k)));
                if (px + slackPx >= x0 && px - slackPx < x0 + k && py + slackPx >= y0 && py - slackPx < y0 + k)
                    best = {depth, i};
            }
        });
        hits[std::size_t(j)] = best;
    }
    std::erase_if(hits, [](const Hit& h) { return !std::isfinite(h.depth); });
    if (hits.empty()) return result;
    std::sort(hits.begin(), hits.end(), [](const Hit& a, const Hit& b) { return a.depth < b.depth; });

    // A new layer where consecutive winners are further apart in depth than a few point
    // sides (or 0.5% of the depth): the spread of one surface across one pixel is less.
    const Eigen::Vector3d forward = frame.camera.Forward();
    std::vector<std::vector<std::size_t>> members;
    for (std::size_t h = 0; h < hits.size(); ++h) {
        const double gap = h ? double(hits[h].depth - hits[h - 1].depth) : 0;
        if (h == 0 || gap > std::max(4.0 * side, 0.005 * double(hits[h].depth))) members.emplace_back();
        members.back().push_back(h);
    }
    const double radius = neighbourRadius > 0 ? neighbourRadius : 8.0 * side;
    for (const auto& layerHits : members) {
        PickedLayer layer;
        layer.subsetsWon = int(layerHits.size());
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (const std::size_t h : layerHits) {
            const auto& p = buffer.splats[hits[h].index];
            sum += Eigen::Vector3d(p.x, p.y, p.z);
            layer.depth += hits[h].depth;
        }
        const Eigen::Vector3d local = sum / double(layerHits.size());
        layer.depth /= double(layerHits.size());
        layer.position = buffer.origin + local;
        layer.normal = Eigen::Vector3d::Zero();
        result.layers.push_back(layer);
    }
    // Neighbourhood-averaged eye-facing normals: one pass over the stored points.
    if (buffer.hasNormals) {
        const Eigen::Vector3d eyeLocal = frame.camera.eye - buffer.origin;
        const double r2 = radius * radius;
        for (auto& layer : result.layers) {
            const Eigen::Vector3d centre = layer.position - buffer.origin;
            double nx = 0, ny = 0, nz = 0;
#pragma omp parallel for schedule(static) reduction(+ : nx, ny, nz)
            for (std::size_t i = 0; i < buffer.splats.size(); ++i) {
                const auto& p = buffer.splats[i];
                const Eigen::Vector3d q(p.x, p.y, p.z);
                if ((q - centre).squaredNorm() > r2) continue;
                if (p.n[0] == 0 && p.n[1] == 0 && p.n[2] == 0) continue;
                Eigen::Vector3d n(p.n[0], p.n[1], p.n[2]);
                n.normalize();
                const double facing = frame.camera.orthographic ? n.dot(-forward) : n.dot(eyeLocal - q);
                if (facing < 0) n = -n;  // Eq. 2
                nx += n.x(), ny += n.y(), nz += n.z();
            }
            const Eigen::Vector3d n(nx, ny, nz);
            if (n.norm() > 0) layer.normal = n.normalized();
        }
    }
    result.mostContributing = 0;
    for (std::size_t l = 1; l < result.layers.size(); ++l)
        if (result.layers[l].subsetsWon > result.layers[std::size_t(result.mostContributing)].subsetsWon)
            result.mostContributing = int(l);
    return result;
}

}  // namespace lucent::spbr
