// Clip boxes, slabs and sections: the token syntax, the kept region, and the contract
// that removed points contribute nothing while kept points keep their ids.
#include "lucent/pipelines/Clipping.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "lucent/index/NormalEstimation.h"
#include "lucent/pipelines/RenderPipeline.h"
#include "lucent/pipelines/StoreySlab.h"
#include "lucent/scene/SceneGenerator.h"

namespace lucent::pipelines {
namespace {

PointCloud Building(std::size_t points, bool normals) {
    scene::SceneOptions o;
    o.kind = scene::SceneKind::Building, o.points = points, o.seed = 5, o.normals = normals;
    return *scene::GenerateScene(o);
}

TEST(Clipping, TokensRoundTripAndErrorsNameTheField) {
    auto box = ParseClipBox("1,2,3,4,5,6.5");
    ASSERT_TRUE(box) << box.error();
    EXPECT_EQ(box->min, Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(box->max, Eigen::Vector3d(4, 5, 6.5));
    EXPECT_EQ(*ParseClipBox(FormatClipBox(*box)), *box);
    auto slab = ParseClipSlab("z:0.5:3");
    ASSERT_TRUE(slab) << slab.error();
    EXPECT_EQ(slab->normal, Eigen::Vector3d::UnitZ());
    EXPECT_EQ(slab->offset, 0.5);
    EXPECT_EQ(slab->thickness, 3);
    EXPECT_EQ(FormatClipSlab(*slab), "z:0.5:3");
    auto tilted = ParseClipSlab("0.6,0,0.8:-1:2");
    ASSERT_TRUE(tilted) << tilted.error();
    EXPECT_EQ(*ParseClipSlab(FormatClipSlab(*tilted)), *tilted);
    auto section = ParseSection("1,0,0:500000.25");
    ASSERT_TRUE(section) << section.error();
    EXPECT_EQ(FormatSection(*section), "x:500000.25");
    EXPECT_EQ(*ParseSection("x:500000.25"), *section);

    EXPECT_EQ(ParseClipBox("1,2,3,4,5").error().rfind("clip_box: expected xmin,ymin,zmin,xmax,ymax,zmax", 0), 0u);
    EXPECT_EQ(ParseClipBox("4,2,3,1,5,6").error(), "clip_box: each min must be <= its max, got '4,2,3,1,5,6'");
    EXPECT_EQ(ParseClipSlab("w:0:3").error().rfind("clip_slab: expected AXIS:OFFSET:THICKNESS", 0), 0u);
    EXPECT_EQ(ParseClipSlab("z:0:-1").error(), "clip_slab: the thickness must be >= 0, got 'z:0:-1'");
    EXPECT_EQ(ParseSection("0,0,0:1").error(), "section: the normal must not be zero, got '0,0,0:1'");
    EXPECT_EQ(ParseSection("z:1:2").error().rfind("section: expected nx,ny,nz:OFFSET", 0), 0u);
    ClipRegion invertAlone;
    invertAlone.invert = true;
    EXPECT_EQ(ValidateClip(invertAlone).error(), "clip_invert: there is no clip box, slab or section to invert");
}

TEST(Clipping, KeptIsTheUnionOfBoxesWithinEverySlabAndSection) {
    ClipRegion clip;
    clip.boxes = {{{0, 0, 0}, {1, 1, 1}}, {{2, 0, 0}, {3, 1, 1}}};
    EXPECT_TRUE(KeepsPoint(clip, {0.5, 0.5, 0.5}));
    EXPECT_TRUE(KeepsPoint(clip, {2.5, 0.5, 0.5}));
    EXPECT_FALSE(KeepsPoint(clip, {1.5, 0.5, 0.5}));
    clip.slabs = {{Eigen::Vector3d::UnitZ(), 0.25, 0.5}};  // 0.25 <= z <= 0.75
    EXPECT_TRUE(KeepsPoint(clip, {0.5, 0.5, 0.5}));
    EXPECT_FALSE(KeepsPoint(clip, {0.5, 0.5, 0.9}));
    clip.sections = {{Eigen::Vector3d::UnitX(), 2.6}};  // x <= 2.6
    EXPECT_TRUE(KeepsPoint(clip, {2.5, 0.5, 0.5}));
    EXPECT_FALSE(KeepsPoint(clip, {2.7, 0.5, 0.5}));
    clip.invert = true;
    EXPECT_FALSE(KeepsPoint(clip, {2.5, 0.5, 0.5}));
    EXPECT_TRUE(KeepsPoint(clip, {2.7, 0.5, 0.5}));
    EXPECT_TRUE(KeepsPoint(clip, {1.5, 0.5, 0.5}));
}

// UTM magnitudes: the box is in world coordinates, tested in double.
TEST(Clipping, CutsInTheWorldFrameNotTheOffsets) {
    PointCloud c;
    c.origin = {500000, 4200000, 100};
    for (int i = 0; i < 100; ++i) c.x.push_back(float(i) * 0.01f), c.y.push_back(0), c.z.push_back(0);
    ClipRegion clip;
    clip.boxes = {{{500000.195, 4199999, 99}, {500000.505, 4200001, 101}}};
    std::vector<std::uint64_t> ids;
    std::vector<std::size_t> ends{40, 100};
    auto kept = ClipCloud(c, clip, ends, ids);
    ASSERT_TRUE(kept) << kept.error();
    EXPECT_EQ(*kept, 31u);  // x = 0.20 .. 0.50
    ASSERT_EQ(ids.size(), 31u);
    EXPECT_EQ(ids.front(), 20u);
    EXPECT_EQ(ids.back(), 50u);
    EXPECT_FLOAT_EQ(c.x.front(), 0.2f);
    EXPECT_EQ(ends, (std::vector<std::size_t>{20, 31}));  // input 1 kept 20..39, input 2 40..50

    ClipRegion none;
    none.sections = {{Eigen::Vector3d::UnitZ(), 50}};  // z <= 50, the points are at z = 100
    std::vector<std::uint64_t> noIds;
    EXPECT_EQ(ClipCloud(c, none, {}, noIds).error(),
              "section: keeps none of the cloud's 31 points (coordinates are world ones, as `lucent info` prints the "
              "bounds)");
}

// The test: with an explicit camera and natural density, clipping renders what a
// copy of the cloud with the removed points moved behind the camera renders.
TEST(Clipping, ImageEqualsTheCopyWithTheRemovedPointsBehindTheCamera) {
    const PointCloud building = Building(60000, true);
    RenderRequest r;
    r.width = 160, r.height = 120, r.repeat = 16, r.opacity.reset(), r.threads = 2;
    r.eye = Eigen::Vector3d(-14, -18, 14), r.lookAt = Eigen::Vector3d(10, 6, 3), r.up = Eigen::Vector3d::UnitZ();
    RenderRequest clipped = r;
    clipped.clip.boxes = {{{-1, -1, -1}, {12, 13, 10}}, {{15, -1, -1}, {21, 5, 10}}};
    clipped.clip.slabs = {{Eigen::Vector3d::UnitZ(), 0.5, 4}};
    clipped.clip.sections = {{Eigen::Vector3d(1, 1, 0), 26}};

    PointCloud copy = building;
    const Eigen::Vector3d behind = *r.eye + 50.0 * (*r.eye - *r.lookAt).normalized();
    std::size_t moved = 0;
    for (std::size_t i = 0; i < copy.Size(); ++i) {
        if (KeepsPoint(clipped.clip, copy.World(i))) continue;
        const Eigen::Vector3f p = (behind - copy.origin).cast<float>();
        copy.x[i] = p.x(), copy.y[i] = p.y(), copy.z[i] = p.z();
        ++moved;
    }
    ASSERT_GT(moved, 10000u);
    ASSERT_LT(moved, 50000u);
    auto a = RenderCloud(building, clipped);
    ASSERT_TRUE(a) << a.error();
    auto b = RenderCloud(copy, r);
    ASSERT_TRUE(b) << b.error();
    EXPECT_EQ(a->report.clippedPoints, moved);
    EXPECT_EQ(a->report.points, building.Size() - moved);
    EXPECT_EQ(a->image.rgb, b->image.rgb);
    // Not trivially: the removed points did show without the clip.
    auto whole = RenderCloud(building, r);
    ASSERT_TRUE(whole);
    EXPECT_NE(whole->image.rgb, a->image.rgb);
}

// Kept points keep their global ids: every splat of the clipped buffer is a splat of the
// whole cloud's, in the same subsets (the ids key the subsets and the draw keys).
TEST(Clipping, KeptPointsKeepTheirIdsAndSubsets) {
    RenderRequest r;
    r.width = 160, r.height = 120, r.repeat = 16, r.opacity.reset(), r.threads = 2, r.up = Eigen::Vector3d::UnitZ();
    auto whole = PrepareCloud(Building(30000, true), r);
    ASSERT_TRUE(whole);
    auto full = PrepareRender(*whole, r);
    ASSERT_TRUE(full);
    RenderRequest clipped = r;
    clipped.clip.sections = {{Eigen::Vector3d::UnitX(), 9}};
    auto part = PrepareCloud(Building(30000, true), clipped);
    ASSERT_TRUE(part) << part.error();
    ASSERT_FALSE(part->globalIds.empty());
    auto cut = PrepareRender(*part, clipped);
    ASSERT_TRUE(cut);
    // (draw key, subset bucket) of every splat.
    const auto keys = [](const spbr::SplatBuffer& b) {
        std::set<std::pair<std::uint32_t, std::size_t>> k;
        for (std::size_t f = 0; f < std::size_t(b.repeat); ++f)
            for (std::size_t s = b.groups[0].bucketStart[f]; s < b.groups[0].bucketStart[f + 1]; ++s)
                k.emplace(b.splats[s].drawKey, f);
        return k;
    };
    ASSERT_EQ(full->buffer.groups.size(), 1u);
    ASSERT_EQ(cut->buffer.groups.size(), 1u);
    const auto all = keys(full->buffer), kept = keys(cut->buffer);
    EXPECT_EQ(kept.size(), part->cloud.Size());
    EXPECT_TRUE(std::includes(all.begin(), all.end(), kept.begin(), kept.end()));
    for (std::size_t i = 0; i < part->cloud.Size(); i += 97) EXPECT_LE(part->cloud.World(i).x(), 9.0);
    // The default framing follows the kept region: the look-at lies in it.
    EXPECT_LT(cut->report.camera.lookAt.x(), 9.0);
    EXPECT_GT(full->report.camera.lookAt.x(), 9.0);
}

// Normals Lucent estimates for kept points come from kept points only, whether the clip
// is applied at preparation (the CLI) or to a cloud prepared whole (the viewer).
TEST(Clipping, NormalsOfKeptPointsAreEstimatedOnTheKeptPoints) {
    RenderRequest r;
    r.threads = 2, r.up = Eigen::Vector3d::UnitZ(), r.opacity.reset();
    r.clip.slabs = {{Eigen::Vector3d::UnitZ(), 0.05, 3}};
    const PointCloud building = Building(40000, false);
    auto clipped = PrepareCloud(building, r);
    ASSERT_TRUE(clipped) << clipped.error();
    ASSERT_TRUE(clipped->estimatedNormals);

    PointCloud own = building;  // the kept points alone, normals estimated on them
    std::vector<std::uint64_t> ids;
    ASSERT_TRUE(ClipCloud(own, r.clip, {}, ids));
    index::NormalOptions options;
    options.threads = 2;
    ASSERT_TRUE(index::EstimateNormals(own, options));
    EXPECT_EQ(clipped->cloud.nx, own.nx);
    EXPECT_EQ(clipped->cloud.nz, own.nz);
    EXPECT_EQ(clipped->globalIds, ids);

    RenderRequest unclipped = r;
    unclipped.clip = {};
    auto whole = PrepareCloud(building, unclipped);
    ASSERT_TRUE(whole);
    auto viewer = ClipPreparedCloud(*whole, r.clip, 2);
    ASSERT_TRUE(viewer) << viewer.error();
    EXPECT_EQ(viewer->cloud.x, clipped->cloud.x);
    EXPECT_EQ(viewer->cloud.nx, clipped->cloud.nx);
    EXPECT_EQ(viewer->globalIds, clipped->globalIds);
    EXPECT_EQ(viewer->clippedPoints, clipped->clippedPoints);
    EXPECT_EQ(viewer->cloud.rgba, clipped->cloud.rgba);
    ASSERT_NE(viewer->cloud.FindAttribute("part"), nullptr);
    EXPECT_EQ(viewer->cloud.FindAttribute("part")->As<std::uint8_t>(), clipped->cloud.FindAttribute("part")->As<std::uint8_t>());
    EXPECT_EQ(whole->cloud.Size(), building.Size());  // the whole prepared cloud is left as it was
    // ... and differ from the whole cloud's at the cut (the slab's bottom face lost its floor).
    std::size_t differ = 0;
    for (std::size_t k = 0; k < ids.size(); ++k) differ += whole->cloud.nz[ids[k]] != own.nz[k];
    EXPECT_GT(differ, 0u);
}

// "Slab = this storey": the building's ground floor (z = 0) to its ceiling (2.8), and
// its upper floor (3.0) to the eaves' ceiling (5.5).
TEST(Clipping, StoreySlabSpansAFloorToTheCeilingAboveIt) {
    RenderRequest r;
    r.threads = 2;
    auto prepared = PrepareCloud(Building(200000, true), r);
    ASSERT_TRUE(prepared && prepared->orientations);
    const auto ground = StoreySlab(*prepared->orientations, {10, 6, 1.5});
    ASSERT_TRUE(ground);
    EXPECT_NEAR(ground->normal.z(), 1.0, 1e-3);
    EXPECT_NEAR(ground->offset, -0.03 * 2.8, 0.02);
    EXPECT_NEAR(ground->thickness, 2.8, 0.02);
    const auto upper = StoreySlab(*prepared->orientations, {10, 6, 4.0});
    ASSERT_TRUE(upper);
    EXPECT_NEAR(upper->offset, 3.0 - 0.03 * 2.5, 0.02);
    EXPECT_NEAR(upper->thickness, 2.5, 0.02);
    // Kept: the floor and the walls on it, not the ceiling.
    ClipRegion clip;
    clip.slabs = {*ground};
    EXPECT_TRUE(KeepsPoint(clip, {10, 6, 0.0}));
    EXPECT_TRUE(KeepsPoint(clip, {10, 6, 2.7}));
    EXPECT_FALSE(KeepsPoint(clip, {10, 6, 2.8}));
}

TEST(Clipping, TheEquivalentCommandCarriesTheClip) {
    RenderRequest r;
    r.clip.boxes = {{{0, 0, 0}, {1, 2, 3}}};
    r.clip.slabs = {{Eigen::Vector3d::UnitZ(), 0, 3}};
    r.clip.sections = {{Eigen::Vector3d(0.5, 0.5, 0), 7.25}};
    r.clip.invert = true;
    const std::string s = EquivalentOptions(r, ResolveCamera(r, Building(2000, true)));
    EXPECT_NE(s.find(" --clip-box 0,0,0,1,2,3 --clip-slab z:0:3 --section 0.5,0.5,0:7.25 --clip-invert"), std::string::npos)
        << s;
}

}  // namespace
}  // namespace lucent::pipelines
