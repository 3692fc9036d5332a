// Edge highlighting: feature points are drawn in more subsets (Eq. 1), faces are not.
#include "lucent/spbr/EdgeHighlight.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "lucent/index/NormalEstimation.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/pipelines/SceneAnalysis.h"
#include "lucent/scene/SceneGenerator.h"
#include "lucent/scene/Surface.h"
#include "lucent/spbr/OpacityControl.h"

namespace lucent {
namespace {

constexpr int kRepeat = 100;

PointCloud Scene(scene::SceneKind kind, std::size_t points, std::optional<double> noise = std::nullopt) {
    scene::SceneOptions o;
    o.kind = kind, o.points = points, o.seed = 9, o.normals = true, o.noiseSigmaM = noise, o.threads = 2;
    return *scene::GenerateScene(o);
}

// The normal pass's radius R (as `lucent normals` chooses it).
double NormalRadius(const PointCloud& cloud) { return index::DefaultRadius(cloud, index::kDefaultNormalSeed, 2); }

struct EdgeRun {
    std::vector<float> feature, area;
    std::vector<std::uint16_t> m;
    double crossSection = 0;
};

// Multiplicities at `opacity` (s: 4 times the median area per point, so m is a few),
// raised by the default edge highlight.
EdgeRun Highlighted(PointCloud& cloud, double opacity) {
    EdgeRun run;
    auto f = pipelines::EnsureCurvature(cloud, 2, {});
    EXPECT_TRUE(f) << f.error();
    run.feature.assign(f->begin(), f->end());
    const LargeVector<float> area = spbr::EstimateAreaPerPoint(cloud, 64, 2);
    run.area.assign(area.begin(), area.end());
    std::vector<float> sorted = run.area;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
    run.crossSection = 4.0 * double(sorted[sorted.size() / 2]);
    spbr::OpacityOptions o;
    o.opacity = opacity, o.crossSection = run.crossSection, o.repeat = kRepeat;
    const LargeVector<std::uint16_t> m = spbr::MultiplicitiesForOpacity(run.area, o)->perPoint;
    run.m.assign(m.begin(), m.end());
    spbr::EdgeHighlight edges;
    edges.enabled = true;
    spbr::RaiseEdgeMultiplicities(run.m, run.feature, edges, kRepeat, 1);
    return run;
}

// Eq. 1 from the multiplicities, averaged over the points `in` selects.
template <class Pred>
double EffectiveOpacity(const EdgeRun& run, Pred in, std::size_t& count) {
    double sum = 0;
    count = 0;
    for (std::size_t i = 0; i < run.m.size(); ++i) {
        if (!in(i)) continue;
        sum += 1.0 - std::exp(-double(run.m[i]) * run.crossSection / (kRepeat * double(run.area[i])));
        ++count;
    }
    return count ? sum / double(count) : 0.0;
}

// Distance from p on the cube's shell to the nearest of its 12 edges.
double DistanceToCubeEdge(const Eigen::Vector3d& p) {
    double best = 1e9;
    for (int axis = 0; axis < 3; ++axis) {  // edges along `axis`: the other two at +-0.5
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        best = std::min(best, std::hypot(0.5 - std::abs(p[a]), 0.5 - std::abs(p[b])));
    }
    return best;
}

// Where the internal plate (z = 0) and wall (x = 0, z < 0) meet the shell.
double DistanceToCubeJunction(const Eigen::Vector3d& p) {
    double d = std::abs(p.z());
    if (p.z() <= 0) d = std::min(d, std::abs(p.x()));
    return d;
}

TEST(EdgeHighlight, CubeEdgesAreAtLeastTwiceAsOpaqueAsItsFaces) {
    PointCloud cube = Scene(scene::SceneKind::Cube, 200000);
    const double r = NormalRadius(cube);
    const EdgeRun run = Highlighted(cube, 0.25);
    const auto& part = cube.FindAttribute("part")->As<std::uint8_t>();
    const auto shell = [&](std::size_t i) { return part[i] == std::uint8_t(scene::Part::CubeShell); };
    std::size_t edges = 0, faces = 0;
    const double edge = EffectiveOpacity(run, [&](std::size_t i) {
        return shell(i) && DistanceToCubeEdge(cube.World(i)) < 0.25 * r;
    }, edges);
    const double face = EffectiveOpacity(run, [&](std::size_t i) {
        const Eigen::Vector3d p = cube.World(i);
        return shell(i) && DistanceToCubeEdge(p) > 2 * r && DistanceToCubeJunction(p) > 2 * r;
    }, faces);
    ASSERT_GT(edges, 200u);
    ASSERT_GT(faces, 50000u);
    EXPECT_NEAR(face, 0.25, 0.03);
    EXPECT_GE(edge, 2 * face) << "edge " << edge << ", face " << face;
    // Faces stay transparent: no face point is an edge point.
    std::size_t faceEdges = 0;
    for (std::size_t i = 0; i < cube.Size(); ++i) {
        const Eigen::Vector3d p = cube.World(i);
        if (shell(i) && DistanceToCubeEdge(p) > 2 * r && DistanceToCubeJunction(p) > 2 * r)
            faceEdges += spbr::EdgeWeight(run.feature[i], spbr::EdgeHighlight{}.threshold) > 0;
    }
    EXPECT_EQ(faceEdges, 0u);
}

TEST(EdgeHighlight, BuildingEdgesAreAtLeastTwiceAsOpaqueAsItsFaces) {
    // At its default 2M points (R = 7 cm); sparser, the ball reaches both faces of the
    // 12 cm partitions and their whole area is a feature.
    PointCloud building = Scene(scene::SceneKind::Building, 2000000);
    const EdgeRun run = Highlighted(building, 0.25);
    const double t = spbr::EdgeHighlight{}.threshold;
    std::size_t edges = 0, faces = 0;
    const double edge = EffectiveOpacity(run, [&](std::size_t i) { return run.feature[i] >= 2 * t; }, edges);
    const double face = EffectiveOpacity(run, [&](std::size_t i) { return run.feature[i] <= t; }, faces);
    // Edges are lines: a few percent of the points, not the faces' noise.
    EXPECT_GT(edges, building.Size() / 200);
    EXPECT_LT(edges, building.Size() / 10);
    EXPECT_NEAR(face, 0.25, 0.03);
    EXPECT_GE(edge, 2 * face) << "edge " << edge << ", face " << face;
}

TEST(EdgeHighlight, NoPointOfAPlaneFartherThan2RFromItsBorderIsAnEdge) {
    for (const double noise : {0.0, 0.001}) {
        PointCloud plane = Scene(scene::SceneKind::Plane, 200000, noise);
        const double r = NormalRadius(plane);
        auto feature = pipelines::EnsureCurvature(plane, 2, {});
        ASSERT_TRUE(feature) << feature.error();
        std::size_t inner = 0, edges = 0;
        for (std::size_t i = 0; i < plane.Size(); ++i) {
            const Eigen::Vector3d p = plane.World(i);
            if (5 - std::max(std::abs(p.x()), std::abs(p.y())) <= 2 * r) continue;
            ++inner;
            edges += spbr::EdgeWeight((*feature)[i], spbr::EdgeHighlight{}.threshold) > 0;
        }
        EXPECT_GT(inner, 150000u);
        EXPECT_EQ(edges, 0u) << "noise " << noise;
    }
}

TEST(EdgeHighlight, RaisingKeepsTheExpectationAndTheCap) {
    std::vector<std::uint16_t> m(100000, 3);
    std::vector<float> feature(m.size(), 0.06f);  // w = 0.5 at T = 0.04
    spbr::EdgeHighlight e;
    e.enabled = true, e.strength = 3;
    EXPECT_EQ(spbr::RaiseEdgeMultiplicities(m, feature, e, 16, 1), m.size());
    double mean = 0;
    for (const auto v : m) mean += v;
    EXPECT_NEAR(mean / double(m.size()), 3 * 2.5, 0.02);  // 3 (1 + 3 * 0.5)
    std::vector<std::uint16_t> capped(10, 10);
    std::vector<float> full(10, 0.1f);
    spbr::RaiseEdgeMultiplicities(capped, full, e, 16, 1);
    EXPECT_EQ(*std::max_element(capped.begin(), capped.end()), 16);
    std::vector<std::uint16_t> hidden(10, 0);
    spbr::RaiseEdgeMultiplicities(hidden, full, e, 16, 1);
    EXPECT_EQ(*std::max_element(hidden.begin(), hidden.end()), 0);  // hidden stays hidden
    e.colour = Eigen::Vector3f(1, 0, 0);
    const auto colours = spbr::EdgeColours(std::vector<std::uint32_t>(2, PackRgb(0, 0, 200)), std::vector<float>{0.0f, 0.08f}, e);  // w = 0, 1
    EXPECT_EQ(colours[0], PackRgb(0, 0, 200));
    EXPECT_EQ(colours[1], PackRgb(255, 0, 0));
}

TEST(EdgeHighlight, TheRenderSaysItsEdgesAndCommand) {
    pipelines::RenderRequest r;
    r.width = 96, r.height = 72, r.repeat = 16, r.threads = 2, r.up = Eigen::Vector3d::UnitZ();
    r.edges.enabled = true, r.edges.colour = Eigen::Vector3f(1, 0, 0);
    auto result = pipelines::RenderCloud(Scene(scene::SceneKind::Cube, 40000), r);
    ASSERT_TRUE(result) << result.error();
    EXPECT_GT(result->report.edgePoints, 400u);
    const std::string command = pipelines::EquivalentOptions(r, result->report.camera);
    EXPECT_NE(command.find(" --edges --edge-strength 4 --edge-threshold 0.04 --edge-color 1,0,0"), std::string::npos)
        << command;
    pipelines::RenderRequest bad = r;
    bad.edges.threshold = 0.5;
    EXPECT_EQ(pipelines::Validate(bad).error(),
              "edge_threshold: must lie in (0, 1/3), the range of the surface variation, got 0.5");
}

}  // namespace
}  // namespace lucent
