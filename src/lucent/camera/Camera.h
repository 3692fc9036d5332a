#pragma once
// A pinhole (perspective) or orthographic camera in world coordinates (double), and
// its projection into pixels for points stored as float offsets from a cloud origin.
//
// Conventions: view space has x right, y up, z toward the viewer (so the camera looks
// down -z); image rows run from the top. "Depth" is the distance along the viewing
// direction, positive in front of the eye.
#include <Eigen/Core>

#include "lucent/core/PointCloud.h"

namespace lucent::camera {

struct Camera {
    Eigen::Vector3d eye{0, 0, 1};
    Eigen::Vector3d lookAt{0, 0, 0};
    Eigen::Vector3d up{0, 0, 1};     // world up hint; need not be orthogonal to the view
    double fovYDegrees = 45.0;       // perspective: vertical field of view
    bool orthographic = false;
    double orthoHeight = 1.0;        // orthographic: visible height in world units
    int width = 1024, height = 1024; // pixels

    bool operator==(const Camera&) const = default;

    // Orthonormal view basis in world space.
    Eigen::Vector3d Forward() const;  // unit, from eye toward lookAt
    Eigen::Vector3d Right() const;
    Eigen::Vector3d TrueUp() const;   // Right x Forward

    double LookAtDistance() const { return (lookAt - eye).norm(); }
    // Side length, in world units, of one pixel's footprint at `depth` (for an
    // orthographic camera the same at every depth).
    double PixelFootprintAt(double depth) const;

    // Rotation from world to view space (rows: right, up, -forward).
    Eigen::Matrix3d ViewFromWorld() const;
};

// Points to pixels for one cloud: positions are float offsets from `origin`. Used in
// the renderer's hot loop, so all float and branch-free per point.
struct PixelProjection {
    Eigen::Vector3f eye;             // the eye, as an offset from the cloud origin
    Eigen::Vector3f right, up, forward;
    float focalPx = 1;               // perspective: pixels per unit of (lateral / depth)
    float pxPerWorld = 1;            // orthographic: pixels per world unit
    float cx = 0, cy = 0;            // image centre, in pixels
    bool orthographic = false;

    // The pixel position (x right, y down) of a point given as an offset from the origin;
    // false for a point at or behind the eye in perspective.
    bool Project(const Eigen::Vector3f& offset, float& px, float& py) const {
        const Eigen::Vector3f d = offset - eye;
        const float depth = d.dot(forward);
        if (!orthographic && !(depth > 0)) return false;
        const float scale = orthographic ? pxPerWorld : focalPx / depth;
        px = cx + scale * d.dot(right), py = cy - scale * d.dot(up);
        return true;
    }
};

PixelProjection MakePixelProjection(const Camera& camera, const Eigen::Vector3d& origin);

// The default view: the whole box framed from an oblique viewpoint above one corner
// (the view direction has a horizontal component along both horizontal axes and comes
// down at about 35 degrees), so `lucent render scan.ply -o out.png` works with no
// other option. `up` is the world up (+Z by default, the LAS convention).
Camera FrameBounds(const Eigen::Vector3d& boundsMin, const Eigen::Vector3d& boundsMax,
                   const Eigen::Vector3d& up, double fovYDegrees, bool orthographic,
                   int width, int height);

// The same fit for an eye in the unit direction `toEye` from the box's centre, `up` the hint
// for the screen's vertical (named views: a plan, an elevation square to the walls).
Camera FrameBoundsFrom(const Eigen::Vector3d& boundsMin, const Eigen::Vector3d& boundsMax,
                       const Eigen::Vector3d& toEye, const Eigen::Vector3d& up, double fovYDegrees,
                       bool orthographic, int width, int height);

// Two unit vectors orthogonal to `up` and each other: the "horizontal" axes used to
// name directions (e.g. the world x axis projected, or y if up is along x).
void HorizontalAxes(const Eigen::Vector3d& up, Eigen::Vector3d& h1, Eigen::Vector3d& h2);

}  // namespace lucent::camera
