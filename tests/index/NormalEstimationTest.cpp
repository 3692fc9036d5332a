#include "lucent/index/NormalEstimation.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "../common/CancelTesting.h"
#include "TestScenes.h"
#include "lucent/core/Random.h"
#include "lucent/io/ReadPointCloud.h"

namespace lucent::index {
namespace {

struct AngleStats {
    double mean = 0, p95 = 0, max = 0;
    std::size_t count = 0;
};

// Angular error (degrees, sign ignored) of `estimated` against the true normals in
// `truth`, over the points `include` accepts.
template <class Include>
AngleStats Compare(const PointCloud& truth, const PointCloud& estimated, Include include) {
    std::vector<double> errors;
    for (std::size_t i = 0; i < truth.Size(); ++i)
        if (include(i))
            errors.push_back(test::AngleDegrees({truth.nx[i], truth.ny[i], truth.nz[i]},
                                                {estimated.nx[i], estimated.ny[i], estimated.nz[i]}));
    AngleStats s;
    s.count = errors.size();
    if (errors.empty()) return s;
    for (double e : errors) s.mean += e;
    s.mean /= double(errors.size());
    std::sort(errors.begin(), errors.end());
    s.p95 = errors[errors.size() * 95 / 100];
    s.max = errors.back();
    return s;
}

AngleStats Compare(const PointCloud& truth, const PointCloud& estimated) {
    return Compare(truth, estimated, [](std::size_t) { return true; });
}

// Runs EstimateNormals on a copy (the true normals stay in `truth`).
PointCloud Estimate(const PointCloud& truth, const NormalOptions& options, NormalSummary* summary = nullptr) {
    PointCloud cloud = truth;
    cloud.nx.clear(), cloud.ny.clear(), cloud.nz.clear();
    auto result = EstimateNormals(cloud, options);
    EXPECT_TRUE(result) << result.error();
    if (result && summary) *summary = *result;
    return cloud;
}

// Brute-force PCA in double on the exact positions: the oracle for the grid kernel.
Eigen::Vector3d BrutePcaNormal(const PointCloud& cloud, std::size_t i, const NormalOptions& options) {
    std::vector<std::pair<double, std::size_t>> all;
    const Eigen::Vector3d p = cloud.Local(i).cast<double>();
    for (std::size_t j = 0; j < cloud.Size(); ++j) all.emplace_back((cloud.Local(j).cast<double>() - p).squaredNorm(), j);
    std::sort(all.begin(), all.end());
    std::size_t keep = 0;
    if (options.knn > 0) keep = std::size_t(options.knn);
    else {
        while (keep < all.size() && all[keep].first <= options.radius * options.radius) ++keep;
        if (options.maxNeighbours > 0) keep = std::min(keep, std::size_t(options.maxNeighbours));
    }
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t r = 0; r < keep; ++r) mean += cloud.Local(all[r].second).cast<double>();
    mean /= double(keep);
    Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
    for (std::size_t r = 0; r < keep; ++r) {
        const Eigen::Vector3d d = cloud.Local(all[r].second).cast<double>() - mean;
        c += d * d.transpose();
    }
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvectors().col(0);
}

PointCloud TiltedPlane(float noise) {
    test::SceneBuilder scene(11, noise);
    scene.Parallelogram({1, 2, 3}, {4, 1, 0.5f}, {-1, 3, 2}, 100);
    return scene.Cloud();
}

TEST(NormalEstimation, RecoversTheNormalOfAPlaneExactlyWithoutNoise) {
    const PointCloud truth = TiltedPlane(0);
    NormalSummary summary;
    const PointCloud out = Estimate(truth, {.radius = 0.25}, &summary);
    const AngleStats s = Compare(truth, out);
    EXPECT_LT(s.mean, 0.01);
    EXPECT_LT(s.max, 0.05);
    EXPECT_EQ(summary.zeroNormals, 0u);
    EXPECT_DOUBLE_EQ(summary.radius, 0.25);
    EXPECT_NEAR(summary.meanNeighbours, 19.6, 3.0);  // pi R^2 * 100 inside the plane
}

TEST(NormalEstimation, StaysWithinFourDegreesOnANoisyPlane) {
    const PointCloud truth = TiltedPlane(0.01f);  // noise 4% of R
    const AngleStats s = Compare(truth, Estimate(truth, {.radius = 0.25}));
    EXPECT_LT(s.mean, 4.0);
}

TEST(NormalEstimation, RecoversSphereNormals) {
    test::SceneBuilder clean(12), noisy(12, 0.005f);
    clean.Sphere({0, 0, 0}, 1, 30000);
    noisy.Sphere({0, 0, 0}, 1, 30000);
    EXPECT_LT(Compare(clean.Cloud(), Estimate(clean.Cloud(), {})).mean, 1.0);
    EXPECT_LT(Compare(noisy.Cloud(), Estimate(noisy.Cloud(), {})).mean, 4.0);
}

TEST(NormalEstimation, RecoversCylinderNormals) {
    test::SceneBuilder clean(13), noisy(13, 0.005f);
    clean.Cylinder(1, -1, 1, 30000);
    noisy.Cylinder(1, -1, 1, 30000);
    // Away from the open ends, where a ball is cut in half.
    const auto inside = [&](std::size_t i) { return std::abs(clean.Cloud().z[i]) < 0.8f; };
    EXPECT_LT(Compare(clean.Cloud(), Estimate(clean.Cloud(), {}), inside).mean, 1.0);
    EXPECT_LT(Compare(noisy.Cloud(), Estimate(noisy.Cloud(), {}), inside).mean, 4.0);
}

TEST(NormalEstimation, RecoversCubeFacesAwayFromEdges) {
    for (const float noise : {0.f, 0.005f}) {
        test::SceneBuilder scene(14, noise);
        scene.Box({-1, -1, -1}, {1, 1, 1}, 2000);
        const PointCloud& truth = scene.Cloud();
        NormalSummary summary;
        const PointCloud out = Estimate(truth, {}, &summary);
        const float r = float(summary.radius);
        // A ball that reaches over an edge mixes two faces; count only points clear of edges.
        const auto clearOfEdges = [&](std::size_t i) {
            int nearFaces = 0;
            for (float c : {truth.x[i], truth.y[i], truth.z[i]}) nearFaces += std::abs(c) > 1 - r;
            return nearFaces <= 1;
        };
        const AngleStats clear = Compare(truth, out, clearOfEdges);
        EXPECT_GT(clear.count, truth.Size() / 2);
        EXPECT_LT(clear.mean, noise == 0 ? 0.01 : 4.0) << "noise " << noise;
        EXPECT_LT(Compare(truth, out).mean, noise == 0 ? 6.0 : 8.0) << "noise " << noise;
    }
}

TEST(NormalEstimation, RecoversBuildingNormals) {
    for (const float noise : {0.f, 0.01f}) {
        test::SceneBuilder scene(15, noise);
        scene.Building(60);
        NormalSummary summary;
        const PointCloud out = Estimate(scene.Cloud(), {}, &summary);
        const AngleStats s = Compare(scene.Cloud(), out);
        EXPECT_LT(s.mean, noise == 0 ? 2.0 : 6.0) << "noise " << noise;
        EXPECT_NEAR(summary.meanNeighbours, 21, 6);  // the default radius aims at 20 others
    }
}

// The pass keeps results in the grid's order a round of cells at a time and then stores
// them in the cloud's order: a sphere in random order over several rounds still gets
// each point its own normal (radial), in the whole pass and in a range.
TEST(NormalEstimation, StoresEachPointsNormalWhenTheResultsComeInRounds) {
    test::SceneBuilder scene(13);
    scene.Sphere({0, 0, 0}, 1, int(kNormalRoundPoints + kNormalRoundPoints / 4));
    const PointCloud& truth = scene.Cloud();
    NormalSummary summary;
    const PointCloud out = Estimate(truth, {.curvature = true}, &summary);
    const AngleStats s = Compare(truth, out);
    EXPECT_EQ(s.count, truth.Size());
    EXPECT_LT(s.mean, 0.5);
    EXPECT_LT(s.max, 5.0);
    EXPECT_EQ(summary.zeroNormals, 0u);
    const std::size_t begin = truth.Size() / 2, end = begin + 1000;
    const PointCloud part = Estimate(truth, {.curvature = true, .pointsBegin = begin, .pointsEnd = end});
    const auto& curvature = out.FindAttribute("curvature")->As<float>();
    const auto& partCurvature = part.FindAttribute("curvature")->As<float>();
    for (std::size_t i = begin; i < end; ++i) {
        ASSERT_EQ(part.nx[i], out.nx[i]);
        ASSERT_EQ(part.ny[i], out.ny[i]);
        ASSERT_EQ(part.nz[i], out.nz[i]);
        ASSERT_EQ(partCurvature[i], curvature[i]);
    }
    EXPECT_EQ(part.nx[begin - 1], 0.f);
    EXPECT_EQ(part.nx[end], 0.f);
}

TEST(NormalEstimation, MatchesBruteForcePcaInEveryMode) {
    test::SceneBuilder scene(16, 0.01f);
    scene.Sphere({0, 0, 0}, 1, 6000);
    scene.Parallelogram({-2, -2, -1.2f}, {4, 0, 0}, {0, 4, 0.3f}, 300);
    const PointCloud& truth = scene.Cloud();
    const NormalOptions modes[] = {{.radius = 0.12}, {.radius = 0.12, .maxNeighbours = 10}, {.knn = 16}, {.knn = 5}};
    for (const NormalOptions& options : modes) {
        const PointCloud out = Estimate(truth, options);
        std::vector<double> errors;
        for (std::size_t i = 0; i < truth.Size(); i += 7) {
            const Eigen::Vector3d expected = BrutePcaNormal(truth, i, options);
            errors.push_back(test::AngleDegrees(expected.cast<float>(), {out.nx[i], out.ny[i], out.nz[i]}));
        }
        std::sort(errors.begin(), errors.end());
        // Positions are quantised to R / 65536 in the kernel: a neighbour within that of
        // the ball's surface may fall on the other side, so allow a few outliers.
        EXPECT_LT(errors[errors.size() * 98 / 100], 0.01)
            << "radius " << options.radius << " knn " << options.knn << " max " << options.maxNeighbours;
    }
}

TEST(NormalEstimation, GivesTheSameBitsForAnyThreadCount) {
    test::SceneBuilder scene(17, 0.01f);
    scene.Building(40);
    for (const NormalOptions base : {NormalOptions{}, NormalOptions{.knn = 12}, NormalOptions{.radius = 0.3, .maxNeighbours = 8}}) {
        NormalOptions options = base;
        options.curvature = true;
        options.threads = 1;
        const PointCloud one = Estimate(scene.Cloud(), options);
        for (int threads : {2, 3}) {
            options.threads = threads;
            const PointCloud many = Estimate(scene.Cloud(), options);
            EXPECT_EQ(one.nx, many.nx);
            EXPECT_EQ(one.ny, many.ny);
            EXPECT_EQ(one.nz, many.nz);
            EXPECT_EQ(one.FindAttribute("curvature")->As<float>(), many.FindAttribute("curvature")->As<float>());
        }
    }
}

// As MPI ranks compute them: each range of points apart, the columns assembled.
TEST(NormalEstimation, RangesComputedApartAssembleIntoTheWholeColumns) {
    test::SceneBuilder scene(19, 0.01f);
    scene.Building(40);
    PointCloud withHoles = scene.Cloud();
    withHoles.x[100] = std::numeric_limits<float>::quiet_NaN();  // a zero normal in the first range
    for (const NormalOptions& base : {NormalOptions{}, NormalOptions{.knn = 12}, NormalOptions{.radius = 0.3, .maxNeighbours = 8}}) {
        NormalOptions options = base;
        options.curvature = true;
        NormalSummary whole;
        const PointCloud expected = Estimate(withHoles, options, &whole);
        const std::size_t n = withHoles.Size(), cuts[] = {0, n / 3, n / 3 + 1, n - 5, n};
        PointCloud assembled = expected;
        std::fill(assembled.nx.begin(), assembled.nx.end(), 2.f);
        std::size_t zeroNormals = 0, rangePoints = 0;
        std::uint64_t neighbours = 0;
        for (std::size_t k = 0; k + 1 < std::size(cuts); ++k) {
            options.pointsBegin = cuts[k], options.pointsEnd = cuts[k + 1];
            NormalSummary part;
            const PointCloud out = Estimate(withHoles, options, &part);
            for (std::size_t i = 0; i < n; ++i) {
                if (i >= cuts[k] && i < cuts[k + 1]) {
                    assembled.nx[i] = out.nx[i], assembled.ny[i] = out.ny[i], assembled.nz[i] = out.nz[i];
                } else {
                    ASSERT_EQ(out.nx[i], 0.f);  // outside the range: left zero
                }
            }
            zeroNormals += part.zeroNormals, neighbours += part.neighbours, rangePoints += part.rangePoints;
        }
        EXPECT_EQ(assembled.nx, expected.nx);
        EXPECT_EQ(assembled.ny, expected.ny);
        EXPECT_EQ(assembled.nz, expected.nz);
        EXPECT_EQ(zeroNormals, whole.zeroNormals);
        EXPECT_EQ(neighbours, whole.neighbours);
        EXPECT_EQ(rangePoints, whole.rangePoints);
        EXPECT_EQ(rangePoints, n - 1);
    }
}

TEST(NormalEstimation, DefaultRadiusIsTheMedianTwentiethNeighbourDistance) {
    test::SceneBuilder scene(18, 0.01f);
    scene.Sphere({0, 0, 0}, 1, 3000);  // fewer than the sample size: every point is sampled
    const PointCloud& cloud = scene.Cloud();
    std::vector<float> kth;
    for (std::size_t i = 0; i < cloud.Size(); ++i) {
        std::vector<float> d2;
        for (std::size_t j = 0; j < cloud.Size(); ++j) {
            const float dx = cloud.x[j] - cloud.x[i], dy = cloud.y[j] - cloud.y[i], dz = cloud.z[j] - cloud.z[i];
            d2.push_back(dx * dx + dy * dy + dz * dz);
        }
        std::nth_element(d2.begin(), d2.begin() + 20, d2.end());  // [0] is the point itself
        kth.push_back(std::sqrt(d2[20]));
    }
    std::nth_element(kth.begin(), kth.begin() + std::ptrdiff_t((kth.size() - 1) / 2), kth.end());
    const double expected = kth[(kth.size() - 1) / 2];
    EXPECT_DOUBLE_EQ(DefaultRadius(cloud), expected);
    for (double cellSize : {0.01, 0.2, 1.5}) {
        auto grid = NeighbourGrid::Build(cloud, cellSize);
        ASSERT_TRUE(grid);
        EXPECT_DOUBLE_EQ(DefaultRadius(*grid, cloud), expected) << "cell " << cellSize;
    }
}

TEST(NormalEstimation, DefaultRadiusDependsOnTheSeedOnly) {
    test::SceneBuilder scene(19, 0.01f);
    scene.Building(80);
    ASSERT_GT(scene.Cloud().Size(), kDefaultRadiusSamples);
    const double a = DefaultRadius(scene.Cloud(), 1, 1), b = DefaultRadius(scene.Cloud(), 1, 2);
    EXPECT_EQ(a, b);
    EXPECT_GT(a, 0);
    NormalSummary summary;
    Estimate(scene.Cloud(), {.seed = 1}, &summary);
    EXPECT_EQ(summary.radius, a);
    EXPECT_TRUE(summary.defaultRadius);
}

TEST(NormalEstimation, CurvatureIsZeroOnAPlaneAndAboutAThirdInABlob) {
    const PointCloud plane = TiltedPlane(0);
    const PointCloud flat = Estimate(plane, {.radius = 0.25, .curvature = true});
    const auto& c = flat.FindAttribute("curvature")->As<float>();
    EXPECT_LT(*std::max_element(c.begin(), c.end()), 1e-4f);

    PointCloud blob;
    Rng rng(20);
    const auto u = [&] { return rng.Uniform(-1.f, 1.f); };
    for (int i = 0; i < 20000; ++i) blob.x.push_back(u()), blob.y.push_back(u()), blob.z.push_back(u());
    const PointCloud out = Estimate(blob, {.radius = 0.3, .curvature = true});
    const auto& v = out.FindAttribute("curvature")->As<float>();
    double mean = 0;
    std::size_t inner = 0;
    for (std::size_t i = 0; i < blob.Size(); ++i)
        if (blob.Local(i).cwiseAbs().maxCoeff() < 0.6f) mean += v[i], ++inner;
    EXPECT_NEAR(mean / double(inner), 1.0 / 3, 0.05);
}

TEST(NormalEstimation, KeepsNormalsOfDuplicatedPoints) {
    PointCloud twice = TiltedPlane(0);
    const PointCloud once = twice;
    twice.Append(once);
    const AngleStats s = Compare(twice, Estimate(twice, {.radius = 0.25}));
    EXPECT_LT(s.mean, 0.01);
}

TEST(NormalEstimation, GivesZeroNormalsWhereAllNeighboursCoincide) {
    PointCloud cloud;
    for (int i = 0; i < 50; ++i) cloud.x.push_back(1.5f), cloud.y.push_back(-2), cloud.z.push_back(7);
    NormalSummary summary;
    const PointCloud out = Estimate(cloud, {}, &summary);
    EXPECT_EQ(summary.zeroNormals, 50u);
    EXPECT_EQ(summary.radius, 0.0);
    for (std::size_t i = 0; i < out.Size(); ++i) EXPECT_EQ(out.nx[i] * out.nx[i] + out.ny[i] * out.ny[i] + out.nz[i] * out.nz[i], 0.f);
}

TEST(NormalEstimation, GivesCollinearPointsAPerpendicularUnitNormal) {
    PointCloud cloud;
    const Eigen::Vector3f direction = Eigen::Vector3f(1, -2, 0.5f).normalized();
    for (int i = 0; i < 400; ++i) {
        const Eigen::Vector3f p = direction * (0.01f * float(i));
        cloud.x.push_back(p.x()), cloud.y.push_back(p.y()), cloud.z.push_back(p.z());
    }
    NormalSummary summary;
    const PointCloud out = Estimate(cloud, {}, &summary);
    EXPECT_EQ(summary.zeroNormals, 0u);
    for (std::size_t i = 0; i < out.Size(); ++i) {
        const Eigen::Vector3f n(out.nx[i], out.ny[i], out.nz[i]);
        EXPECT_NEAR(n.norm(), 1.f, 1e-5f);
        EXPECT_LT(std::abs(n.dot(direction)), 0.01f);
    }
}

TEST(NormalEstimation, CountsIsolatedPointsAsZeroNormals) {
    PointCloud cloud = TiltedPlane(0);
    const std::size_t planePoints = cloud.Size();
    cloud.nx.clear(), cloud.ny.clear(), cloud.nz.clear();
    for (float d : {50.f, 60.f, 70.f}) cloud.x.push_back(d), cloud.y.push_back(d), cloud.z.push_back(d);
    cloud.x.push_back(70.01f), cloud.y.push_back(70.f), cloud.z.push_back(70.f);  // a pair: still < 3
    auto summary = EstimateNormals(cloud, {.radius = 0.25});
    ASSERT_TRUE(summary) << summary.error();
    EXPECT_EQ(summary->zeroNormals, 4u);
    for (std::size_t i = planePoints; i < cloud.Size(); ++i) EXPECT_EQ(cloud.nx[i], 0.f);
    EXPECT_NE(cloud.nx[0] * cloud.nx[0] + cloud.ny[0] * cloud.ny[0] + cloud.nz[0] * cloud.nz[0], 0.f);
}

TEST(NormalEstimation, SkipsNonFinitePointsAndCountsThem) {
    PointCloud truth = TiltedPlane(0);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    truth.x[5] = nan, truth.y[9] = inf, truth.z[12] = -inf;
    NormalSummary summary;
    const PointCloud out = Estimate(truth, {.radius = 0.25}, &summary);
    EXPECT_EQ(summary.nonFinite, 3u);
    EXPECT_EQ(summary.zeroNormals, 3u);
    EXPECT_EQ(out.nx[5], 0.f);
    const AngleStats s = Compare(truth, out, [](std::size_t i) { return i != 5 && i != 9 && i != 12; });
    EXPECT_LT(s.mean, 0.01);
    // And without a radius, the default radius ignores them.
    Estimate(truth, {}, &summary);
    EXPECT_GT(summary.radius, 0);
    EXPECT_TRUE(std::isfinite(summary.radius));
}

TEST(NormalEstimation, HandlesASinglePointAndAnEmptyCloud) {
    PointCloud one;
    one.x = {3}, one.y = {4}, one.z = {5};
    auto summary = EstimateNormals(one, {});
    ASSERT_TRUE(summary) << summary.error();
    EXPECT_EQ(summary->zeroNormals, 1u);
    EXPECT_EQ(one.nx, std::vector<float>{0.f});

    PointCloud empty;
    summary = EstimateNormals(empty, {.curvature = true});
    ASSERT_TRUE(summary) << summary.error();
    EXPECT_EQ(summary->points, 0u);
    EXPECT_TRUE(empty.Validate());
}

TEST(NormalEstimation, RejectsContradictoryOptions) {
    PointCloud cloud = TiltedPlane(0);
    auto both = EstimateNormals(cloud, {.radius = 1, .knn = 5});
    ASSERT_FALSE(both);
    EXPECT_EQ(both.error(), "give a radius or a neighbour count, not both");
    auto negative = EstimateNormals(cloud, {.radius = -1});
    ASSERT_FALSE(negative);
    EXPECT_EQ(negative.error(), "radius must be a non-negative number, got -1");
}

TEST(NormalEstimation, DropNonFinitePointsKeepsColumnsAligned) {
    PointCloud cloud;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    cloud.x = {0, nan, 2, 3}, cloud.y = {0, 1, 2, nan}, cloud.z = {0, 1, 2, 3};
    cloud.rgba = {1, 2, 3, 4};
    cloud.attributes.emplace_back("intensity", ScalarType::UInt16, 4);
    for (int i = 0; i < 4; ++i) cloud.attributes[0].Set(std::size_t(i), 10 + i);
    EXPECT_EQ(DropNonFinitePoints(cloud), 2u);
    ASSERT_TRUE(cloud.Validate());
    EXPECT_EQ(cloud.x, (std::vector<float>{0, 2}));
    EXPECT_EQ(cloud.rgba, (std::vector<std::uint32_t>{1, 3}));
    EXPECT_EQ(cloud.attributes[0].Get(1), 12.0);
}

// Inputs appended in order keep their points: each end moves down by the points dropped before it.
TEST(NormalEstimation, DropNonFinitePointsMovesRangeEndsDown) {
    PointCloud cloud;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    cloud.x = {0, nan, 2, 3, nan, nan, 6}, cloud.y.assign(7, 0.f), cloud.z.assign(7, 0.f);
    std::vector<std::size_t> ends{2, 4, 6, 7};  // {0, nan} {2, 3} {nan, nan} {6}
    EXPECT_EQ(DropNonFinitePoints(cloud, ends), 3u);
    EXPECT_EQ(ends, (std::vector<std::size_t>{1, 3, 3, 4}));
}

}  // namespace
}  // namespace lucent::index

namespace lucent::index {
namespace {

// The lion statue ships normals (decoded from Potree's 16-bit octahedral encoding);
// ours should agree with them. The shipped ones match a ball of about 5 cm (~70
// neighbours) far better than the default radius (~20), so both are measured; the
// distributions are printed for the record.
struct LionErrors {
    double mean = 0, median = 0, p90 = 0, p99 = 0, neighbours = 0, radius = 0;
};

LionErrors CompareWithLionNormals(const PointCloud& shipped, const NormalOptions& options) {
    NormalSummary summary;
    const PointCloud ours = Estimate(shipped, options, &summary);
    std::vector<double> errors;
    for (std::size_t i = 0; i < shipped.Size(); ++i) {
        const Eigen::Vector3f a(shipped.nx[i], shipped.ny[i], shipped.nz[i]), b(ours.nx[i], ours.ny[i], ours.nz[i]);
        if (a.squaredNorm() > 0.5f && b.squaredNorm() > 0.5f) errors.push_back(test::AngleDegrees(a, b));
    }
    EXPECT_GT(errors.size(), shipped.Size() * 9 / 10);
    std::sort(errors.begin(), errors.end());
    LionErrors e;
    for (double v : errors) e.mean += v;
    e.mean /= double(errors.size());
    const auto at = [&](double q) { return errors[std::size_t(q * double(errors.size() - 1))]; };
    e.median = at(0.5), e.p90 = at(0.9), e.p99 = at(0.99);
    e.neighbours = summary.meanNeighbours, e.radius = summary.radius;
    std::printf("lion, radius %.4g (%.1f neighbours): angle to shipped normals in degrees: mean %.2f, median %.2f, "
                "p90 %.2f, p99 %.2f\n", e.radius, e.neighbours, e.mean, e.median, e.p90, e.p99);
    return e;
}

TEST(NormalEstimation, AgreesWithTheNormalsShippedWithTheLionScan) {
    const std::filesystem::path path =
        std::filesystem::path(LUCENT_SHARED_DATA_DIR) / "potree_lion_takanawa" / "lion_takanawa_normals.ply";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (real scans are not in the repository)";
    auto read = io::ReadPointCloud(path);
    ASSERT_TRUE(read) << read.error();
    ASSERT_TRUE(read->HasNormals());
    const LionErrors byDefault = CompareWithLionNormals(*read, {});
    EXPECT_LT(byDefault.median, 8.0);
    EXPECT_LT(byDefault.mean, 13.0);
    const LionErrors fiveCm = CompareWithLionNormals(*read, {.radius = 0.05});
    EXPECT_LT(fiveCm.median, 2.0);
    EXPECT_LT(fiveCm.mean, 4.0);
}

// A plane of n points at 200 per unit area (about 22 neighbours within the default radius).
PointCloud LargePlane(std::size_t n) {
    test::SceneBuilder scene(11);
    const float side = float(std::sqrt(double(n) / 200.0));
    scene.Parallelogram({0, 0, 0}, {side, 0, 0}, {0, side, 0}, 200.f);
    PointCloud cloud = std::move(scene.Cloud());
    cloud.nx.clear(), cloud.ny.clear(), cloud.nz.clear();
    return cloud;
}

TEST(NormalEstimation, AnAlreadyCancelledTokenFailsAtOnceAndLeavesTheCloudAlone) {
    PointCloud cloud = LargePlane(200000);
    double full = 0;
    {
        PointCloud copy = cloud;
        full = cancel_testing::SecondsOf([&] { ASSERT_TRUE(EstimateNormals(copy)); });
    }
    NormalOptions options;
    options.cancel = cancel_testing::CancelledToken();
    Result<NormalSummary> result = Fail("not run");
    const double cancelled = cancel_testing::SecondsOf([&] { result = EstimateNormals(cloud, options); });
    ASSERT_FALSE(result);
    EXPECT_EQ(result.error(), "cancelled");
    EXPECT_FALSE(cloud.HasNormals());
    EXPECT_LT(cancelled, 0.5 * full);
}

TEST(NormalEstimation, ATokenCancelledFromAnotherThreadStopsALargeJob) {
    const PointCloud cloud = LargePlane(2000000);
    for (const int knn : {0, 16}) {
        NormalOptions options;
        options.knn = knn;
        PointCloud copy = cloud;
        const double full = cancel_testing::SecondsOf([&] { ASSERT_TRUE(EstimateNormals(copy, options)); });
        copy = cloud;
        Result<NormalSummary> result = Fail("not run");
        const double cancelled = cancel_testing::SecondsCancelledAfter(std::chrono::milliseconds(20), [&](const CancelToken* token) {
            options.cancel = token;
            result = EstimateNormals(copy, options);
        });
        std::printf("knn %d: %.3f s uncancelled, %.3f s cancelled after 20 ms\n", knn, full, cancelled);
        ASSERT_FALSE(result) << "knn " << knn;
        EXPECT_EQ(result.error(), "cancelled");
        EXPECT_LT(cancelled, 0.5 * full) << "knn " << knn;
    }
}

}  // namespace
}  // namespace lucent::index
