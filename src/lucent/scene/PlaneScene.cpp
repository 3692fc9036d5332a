#include "lucent/scene/SceneGenerator.h"

namespace lucent::scene {

SceneDescription DescribePlane() {
    SceneDescription scene;
    scene.name = "plane";
    Material grey;
    grey.rgba = PackRgb(200, 200, 200);
    grey.part = Part::Plane;
    scene.surfaces.push_back(Quad({-5, -5, 0}, {10, 0, 0}, {0, 10, 0}, Eigen::Vector3d::UnitZ(), grey));
    return scene;
}

}  // namespace lucent::scene
