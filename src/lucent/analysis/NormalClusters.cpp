#include "lucent/analysis/NormalClusters.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>

#include <Eigen/Eigenvalues>

namespace lucent::analysis {
namespace {

constexpr int kFaceBins = 24;                       // per side of each cube face
constexpr int kBins = 3 * kFaceBins * kFaceBins;    // three faces cover the half-sphere
constexpr double kBinRadiusDegrees = 3.0;           // a bin's centre to its farthest normal, at most
constexpr int kRefineRounds = 3;

double Radians(double degrees) { return degrees * std::numbers::pi / 180; }

// The normal with its largest component made positive, on the cube face of that axis.
int BinOf(const Eigen::Vector3f& n) {
    int face = 0;
    n.cwiseAbs().maxCoeff(&face);
    const float major = n[face];
    const float a = n[(face + 1) % 3] / major, b = n[(face + 2) % 3] / major;  // in [-1, 1]; sign of major cancels
    const auto cell = [](float t) { return std::clamp(int((t + 1) * 0.5f * kFaceBins), 0, kFaceBins - 1); };
    return (face * kFaceBins + cell(a)) * kFaceBins + cell(b);
}

Eigen::Vector3d BinCentre(int bin) {
    const int face = bin / (kFaceBins * kFaceBins), ia = (bin / kFaceBins) % kFaceBins, ib = bin % kFaceBins;
    Eigen::Vector3d v;
    v[face] = 1;
    v[(face + 1) % 3] = (ia + 0.5) / kFaceBins * 2 - 1;
    v[(face + 2) % 3] = (ib + 0.5) / kFaceBins * 2 - 1;
    return v.normalized();
}

// Bin centres and, for each bin, the bins within the angle of it (either sign): fixed for
// a given angle, so made once per process (3 million dot products).
struct BinTable {
    double cosAngle = 2;
    std::vector<Eigen::Vector3d> centre;
    std::vector<std::vector<int>> neighbours;
};

const BinTable& Bins(double cosAngle) {
    static std::mutex mutex;
    static BinTable table;
    std::lock_guard lock(mutex);
    if (table.cosAngle != cosAngle) {
        table.cosAngle = cosAngle;
        table.centre.resize(kBins);
        for (int b = 0; b < kBins; ++b) table.centre[std::size_t(b)] = BinCentre(b);
        table.neighbours.assign(kBins, {});
        for (int b = 0; b < kBins; ++b)
            for (int c = 0; c < kBins; ++c)
                if (std::abs(table.centre[std::size_t(b)].dot(table.centre[std::size_t(c)])) >= cosAngle)
                    table.neighbours[std::size_t(b)].push_back(c);
    }
    return table;
}

}  // namespace

NormalClusters ClusterNormals(const SurfaceSample& s, const ClusterOptions& options) {
    NormalClusters out;
    const std::size_t n = s.Size();
    out.member.assign(n, -1);
    if (n == 0 || !(s.totalWeight > 0)) return out;
    const double cosAngle = std::cos(Radians(options.angleDegrees));
    const double cosMerge = std::cos(Radians(2 * options.angleDegrees));
    const double cosCandidate = std::cos(Radians(options.angleDegrees + kBinRadiusDegrees));

    // The points of each bin (counting sort) and each bin's weight.
    std::vector<int> binOf(n);
    std::vector<std::size_t> binStart(kBins + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++binStart[std::size_t(binOf[i] = BinOf(s.normal[i])) + 1];
    for (int b = 0; b < kBins; ++b) binStart[std::size_t(b) + 1] += binStart[std::size_t(b)];
    std::vector<std::uint32_t> byBin(n);
    {
        std::vector<std::size_t> cursor(binStart.begin(), binStart.end() - 1);
        for (std::size_t i = 0; i < n; ++i) byBin[cursor[std::size_t(binOf[i])]++] = std::uint32_t(i);
    }
    std::vector<double> binWeight(kBins, 0);
    for (std::size_t i = 0; i < n; ++i) binWeight[std::size_t(binOf[i])] += s.weight[i];

    const BinTable& table = Bins(cosAngle);
    const std::vector<Eigen::Vector3d>& centre = table.centre;
    const std::vector<std::vector<int>>& neighbours = table.neighbours;

    // The unassigned points whose bins may hold normals within the angle of d.
    const auto forCandidates = [&](const Eigen::Vector3d& d, auto&& visit) {
        for (int b = 0; b < kBins; ++b) {
            if (std::abs(centre[std::size_t(b)].dot(d)) < cosCandidate) continue;
            for (std::size_t k = binStart[std::size_t(b)]; k < binStart[std::size_t(b) + 1]; ++k) {
                const std::uint32_t i = byBin[k];
                if (out.member[i] < 0 && std::abs(s.normal[i].cast<double>().dot(d)) >= cosAngle) visit(i);
            }
        }
    };

    for (int round = 0; int(out.axis.size()) < options.maxDirections && round < 4 * options.maxDirections; ++round) {
        int peak = -1;
        double peakWeight = 0;
        for (int b = 0; b < kBins; ++b) {
            double w = 0;
            for (int c : neighbours[std::size_t(b)]) w += binWeight[std::size_t(c)];
            if (w > peakWeight) peakWeight = w, peak = b;
        }
        if (peak < 0 || peakWeight < options.minFraction * s.totalWeight) break;

        Eigen::Vector3d d = centre[std::size_t(peak)];
        for (int r = 0; r < kRefineRounds; ++r) {
            Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
            forCandidates(d, [&](std::uint32_t i) {
                const Eigen::Vector3d v = s.normal[i].cast<double>();
                scatter += double(s.weight[i]) * v * v.transpose();
            });
            if (!(scatter.trace() > 0)) break;
            Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter);
            d = eigen.eigenvectors().col(2).normalized();
        }

        // A fringe of an earlier direction joins it; otherwise a new direction.
        int target = int(out.axis.size());
        for (std::size_t k = 0; k < out.axis.size(); ++k)
            if (std::abs(out.axis[k].dot(d)) >= cosMerge) { target = int(k); break; }
        double taken = 0;
        std::vector<std::uint32_t> members;
        forCandidates(d, [&](std::uint32_t i) { members.push_back(i); });
        for (std::uint32_t i : members) {
            out.member[i] = std::int8_t(target);
            taken += s.weight[i];
            binWeight[std::size_t(binOf[i])] -= s.weight[i];
        }
        if (taken <= 0) break;
        if (target < int(out.axis.size())) {
            out.fraction[std::size_t(target)] += taken / s.totalWeight;
            continue;
        }
        if (taken < options.minFraction * s.totalWeight) {
            // Too small to be a direction: its points stay out, and so does the search.
            for (std::uint32_t i : members) out.member[i] = -1;
            break;
        }
        out.axis.push_back(d);
        out.fraction.push_back(taken / s.totalWeight);
    }
    out.members.resize(out.axis.size());
    for (std::size_t i = 0; i < n; ++i)
        if (out.member[i] >= 0) out.members[std::size_t(out.member[i])].push_back(std::uint32_t(i));
    return out;
}

}  // namespace lucent::analysis
