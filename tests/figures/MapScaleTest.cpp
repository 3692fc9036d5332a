// Map scales, CRS units and world files: 1:N at D dpi is N * 0.0254 / D metres per
// pixel in the CRS's unit, and a world file places each pixel's centre where the
// renderer drew the point that lies there.
#include <gtest/gtest.h>

#include <sstream>

#include "lucent/figures/LinearUnit.h"
#include "lucent/figures/MapScale.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::figures {
namespace {

TEST(LinearUnit, ReadsTheProjectedUnitOfAWktNotItsDegrees) {
    CoordinateSystem crs;
    crs.wkt = R"wkt(PROJCS["NAD83(HARN) / New Mexico Central (ftUS)",GEOGCS["NAD83(HARN)",DATUM["D",SPHEROID["GRS 1980",6378137,298.257222101]],)wkt"
              R"wkt(UNIT["degree",0.0174532925199433]],PROJECTION["Transverse_Mercator"],UNIT["US survey foot",0.3048006096012192,)wkt"
              R"wkt(AUTHORITY["EPSG","9003"]],AXIS["X",EAST]])wkt";
    const LinearUnit u = LinearUnitOf(crs);
    EXPECT_EQ(u.name, "US survey foot");
    EXPECT_DOUBLE_EQ(u.metres, 0.3048006096012192);
    EXPECT_EQ(u.symbol, "ft (US)");
    EXPECT_TRUE(u.fromCrs);
}

TEST(LinearUnit, ReadsAWkt2LengthUnitAndIgnoresAVerticalCrs) {
    CoordinateSystem crs;
    crs.wkt = R"wkt(COMPOUNDCRS["x",PROJCRS["WGS 84 / UTM zone 23S",BASEGEOGCRS["WGS 84",ANGLEUNIT["degree",0.0174532925199433]],)wkt"
              R"wkt(CONVERSION["UTM"],CS[Cartesian,2],AXIS["E",east,ORDER[1],LENGTHUNIT["metre",1]]],)wkt"
              R"wkt(VERTCRS["h",VDATUM["v"],CS[vertical,1],AXIS["up",up,LENGTHUNIT["foot",0.3048]]]])wkt";
    const LinearUnit u = LinearUnitOf(crs);
    EXPECT_EQ(u.name, "metre");
    EXPECT_DOUBLE_EQ(u.metres, 1.0);
}

TEST(LinearUnit, ReadsGeoTiffLinearUnitsAndDefaultsToMetres) {
    CoordinateSystem crs;
    crs.geoKeys = {1, 1, 0, 2, 1024, 0, 1, 1, 3076, 0, 1, 9002};
    EXPECT_DOUBLE_EQ(LinearUnitOf(crs).metres, 0.3048);
    EXPECT_EQ(LinearUnitOf(crs).symbol, "ft");
    crs.geoKeys[11] = 9003;
    EXPECT_DOUBLE_EQ(LinearUnitOf(crs).metres, 1200.0 / 3937.0);
    const LinearUnit none = LinearUnitOf(CoordinateSystem{});
    EXPECT_DOUBLE_EQ(none.metres, 1.0);
    EXPECT_FALSE(none.fromCrs);
}

TEST(MapScale, OneToHundredAt254DpiIsOneCentimetrePerPixel) {
    EXPECT_NEAR(WorldPerPixelAtScale(100, 254, LinearUnit{}), 0.01, 1e-15);
    LinearUnit feet;
    feet.metres = 0.3048;
    EXPECT_NEAR(WorldPerPixelAtScale(100, 254, feet), 0.01 / 0.3048, 1e-15);
    camera::Camera c;
    c.orthographic = true, c.height = 500, c.orthoHeight = 5;  // 0.01 per pixel
    const MapScale s = ScaleOf(c, 254.0, LinearUnit{});
    EXPECT_NEAR(*s.denominator, 100, 1e-9);
    EXPECT_EQ(Describe(s), "1:100 at 254 dpi; 0.01 m per pixel (unit not in the CRS: metres assumed)");
}

TEST(MapScale, WorldFileOfARotatedPlanPutsPixelCentresWhereTheyProject) {
    camera::Camera c;
    c.orthographic = true, c.width = 40, c.height = 30, c.orthoHeight = 3;  // 0.1 per pixel
    c.lookAt = {1000, 2000, 5}, c.eye = {1000, 2000, 50};
    c.up = Eigen::Vector3d(std::cos(0.3), std::sin(0.3), 0);
    auto text = WorldFileText(c);
    ASSERT_TRUE(text) << text.error();
    std::istringstream in(*text);
    double A, D, B, E, C, F;
    in >> A >> D >> B >> E >> C >> F;
    const camera::PixelProjection p = camera::MakePixelProjection(c, Eigen::Vector3d(1000, 2000, 0));
    for (const auto& [col, row] : {std::pair{0, 0}, std::pair{39, 0}, std::pair{7, 29}}) {
        const Eigen::Vector3d world(A * col + B * row + C, D * col + E * row + F, 0);
        float px = 0, py = 0;
        ASSERT_TRUE(p.Project((world - Eigen::Vector3d(1000, 2000, 0)).cast<float>(), px, py));
        EXPECT_NEAR(px, col + 0.5, 1e-3);  // the centre of pixel (col, row)
        EXPECT_NEAR(py, row + 0.5, 1e-3);
    }
    c.eye = {1000, 1990, 50};  // oblique: not a plan
    EXPECT_FALSE(WorldFileText(c));
    c.orthographic = false, c.eye = {1000, 2000, 50};
    EXPECT_FALSE(WorldFileText(c));
}

TEST(MapScale, TheRequestsScaleSetsTheOrthoHeightInTheCrsUnit) {
    PointCloud cloud;
    for (int i = 0; i < 64; ++i) cloud.x.push_back(float(i % 8)), cloud.y.push_back(float(i / 8)), cloud.z.push_back(0);
    cloud.crs.geoKeys = {1, 1, 0, 1, 3076, 0, 1, 9002};  // feet
    pipelines::RenderRequest r;
    r.width = 64, r.height = 50, r.repeat = 2, r.orthographic = true, r.scale = 100, r.dpi = 254, r.shading = false;
    r.opacity.reset();
    r.viewFrom = NamedView::Top;
    auto prepared = pipelines::PrepareCloud(cloud, r);
    ASSERT_TRUE(prepared) << prepared.error();
    auto render = pipelines::PrepareRender(*prepared, r);
    ASSERT_TRUE(render) << render.error();
    EXPECT_NEAR(render->report.camera.orthoHeight, 50 * 0.01 / 0.3048, 1e-12);
    const std::string command = pipelines::EquivalentOptions(render->report.resolved, render->report.camera);
    EXPECT_NE(command.find(" --view-from top --ortho --scale 1:100 --dpi 254 "), std::string::npos) << command;
    r.orthographic = false;
    EXPECT_EQ(pipelines::Validate(r).error(), "scale: a map scale needs an orthographic view (ortho)");
}

}  // namespace
}  // namespace lucent::figures
