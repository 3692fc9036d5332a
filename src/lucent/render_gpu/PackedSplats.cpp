#include "lucent/render_gpu/PackedSplats.h"

#include <algorithm>
#include <cmath>

namespace lucent::render_gpu {
namespace {

std::int16_t Snorm16(float v) { return std::int16_t(std::lround(std::clamp(v, -1.f, 1.f) * 32767.f)); }

}  // namespace

std::array<std::int16_t, 2> OctEncode(const Eigen::Vector3f& n) {
    const float l1 = std::abs(n.x()) + std::abs(n.y()) + std::abs(n.z());
    float u = n.x() / l1, v = n.y() / l1;
    if (n.z() < 0.f) {  // fold the lower hemisphere over the diagonals
        const float fu = (1.f - std::abs(v)) * (u >= 0.f ? 1.f : -1.f);
        const float fv = (1.f - std::abs(u)) * (v >= 0.f ? 1.f : -1.f);
        u = fu, v = fv;
    }
    return {Snorm16(u), Snorm16(v)};
}

Eigen::Vector3f OctDecode(std::int16_t su, std::int16_t sv) {
    const float u = std::max(float(su) / 32767.f, -1.f), v = std::max(float(sv) / 32767.f, -1.f);
    Eigen::Vector3f n(u, v, 1.f - std::abs(u) - std::abs(v));
    const float t = std::max(-n.z(), 0.f);
    n.x() += n.x() >= 0.f ? -t : t;
    n.y() += n.y() >= 0.f ? -t : t;
    return n.normalized();
}

PackedSplats PackSplats(const spbr::SplatBuffer& buffer) {
    PackedSplats out;
    const std::size_t n = buffer.splats.size();
    out.splats.resize(n);
    out.drawKeys.resize(n);
    out.chunks.resize((n + kChunkPoints - 1) / kChunkPoints);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
#pragma omp parallel for schedule(dynamic, 16)
    for (std::size_t c = 0; c < out.chunks.size(); ++c) {
        const std::size_t begin = c * kChunkPoints, end = std::min(n, begin + kChunkPoints);
        Eigen::Vector3f cmin = Eigen::Vector3f::Constant(INFINITY), cmax = Eigen::Vector3f::Constant(-INFINITY);
        for (std::size_t i = begin; i < end; ++i) {
            const auto& s = buffer.splats[i];
            const Eigen::Vector3f p(s.x, s.y, s.z);
            cmin = cmin.cwiseMin(p), cmax = cmax.cwiseMax(p);
        }
        const Eigen::Vector3f step = ((cmax - cmin) / 65535.f).cwiseMax(Eigen::Vector3f::Constant(1e-30f));
        ChunkBox& box = out.chunks[c];
        for (int d = 0; d < 3; ++d) box.min[d] = cmin[d], box.step[d] = step[d];
        box.min[3] = box.step[3] = 0.f;
        for (std::size_t i = begin; i < end; ++i) {
            const auto& s = buffer.splats[i];
            PackedSplat& p = out.splats[i];
            const float v[3] = {s.x, s.y, s.z};
            for (int d = 0; d < 3; ++d)
                p.position[d] = std::uint16_t(std::clamp(std::lround((v[d] - cmin[d]) / step[d]), 0L, 65535L));
            const bool hasNormal = s.n[0] != 0 || s.n[1] != 0 || s.n[2] != 0;
            p.position[3] = hasNormal ? 1 : 0;
            const auto oct = hasNormal ? OctEncode(Eigen::Vector3f(float(s.n[0]), float(s.n[1]), float(s.n[2])).normalized())
                                       : std::array<std::int16_t, 2>{0, 0};
            p.octNormal[0] = oct[0], p.octNormal[1] = oct[1];
            p.rgba = s.rgba;
            out.drawKeys[i] = s.drawKey;
        }
    }
    for (const ChunkBox& box : out.chunks)
        for (int d = 0; d < 3; ++d)
            lo[d] = std::min(lo[d], box.min[d]), hi[d] = std::max(hi[d], box.min[d] + 65535.f * box.step[d]);
    if (n) out.boundsMin = lo, out.boundsMax = hi;
    return out;
}

Eigen::Vector3f DecodePosition(const PackedSplats& packed, std::size_t index) {
    const ChunkBox& box = packed.chunks[index >> kChunkShift];
    const PackedSplat& p = packed.splats[index];
    Eigen::Vector3f v;
    for (int d = 0; d < 3; ++d) v[d] = box.min[d] + float(p.position[d]) * box.step[d];
    return v;
}

}  // namespace lucent::render_gpu
