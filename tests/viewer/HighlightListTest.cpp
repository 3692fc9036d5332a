#include <gtest/gtest.h>

#include "lucent/viewer/HighlightList.h"

namespace lucent::viewer {
namespace {

analysis::SceneOrientations House() {
    analysis::SceneOrientations o;
    const auto add = [&](Eigen::Vector3d n, double f, analysis::SurfaceKind k, std::vector<double> offsets) {
        analysis::DominantDirection d;
        d.normal = n.normalized(), d.fraction = f, d.kind = k;
        for (double t : offsets) d.planes.push_back({t, f / double(offsets.size())});
        o.directions.push_back(d);
    };
    add({0, 0, 1}, 0.4, analysis::SurfaceKind::Horizontal, {0, 3});
    add({0, 1, 0}, 0.25, analysis::SurfaceKind::Vertical, {0, 12});
    add({1, 0, 0}, 0.2, analysis::SurfaceKind::Vertical, {0});
    add({0, -1, 2}, 0.1, analysis::SurfaceKind::Oblique, {});
    return o;
}

TEST(HighlightList, OffersWhatTheScanHasWithTheSurfaceEachCovers) {
    const auto rows = HighlightRows(House());
    std::vector<std::string> labels;
    for (const auto& r : rows) labels.push_back(r.label);
    EXPECT_EQ(labels, (std::vector<std::string>{"floors", "ceilings", "walls-1", "walls-2", "walls (both)", "roof",
                                                "dir:0 horizontal", "plane at 0.000", "plane at 3.000", "dir:1 vertical",
                                                "plane at 0.000", "plane at 12.000", "dir:2 vertical", "plane at 0.000",
                                                "dir:3 oblique"}));
    EXPECT_DOUBLE_EQ(rows[0].fraction, 0.4);
    EXPECT_DOUBLE_EQ(rows[4].fraction, 0.45);
    EXPECT_DOUBLE_EQ(rows[8].fraction, 0.2);
}

TEST(HighlightList, APlaneIsLitOnTheSideTheEyeIsOn) {
    const auto o = House();
    const auto rows = HighlightRows(o);
    camera::Camera c;
    c.eye = {5, 6, 1.5}, c.lookAt = {5, 7, 1.5}, c.up = {0, 0, 1};  // between the floor (z 0) and z 3
    EXPECT_EQ(*HighlightDirection(rows[7], o, c), Eigen::Vector3d(0, 0, 1));   // the floor below: from above
    EXPECT_EQ(*HighlightDirection(rows[8], o, c), Eigen::Vector3d(0, 0, -1));  // the plane above: from below
    EXPECT_EQ(*HighlightDirection(rows[1], o, c), Eigen::Vector3d(0, 0, -1));  // ceilings
}

}  // namespace
}  // namespace lucent::viewer
