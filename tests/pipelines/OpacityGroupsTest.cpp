// Opacity per input and per class: each group of one target reaches it, measured as the
// coverage of face-on planes seen from straight above (white points, no shading, black
// background: a pixel's value is its opacity), and a hidden class draws nothing.
#include "lucent/pipelines/OpacityGroups.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "lucent/core/Random.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {
namespace {

constexpr std::uint8_t kGround = 2, kBuilding = 6, kNoise = 7;  // LAS classes

// Appends n points uniform on [x0,x1] x [y0,y1] at height z, normal +Z, white, class c,
// none within the square [-hole, hole]^2 (a floor where a statue stands is not scanned).
void AddRect(PointCloud& cloud, std::size_t n, float x0, float x1, float y0, float y1, float z, std::uint8_t c,
             std::uint64_t seed, float hole = 0) {
    Rng rng(seed);
    Attribute* classes = cloud.FindAttribute("classification");
    for (std::size_t i = 0; i < n; ++i) {
        float x, y;
        do x = rng.Uniform(x0, x1), y = rng.Uniform(y0, y1);
        while (std::abs(x) < hole && std::abs(y) < hole);
        cloud.x.push_back(x), cloud.y.push_back(y), cloud.z.push_back(z);
        cloud.rgba.push_back(PackRgb(255, 255, 255));
        cloud.nx.push_back(0.f), cloud.ny.push_back(0.f), cloud.nz.push_back(1.f);
        classes->As<std::uint8_t>().push_back(c);
    }
}

PointCloud EmptyClassified() {
    PointCloud cloud;
    cloud.attributes.emplace_back("classification", ScalarType::UInt8);
    return cloud;
}

// A box [-h, h]^2 x [0, height] standing on the floor: its top (normal +Z) and four
// sides (normals along X, Y), sampled uniformly by area, class c.
void AddBox(PointCloud& cloud, std::size_t n, float h, float height, std::uint8_t c, std::uint64_t seed) {
    Rng rng(seed);
    Attribute* classes = cloud.FindAttribute("classification");
    const double top = 4.0 * h * h, side = 2.0 * h * height;
    for (std::size_t i = 0; i < n; ++i) {
        const double pick = rng.Uniform(0.0, top + 4 * side);
        const float u = rng.Uniform(-h, h), v = rng.Uniform(0.f, height);
        float p[3], nrm[3] = {0, 0, 0};
        if (pick < top) {
            p[0] = u, p[1] = rng.Uniform(-h, h), p[2] = height, nrm[2] = 1;
        } else {
            const int face = std::min(3, int((pick - top) / side));
            const float sign = face % 2 ? 1.f : -1.f;
            if (face < 2) p[0] = sign * h, p[1] = u, nrm[0] = sign;
            else p[0] = u, p[1] = sign * h, nrm[1] = sign;
            p[2] = v;
        }
        cloud.x.push_back(p[0]), cloud.y.push_back(p[1]), cloud.z.push_back(p[2]);
        cloud.rgba.push_back(PackRgb(255, 255, 255));
        cloud.nx.push_back(nrm[0]), cloud.ny.push_back(nrm[1]), cloud.nz.push_back(nrm[2]);
        classes->As<std::uint8_t>().push_back(c);
    }
}

// Straight down at the square [-6, 6]^2, orthographic, 128 x 128: x = -6..6 maps to
// pixels 0..128 (10.67 px per metre), y up the image.
RenderRequest TopDownCoverage() {
    RenderRequest r;
    r.width = r.height = 128, r.repeat = 32, r.seed = 3;
    r.eye = Eigen::Vector3d(0, 0, 10), r.lookAt = Eigen::Vector3d(0, 0, 0), r.up = Eigen::Vector3d(0, 1, 0);
    r.orthographic = true, r.orthoHeight = 12;
    r.shading = false;  // pixel value = coverage
    r.colour = ColourMode::Rgb;
    return r;
}

int Pixel(double metres) { return int(std::lround((metres + 6.0) / 12.0 * 128.0)); }

// Mean coverage over the world rectangle [x0, x1] x [y0, y1] (image rows run downward).
double Coverage(const ImageRGB& image, double x0, double x1, double y0, double y1) {
    double sum = 0;
    int count = 0;
    for (int py = Pixel(-y1); py < Pixel(-y0); ++py)
        for (int px = Pixel(x0); px < Pixel(x1); ++px) sum += image.At(px, py)[0], ++count;
    return sum / count;
}

TEST(OpacityBy, ParsesAndFormatsTheToken) {
    auto by = ParseOpacityBy("class=2:0.8,6:0,-1:0.25");
    ASSERT_TRUE(by) << by.error();
    EXPECT_EQ(by->attribute, "class");
    EXPECT_EQ(by->opacity, (std::map<std::int64_t, double>{{-1, 0.25}, {2, 0.8}, {6, 0}}));
    EXPECT_EQ(FormatOpacityBy(*by), "class=-1:0.25,2:0.8,6:0");
    EXPECT_EQ(*ParseOpacityBy(FormatOpacityBy(*by)), *by);
}

TEST(OpacityBy, NamesWhatIsWrongWithAToken) {
    EXPECT_EQ(ParseOpacityBy("class").error(),
              "opacity_by: expected ATTR=VALUE:OPACITY,... such as class=2:0.8,6:0, got 'class'");
    EXPECT_EQ(ParseOpacityBy("=2:0.5").error(),
              "opacity_by: expected ATTR=VALUE:OPACITY,... such as class=2:0.8,6:0, got '=2:0.5'");
    EXPECT_EQ(ParseOpacityBy("class=2").error(), "opacity_by: expected VALUE:OPACITY, got '2' in 'class=2'");
    EXPECT_EQ(ParseOpacityBy("class=2:0.5,").error(), "opacity_by: expected VALUE:OPACITY, got '' in 'class=2:0.5,'");
    EXPECT_EQ(ParseOpacityBy("class=x:0.5").error(), "opacity_by: value 'x' is not an integer, in 'class=x:0.5'");
    EXPECT_EQ(ParseOpacityBy("class=2:half").error(), "opacity_by: opacity 'half' of value 2 is not a number");
    EXPECT_EQ(ParseOpacityBy("class=2:0.5,2:0").error(), "opacity_by: value 2 is given twice");
    EXPECT_EQ(ParseOpacityBy("class=2:1").error(), "opacity_by: opacity of value 2 must lie in [0, 1) (0 hides), got 1");
}

TEST(OpacityBy, FindsClassificationByItsAliasAndRejectsOthers) {
    PointCloud cloud = EmptyClassified();
    cloud.attributes.emplace_back("gps_time", ScalarType::Float64);
    ASSERT_TRUE(FindOpacityAttribute(cloud, "class"));
    EXPECT_EQ((*FindOpacityAttribute(cloud, "class"))->name, "classification");
    EXPECT_EQ(FindOpacityAttribute(cloud, "part").error(),
              "opacity_by: no attribute 'part' in the cloud (it has: classification, gps_time)");
    EXPECT_EQ(FindOpacityAttribute(cloud, "gps_time").error(),
              "opacity_by: attribute 'gps_time' holds float64 values, not integer classes");
}

TEST(OpacityGroups, GroupsPointsOfOneTargetWhateverTheirInputOrClass) {
    PointCloud cloud = EmptyClassified();
    AddRect(cloud, 10, 0, 1, 0, 1, 0, kGround, 1);
    AddRect(cloud, 5, 0, 1, 0, 1, 0, kBuilding, 2);
    AddRect(cloud, 7, 0, 1, 0, 1, 0, kGround, 3);  // a second input
    const std::vector<std::size_t> ends{15, 22};
    const std::vector<std::optional<double>> inputs{0.3, 0.5};
    OpacityByAttribute by{"class", {{kBuilding, 0.5}, {kNoise, 0}}};
    auto groups = GroupPointsByOpacity(cloud, ends, inputs, &by);
    ASSERT_TRUE(groups);
    // Groups of the targets present (0 lists a class no point has): 0.3, 0.5.
    EXPECT_EQ(groups->target, (std::vector<std::optional<double>>{0.3, 0.5}));
    EXPECT_EQ(groups->points, (std::vector<std::size_t>{10, 12}));
    ASSERT_EQ(groups->groupOfPoint.size(), 22u);
    EXPECT_EQ(groups->groupOfPoint[0], 0);
    EXPECT_EQ(groups->groupOfPoint[10], 1);
    EXPECT_EQ(groups->groupOfPoint[15], 1);
    // One target for all: one group and no per-point labels.
    const std::vector<std::optional<double>> same{0.3, 0.3};
    auto one = GroupPointsByOpacity(cloud, ends, same, nullptr);
    ASSERT_TRUE(one);
    EXPECT_TRUE(one->groupOfPoint.empty());
    EXPECT_EQ(one->points, std::vector<std::size_t>{22});
    EXPECT_EQ(CountAttributeValues(*cloud.FindAttribute("classification")),
              (std::vector<std::pair<std::int64_t, std::size_t>>{{kGround, 17}, {kBuilding, 5}}));
}

// Two inputs side by side, one four times denser than the other, at 0.1 and 0.8.
TEST(OpacityPerInput, TwoSeparatedPlanesEachReachTheirTarget) {
    PointCloud cloud = EmptyClassified();
    AddRect(cloud, 80000, -5, -0.5, -5, 5, 0, kGround, 11);
    AddRect(cloud, 20000, 0.5, 5, -5, 5, 0, kGround, 12);
    RenderRequest r = TopDownCoverage();
    r.inputOpacity = {0.1, 0.8};
    auto result = RenderCloud(std::move(cloud), r, {}, {80000, 100000});
    ASSERT_TRUE(result) << result.error();
    const double left = Coverage(result->image, -4.5, -1, -4.5, 4.5), right = Coverage(result->image, 1, 4.5, -4.5, 4.5);
    std::printf("two planes: %.4f (target 0.1), %.4f (target 0.8)\n", left, right);
    EXPECT_NEAR(left, 0.1, 0.02);
    EXPECT_NEAR(right, 0.8, 0.02);
}

// The viewer rebuilds after a slider moves: a group whose points are unchanged keeps its
// density estimate (here a planted one), a group with other points is estimated anew.
TEST(OpacityPerInput, ReusesTheEstimateOfAGroupWhosePointsAreUnchanged) {
    PointCloud cloud = EmptyClassified();
    AddRect(cloud, 20000, -5, -0.5, -5, 5, 0, kGround, 41);
    AddRect(cloud, 20000, 0.5, 5, -5, 5, 0, kGround, 42);
    RenderRequest r = TopDownCoverage();
    r.inputOpacity = {0.3, 0.6};
    auto prepared = PrepareCloud(std::move(cloud), r, {}, {20000, 40000});
    ASSERT_TRUE(prepared) << prepared.error();
    auto first = PrepareRender(*prepared, r);
    ASSERT_TRUE(first) << first.error();
    ASSERT_EQ(prepared->areaGroups.size(), 2u);
    // m = -L_R ln(1 - A) a / s: plant a so that m = 2 exactly at A = 0.3 and 0.6.
    const double s = first->frame.crossSection;
    LargeVector<float>& area = prepared->areaPerPoint;
    std::fill(area.begin(), area.begin() + 20000, float(2.0 * s / (-32.0 * std::log(0.7))));
    std::fill(area.begin() + 20000, area.end(), float(2.0 * s / (-32.0 * std::log(0.4))));
    r.inputOpacity = {0.6, 0.3};  // the same two groups of points, their targets swapped
    auto swapped = PrepareRender(*prepared, r);
    ASSERT_TRUE(swapped);
    const double planted = swapped->report.meanMultiplicity;  // (m(0.6 at a_0.3) + m(0.3 at a_0.6)) / 2
    EXPECT_NEAR(planted, (2 * std::log(0.4) / std::log(0.7) + 2 * std::log(0.7) / std::log(0.4)) / 2, 1e-3);
    r.inputOpacity = {0.3, 0.3};  // one group of every point: estimated again, as without groups
    auto one = PrepareRender(*prepared, r);
    ASSERT_TRUE(one);
    EXPECT_EQ(prepared->areaGroups, (std::vector<std::pair<std::size_t, std::uint64_t>>{{40000, 0}}));
    r.inputOpacity.clear(), r.opacity = 0.3;
    auto fresh = PrepareCloud(std::move(prepared->cloud), r);
    EXPECT_EQ(PrepareRender(*fresh, r)->report.draws, one->report.draws);
}

TEST(OpacityPerInput, ACountOtherThanOneOrOnePerInputIsAnError) {
    RenderRequest r;
    r.inputOpacity = {0.1, 0.2, 0.3};
    EXPECT_EQ(ValidateInputCount(r, 2).error(),
              "opacity: 3 values for 2 inputs: give one for all inputs or one per input");
    EXPECT_TRUE(ValidateInputCount(r, 3));
    r.inputOpacity = {0.4};
    EXPECT_TRUE(ValidateInputCount(r, 2));
    r.inputOpacity = {0.4, 1.5};
    EXPECT_EQ(Validate(r).error(), "opacity: must lie in (0, 1), got 1.5");
}

// A statue (a box, sparser) standing on a floor it touches: each reaches its own target,
// the floor right up to the box's foot. The same targets by input and by class are the
// same groups of the same points, so the same image.
TEST(OpacityPerInput, AStatueOnAFloorAndTheFloorEachReachTheirTarget) {
    PointCloud floor = EmptyClassified(), statue = EmptyClassified();
    AddRect(floor, 60000, -5.5, 5.5, -5.5, 5.5, 0, kGround, 21, /*hole=*/1.5f);
    AddBox(statue, 30000, 1.5, 2, kBuilding, 22);
    PointCloud both = floor;
    both.Append(statue);
    RenderRequest r = TopDownCoverage();
    r.inputOpacity = {0.1, 0.8};
    auto byInput = RenderCloud(both, r, {}, {floor.Size(), both.Size()});
    ASSERT_TRUE(byInput) << byInput.error();
    r.inputOpacity.clear();
    r.opacity = 0.1;
    r.opacityBy = OpacityByAttribute{"class", {{kBuilding, 0.8}}};
    auto byClass = RenderCloud(both, r);
    ASSERT_TRUE(byClass) << byClass.error();
    EXPECT_EQ(byInput->image.rgb, byClass->image.rgb);

    const ImageRGB& image = byInput->image;
    const double top = Coverage(image, -1.2, 1.2, -1.2, 1.2);
    // The floor in a ring 0.2 m to 1.2 m around the box's foot (the sides, seen edge-on,
    // cover the 0.2 m next to it), and far from it.
    const double near = (Coverage(image, 1.7, 2.7, -2.7, 2.7) + Coverage(image, -2.7, -1.7, -2.7, 2.7) +
                         Coverage(image, -1.7, 1.7, 1.7, 2.7) + Coverage(image, -1.7, 1.7, -2.7, -1.7)) / 4;
    const double far = Coverage(image, 3.5, 5, -5, 5);
    std::printf("statue on floor: top %.4f (target 0.8), floor near %.4f far %.4f (target 0.1)\n", top, near, far);
    EXPECT_NEAR(top, 0.8, 0.02);
    EXPECT_NEAR(near, 0.1, 0.02);
    EXPECT_NEAR(far, 0.1, 0.02);
}

// A hidden class contributes exactly nothing, and the others' subsets stay as they were:
// the image equals, byte for byte, that of the cloud with the class moved behind the eye.
TEST(OpacityBy, AHiddenClassContributesExactlyNothing) {
    PointCloud cloud = EmptyClassified();
    AddRect(cloud, 30000, -5, 5, -5, 5, 0, kGround, 31, /*hole=*/1.5f);
    AddBox(cloud, 20000, 1.5, 2, kBuilding, 32);
    AddRect(cloud, 5000, -3, 3, -3, 3, 1, kNoise, 33);  // a slab through the box
    RenderRequest r;
    r.width = 120, r.height = 90, r.repeat = 12, r.opacity.reset();
    r.eye = Eigen::Vector3d(7, -9, 6), r.lookAt = Eigen::Vector3d(0, 0, 0.5);
    PointCloud moved = cloud;
    const Eigen::Vector3f behind = (*r.eye + (*r.eye - *r.lookAt).normalized()).cast<float>();
    const auto& classes = cloud.FindAttribute("classification")->As<std::uint8_t>();
    std::size_t hidden = 0;
    for (std::size_t i = 0; i < cloud.Size(); ++i)
        if (classes[i] == kNoise) moved.x[i] = behind.x(), moved.y[i] = behind.y(), moved.z[i] = behind.z(), ++hidden;
    ASSERT_EQ(hidden, 5000u);

    auto reference = RenderCloud(std::move(moved), r);
    r.opacityBy = OpacityByAttribute{"class", {{kNoise, 0}}};
    auto shown = RenderCloud(cloud, r);
    ASSERT_TRUE(reference && shown) << shown.error();
    EXPECT_EQ(shown->report.storedSplats, cloud.Size() - hidden);
    ASSERT_EQ(shown->image.rgb.size(), reference->image.rgb.size());
    EXPECT_EQ(0, std::memcmp(shown->image.rgb.data(), reference->image.rgb.data(),
                             shown->image.rgb.size() * sizeof(shown->image.rgb[0])));
    // ... and the slab shows without the hiding.
    r.opacityBy.reset();
    EXPECT_NE(RenderCloud(cloud, r)->image.rgb, reference->image.rgb);
}

// The equivalent command carries both new options.
TEST(OpacityBy, EquivalentOptionsReproduceTheTargets) {
    RenderRequest r;
    r.inputOpacity = {0.1, 0.8};
    r.opacityBy = OpacityByAttribute{"part", {{1, 0.5}, {5, 0}}};
    const std::string options = EquivalentOptions(r, camera::Camera{});
    EXPECT_NE(options.find(" --opacity 0.1,0.8 --opacity-by part=1:0.5,5:0 "), std::string::npos) << options;
}

}  // namespace
}  // namespace lucent::pipelines
