#include "lucent/scene/Surface.h"

namespace lucent::scene {

Surface Quad(const Eigen::Vector3d& corner, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
             const Eigen::Vector3d& facing, const Material& material) {
    Surface s;
    s.corner = corner;
    s.shape = Shape::Parallelogram;
    s.material = material;
    const bool flip = e1.cross(e2).dot(facing) < 0.0;
    s.edgeU = flip ? e2 : e1;
    s.edgeV = flip ? e1 : e2;
    return s;
}

Surface Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                 const Eigen::Vector3d& facing, const Material& material) {
    Surface s = Quad(a, b - a, c - a, facing, material);
    s.shape = Shape::Triangle;
    return s;
}

void AddBox(std::vector<Surface>& surfaces, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
            const Material& material, bool skipBottom) {
    const Eigen::Vector3d size = hi - lo;
    const Eigen::Vector3d ex(size.x(), 0, 0), ey(0, size.y(), 0), ez(0, 0, size.z());
    const Eigen::Vector3d X = Eigen::Vector3d::UnitX(), Y = Eigen::Vector3d::UnitY(), Z = Eigen::Vector3d::UnitZ();
    surfaces.push_back(Quad(lo, ey, ez, -X, material));
    surfaces.push_back(Quad(lo + ex, ey, ez, X, material));
    surfaces.push_back(Quad(lo, ex, ez, -Y, material));
    surfaces.push_back(Quad(lo + ey, ex, ez, Y, material));
    if (!skipBottom) surfaces.push_back(Quad(lo, ex, ey, -Z, material));
    surfaces.push_back(Quad(lo + ez, ex, ey, Z, material));
}

}  // namespace lucent::scene
