#pragma once
// The building block of every synthetic scene: a planar parallelogram or triangle with
// one material. Scenes are lists of surfaces; SampleSurfaces (SurfaceSampler.h) turns a
// list into points. Units are metres, world up is +Z.
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace lucent::scene {

// Values of the uint8 "part" attribute column every generated cloud carries, so tests
// (and later the highlighting tests) know which structure a point was sampled from.
enum class Part : std::uint8_t {
    Plane = 0,         // the plane scene
    Floor = 1,         // walkable tops: ground floor, upper floor slab, slab hole edges
    Ceiling = 2,       // undersides of the slabs
    OuterWall = 3,     // both faces of the outer walls and gables, with window/door reveals
    InnerWall = 4,     // partition walls, with door reveals
    Roof = 5,
    Stairs = 6,        // treads, risers and the open side of the staircase
    CubeShell = 10,    // the six faces of the cube
    CubePlate = 11,    // the cube's internal horizontal plate at mid-height
    CubeWall = 12,     // the cube's internal vertical wall below the plate
    CubeInnerBox = 13  // the small box standing on the plate
};

// How the colour varies over a surface: scans of real materials are not one flat colour.
enum class Pattern : std::uint8_t {
    Solid,
    Planks,   // boards of width periodM across stripeDir, each its own tone, dark seams
    Courses,  // tile rows of height periodM along stripeDir, shaded from edge to edge
};

struct Material {
    std::uint32_t rgba = 0xFFFFFFFFu;  // PackRgb
    Part part = Part::Plane;
    Pattern pattern = Pattern::Solid;
    Eigen::Vector3d stripeDir = Eigen::Vector3d::UnitX();  // world-space, unit; for Planks/Courses
    double periodM = 0.2;
};

enum class Shape : std::uint8_t { Parallelogram, Triangle };

// Points corner + s * edgeU + t * edgeV with s, t in [0, 1] (a triangle also has
// s + t <= 1). The normal is edgeU x edgeV normalised: the edge order picks the side.
struct Surface {
    Eigen::Vector3d corner = Eigen::Vector3d::Zero();
    Eigen::Vector3d edgeU = Eigen::Vector3d::UnitX();
    Eigen::Vector3d edgeV = Eigen::Vector3d::UnitY();
    Shape shape = Shape::Parallelogram;
    Material material;

    Eigen::Vector3d Normal() const { return edgeU.cross(edgeV).normalized(); }
    double Area() const {
        const double a = edgeU.cross(edgeV).norm();
        return shape == Shape::Triangle ? 0.5 * a : a;
    }
};

// A parallelogram from `corner` along e1 and e2 whose normal points to the side of
// `facing` (the edges are swapped if needed), so builders state intent, not edge order.
Surface Quad(const Eigen::Vector3d& corner, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
             const Eigen::Vector3d& facing, const Material& material);

// Triangle a, b, c with its normal to the side of `facing`.
Surface Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                 const Eigen::Vector3d& facing, const Material& material);

// The six faces of the axis-aligned box [lo, hi], normals outward. `skipBottom` leaves
// out the -Z face (a box standing on something).
void AddBox(std::vector<Surface>& surfaces, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
            const Material& material, bool skipBottom = false);

}  // namespace lucent::scene
