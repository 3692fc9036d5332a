// A two-storey house, sampled like a terrestrial scan (see SceneGenerator.h).
//
// Plan (x east, y north, metres; outer walls 0.3 m thick, partitions 0.12 m):
//   ground floor  living room (SW), kitchen (NW), hall with the staircase and the front
//                 door (middle, x 8..14), two rooms (E)
//   upper floor   four bedrooms around a landing hall with the stair opening
//   levels        ground floor z = 0, slab 2.8..3.0, upper ceiling 5.5 = eaves,
//                 gable roof (1:2 pitch) to the ridge at z = 8.5 along x, chimney to 9.5
#include <algorithm>
#include <vector>

#include "lucent/scene/SceneGenerator.h"

namespace lucent::scene {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kLengthM = 20.0, kDepthM = 12.0;
constexpr double kOuterWallM = 0.3, kPartitionM = 0.12;
constexpr double kCeilingM = 2.8, kUpperFloorM = 3.0, kEavesM = 5.5, kRidgeM = 8.5;
constexpr double kEavesOverhangM = 0.5, kGableOverhangM = 0.3;
constexpr double kStairStartXM = 8.5, kStairGoingM = 0.27, kStairY0M = 10.5;
constexpr int kRisers = 16;  // 16 x 0.1875 m = 3.0 m from floor to floor

const Vector3d kX = Vector3d::UnitX(), kY = Vector3d::UnitY(), kZ = Vector3d::UnitZ();

Material MakeMaterial(std::uint32_t rgba, Part part, Pattern pattern = Pattern::Solid,
                      Vector3d stripeDir = Vector3d::UnitX(), double periodM = 0.2) {
    Material m;
    m.rgba = rgba;
    m.part = part;
    m.pattern = pattern;
    m.stripeDir = stripeDir;
    m.periodM = periodM;
    return m;
}

// An opening through a wall: along the wall from its start, and absolute heights.
struct Opening {
    double s0, s1, z0, z1;
};

// A straight wall of some thickness between heights z0 and z1. Its side "+m" is the
// centre line's direction turned clockwise (to the right when walking from start to
// end): outer walls run anticlockwise, so +m is outside.
struct Wall {
    Vector2d start, end;
    double thickness, z0, z1;
    std::vector<Opening> openings;  // sorted by s0, not overlapping
    Material plusSide, minusSide, reveal;
    bool capStart = false, capEnd = false;
};

void AddWall(std::vector<Surface>& out, const Wall& w) {
    const Vector2d dir2 = (w.end - w.start).normalized();
    const double length = (w.end - w.start).norm();
    const Vector3d d(dir2.x(), dir2.y(), 0.0), m(dir2.y(), -dir2.x(), 0.0);
    const Vector3d p0(w.start.x(), w.start.y(), 0.0);
    const double half = 0.5 * w.thickness;
    const auto at = [&](double s, double offset, double z) -> Vector3d { return p0 + s * d + offset * m + z * kZ; };

    // Each face is the wall rectangle minus the openings, cut into vertical strips.
    for (const double side : {1.0, -1.0}) {
        const Material& mat = side > 0 ? w.plusSide : w.minusSide;
        const auto rect = [&](double s0, double z0, double s1, double z1) {
            if (s1 - s0 > 1e-9 && z1 - z0 > 1e-9)
                out.push_back(Quad(at(s0, side * half, z0), (s1 - s0) * d, (z1 - z0) * kZ, side * m, mat));
        };
        double cursor = 0.0;
        for (const Opening& o : w.openings) {
            rect(cursor, w.z0, o.s0, w.z1);
            rect(o.s0, w.z0, o.s1, o.z0);
            rect(o.s0, o.z1, o.s1, w.z1);
            cursor = o.s1;
        }
        rect(cursor, w.z0, length, w.z1);
    }
    // Reveals: the faces inside each opening, across the wall's thickness.
    for (const Opening& o : w.openings) {
        out.push_back(Quad(at(o.s0, -half, o.z0), w.thickness * m, (o.z1 - o.z0) * kZ, d, w.reveal));
        out.push_back(Quad(at(o.s1, -half, o.z0), w.thickness * m, (o.z1 - o.z0) * kZ, -d, w.reveal));
        if (o.z0 > w.z0) out.push_back(Quad(at(o.s0, -half, o.z0), (o.s1 - o.s0) * d, w.thickness * m, kZ, w.reveal));
        if (o.z1 < w.z1) out.push_back(Quad(at(o.s0, -half, o.z1), (o.s1 - o.s0) * d, w.thickness * m, -kZ, w.reveal));
    }
    if (w.capStart) out.push_back(Quad(at(0.0, -half, w.z0), w.thickness * m, (w.z1 - w.z0) * kZ, -d, w.plusSide));
    if (w.capEnd) out.push_back(Quad(at(length, -half, w.z0), w.thickness * m, (w.z1 - w.z0) * kZ, d, w.plusSide));
}

// Openings given by world coordinate ranges along the wall's axis (x for walls along x,
// y for walls along y), converted to distances from the wall's start.
std::vector<Opening> Along(const Wall& w, std::vector<Opening> worldRanges) {
    const Vector2d dir = (w.end - w.start).normalized();
    const bool alongX = std::abs(dir.x()) > 0.5;
    const double origin = alongX ? w.start.x() : w.start.y();
    const double sign = alongX ? dir.x() : dir.y();
    for (Opening& o : worldRanges) {
        const double a = (o.s0 - origin) * sign, b = (o.s1 - origin) * sign;
        o.s0 = std::min(a, b), o.s1 = std::max(a, b);
    }
    std::sort(worldRanges.begin(), worldRanges.end(), [](const Opening& a, const Opening& b) { return a.s0 < b.s0; });
    return worldRanges;
}

// A horizontal rectangle [x0, x1] x [y0, y1] at height z minus an axis-aligned hole
// inside it, as up to four rectangles.
void AddSlabFace(std::vector<Surface>& out, double x0, double x1, double y0, double y1, double z,
                 const Vector2d& holeLo, const Vector2d& holeHi, const Vector3d& facing, const Material& mat) {
    const auto rect = [&](double ax, double bx, double ay, double by) {
        if (bx - ax > 1e-9 && by - ay > 1e-9)
            out.push_back(Quad({ax, ay, z}, (bx - ax) * kX, (by - ay) * kY, facing, mat));
    };
    rect(x0, x1, y0, holeLo.y());
    rect(x0, x1, holeHi.y(), y1);
    rect(x0, holeLo.x(), holeLo.y(), holeHi.y());
    rect(holeHi.x(), x1, holeLo.y(), holeHi.y());
}

}  // namespace

SceneDescription DescribeBuilding() {
    SceneDescription scene;
    scene.name = "building";
    scene.colourJitter = 0.04;
    std::vector<Surface>& out = scene.surfaces;

    const Material exterior = MakeMaterial(PackRgb(222, 206, 170), Part::OuterWall);
    const Material outerInside = MakeMaterial(PackRgb(238, 234, 224), Part::OuterWall);
    const Material partition = MakeMaterial(PackRgb(228, 224, 210), Part::InnerWall);
    const Material wood = MakeMaterial(PackRgb(156, 106, 62), Part::Floor, Pattern::Planks, kY, 0.2);
    const Material slabEdge = MakeMaterial(PackRgb(165, 160, 150), Part::Floor);
    const Material ceiling = MakeMaterial(PackRgb(242, 240, 234), Part::Ceiling);
    // Blue-grey granite: unlike the plaster and the wood, so the flight stands out.
    const Material tread = MakeMaterial(PackRgb(150, 158, 176), Part::Stairs);
    const Material riser = MakeMaterial(PackRgb(118, 125, 142), Part::Stairs);
    const Material brick = MakeMaterial(PackRgb(136, 62, 48), Part::Roof);

    const double t = kOuterWallM, in0x = t, in1x = kLengthM - t, in0y = t, in1y = kDepthM - t;
    constexpr double kWin0 = 0.9, kWin1 = 2.2, kDoor1 = 2.2, kUpWin0 = 3.9, kUpWin1 = 5.1;

    // Outer walls, anticlockwise; south and north run the full length and cap the corners.
    const auto outerWall = [&](Vector2d a, Vector2d b, bool caps) {
        Wall w{a, b, t, 0.0, kEavesM, {}, exterior, outerInside, exterior, caps, caps};
        return w;
    };
    const auto windows = [&](std::initializer_list<std::pair<double, double>> ground,
                             std::initializer_list<std::pair<double, double>> upper) {
        std::vector<Opening> o;
        for (auto [a, b] : ground) o.push_back({a, b, kWin0, kWin1});
        for (auto [a, b] : upper) o.push_back({a, b, kUpWin0, kUpWin1});
        return o;
    };
    {
        Wall south = outerWall({0.0, 0.5 * t}, {kLengthM, 0.5 * t}, true);
        auto o = windows({{1.8, 3.3}, {4.7, 6.2}, {15.2, 16.7}, {17.6, 19.0}},
                         {{1.8, 3.3}, {4.7, 6.2}, {10.25, 11.75}, {15.2, 16.7}, {17.6, 19.0}});
        o.push_back({10.4, 11.6, 0.0, kDoor1});  // the front door
        south.openings = Along(south, o);
        AddWall(out, south);

        Wall east = outerWall({kLengthM - 0.5 * t, in0y}, {kLengthM - 0.5 * t, in1y}, false);
        east.openings = Along(east, windows({{2.2, 3.7}, {8.3, 9.8}}, {{2.2, 3.7}, {8.3, 9.8}}));
        AddWall(out, east);

        Wall north = outerWall({kLengthM, kDepthM - 0.5 * t}, {0.0, kDepthM - 0.5 * t}, true);
        north.openings = Along(north, windows({{2.5, 4.0}, {5.5, 7.0}, {15.5, 17.0}},
                                              {{2.5, 4.0}, {5.5, 7.0}, {10.25, 11.75}, {15.5, 17.0}}));
        AddWall(out, north);

        Wall west = outerWall({0.5 * t, in1y}, {0.5 * t, in0y}, false);
        west.openings = Along(west, windows({{2.2, 3.7}, {8.3, 9.8}}, {{2.2, 3.7}, {8.3, 9.8}}));
        AddWall(out, west);
    }

    // Gables: outside faces flush with the roof planes, inside faces under them.
    for (const double x : {0.0, kLengthM}) {
        const double inner = x == 0.0 ? t : kLengthM - t;
        const Vector3d outward = x == 0.0 ? -kX : kX;
        out.push_back(Triangle({x, 0, kEavesM}, {x, kDepthM, kEavesM}, {x, 0.5 * kDepthM, kRidgeM}, outward, exterior));
        out.push_back(Triangle({inner, in0y, kEavesM}, {inner, in1y, kEavesM}, {inner, 0.5 * kDepthM, kRidgeM},
                               -outward, outerInside));
    }

    // Partitions: ground floor up to the slab, upper floor up to the ceiling.
    const auto partitionWall = [&](Vector2d a, Vector2d b, double z0, double z1, std::vector<Opening> doorsWorld) {
        Wall w{a, b, kPartitionM, z0, z1, {}, partition, partition, partition, false, false};
        w.openings = Along(w, std::move(doorsWorld));
        AddWall(out, w);
    };
    const double h = 0.5 * kPartitionM;
    const auto doors = [](std::initializer_list<std::pair<double, double>> ranges, double z0) {
        std::vector<Opening> o;
        for (auto [a, b] : ranges) o.push_back({a, b, z0, z0 + 2.1});
        return o;
    };
    partitionWall({8.0, in0y}, {8.0, in1y}, 0.0, kCeilingM, doors({{1.8, 2.7}, {9.0, 9.9}}, 0.0));
    partitionWall({14.0, in0y}, {14.0, in1y}, 0.0, kCeilingM, doors({{1.8, 2.7}, {7.5, 8.4}}, 0.0));
    partitionWall({in0x, 7.0}, {8.0 - h, 7.0}, 0.0, kCeilingM, doors({{5.5, 6.4}}, 0.0));
    partitionWall({14.0 + h, 6.0}, {in1x, 6.0}, 0.0, kCeilingM, {});
    partitionWall({8.0, in0y}, {8.0, in1y}, kUpperFloorM, kEavesM, doors({{2.0, 2.9}, {8.0, 8.9}}, kUpperFloorM));
    partitionWall({14.0, in0y}, {14.0, in1y}, kUpperFloorM, kEavesM, doors({{2.0, 2.9}, {8.0, 8.9}}, kUpperFloorM));
    partitionWall({in0x, 6.0}, {8.0 - h, 6.0}, kUpperFloorM, kEavesM, {});
    partitionWall({14.0 + h, 6.0}, {in1x, 6.0}, kUpperFloorM, kEavesM, {});

    // Floors and ceilings; the staircase rises through a hole in the slab.
    const double riserM = kUpperFloorM / kRisers;
    const double stairEndX = kStairStartXM + (kRisers - 1) * kStairGoingM;
    const Vector2d holeLo(kStairStartXM, kStairY0M), holeHi(stairEndX, in1y);
    AddSlabFace(out, in0x, in1x, in0y, in1y, 0.0, holeLo, holeHi, kZ, wood);
    AddSlabFace(out, in0x, in1x, in0y, in1y, kCeilingM, holeLo, holeHi, -kZ, ceiling);
    AddSlabFace(out, in0x, in1x, in0y, in1y, kUpperFloorM, holeLo, holeHi, kZ, wood);
    const double slabM = kUpperFloorM - kCeilingM;
    out.push_back(Quad({holeLo.x(), holeLo.y(), kCeilingM}, (holeHi.x() - holeLo.x()) * kX, slabM * kZ, kY, slabEdge));
    out.push_back(Quad({holeLo.x(), holeLo.y(), kCeilingM}, (holeHi.y() - holeLo.y()) * kY, slabM * kZ, kX, slabEdge));
    out.push_back(Quad({in0x, in0y, kEavesM}, (in1x - in0x) * kX, (in1y - in0y) * kY, -kZ, ceiling));

    // The staircase: a solid stone flight along the north wall, rising towards +x.
    const double stairWidthM = in1y - kStairY0M;
    for (int k = 1; k <= kRisers; ++k) {
        const double x0 = kStairStartXM + (k - 1) * kStairGoingM;
        const double zTop = k * riserM;
        out.push_back(Quad({x0, kStairY0M, zTop - riserM}, stairWidthM * kY, riserM * kZ, -kX, riser));
        if (k == kRisers) break;  // the last riser climbs onto the upper floor
        out.push_back(Quad({x0, kStairY0M, zTop}, kStairGoingM * kX, stairWidthM * kY, kZ, tread));
        out.push_back(Quad({x0, kStairY0M, 0.0}, kStairGoingM * kX, zTop * kZ, -kY, riser));
    }

    // Gable roof along x, tiled in courses running up the slope, with a chimney.
    const double slope = (kRidgeM - kEavesM) / (0.5 * kDepthM);
    const double roofLengthM = kLengthM + 2 * kGableOverhangM;
    const double eaveZ = kEavesM - kEavesOverhangM * slope;
    const double run = 0.5 * kDepthM + kEavesOverhangM;
    const Vector3d upSouth(0, run, run * slope), upNorth(0, -run, run * slope);
    out.push_back(Quad({-kGableOverhangM, -kEavesOverhangM, eaveZ}, roofLengthM * kX, upSouth, {0, -1, 1},
                       MakeMaterial(PackRgb(170, 74, 50), Part::Roof, Pattern::Courses, upSouth.normalized(), 0.33)));
    out.push_back(Quad({-kGableOverhangM, kDepthM + kEavesOverhangM, eaveZ}, roofLengthM * kX, upNorth, {0, 1, 1},
                       MakeMaterial(PackRgb(170, 74, 50), Part::Roof, Pattern::Courses, upNorth.normalized(), 0.33)));
    AddBox(out, {15.5, 7.0, 7.5}, {16.2, 7.7, 9.5}, brick, /*skipBottom=*/true);

    // Scanner stations: one per room at tripod height (two in the hall, one of them at
    // the foot of the stairs), six around the house.
    for (const Vector2d& room : {Vector2d(4.15, 3.6), Vector2d(4.15, 9.35), Vector2d(11.0, 4.0), Vector2d(10.0, 9.0),
                                 Vector2d(16.9, 3.15), Vector2d(16.9, 8.85)})
        scene.density.stationsM.emplace_back(room.x(), room.y(), 1.6);
    for (const Vector2d& room : {Vector2d(4.15, 3.15), Vector2d(4.15, 8.85), Vector2d(11.0, 5.0),
                                 Vector2d(16.9, 3.15), Vector2d(16.9, 8.85)})
        scene.density.stationsM.emplace_back(room.x(), room.y(), kUpperFloorM + 1.6);
    for (const Vector2d& outside : {Vector2d(-5, -5), Vector2d(10, -7), Vector2d(25, -5), Vector2d(25, 17),
                                    Vector2d(10, 19), Vector2d(-5, 17)})
        scene.density.stationsM.emplace_back(outside.x(), outside.y(), 1.7);
    scene.density.fullDensityRadiusM = 2.0;
    scene.density.floorWeight = 0.05;
    return scene;
}

}  // namespace lucent::scene
