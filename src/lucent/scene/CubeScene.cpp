#include "lucent/scene/SceneGenerator.h"

namespace lucent::scene {

// The paper's Fig. 3 model. Lit from the front (-Y) the front face takes the light and
// hides the inside; lit from above every horizontal part (top, bottom, plate, box lid)
// is bright, so the internal structure shows through.
SceneDescription DescribeCube() {
    SceneDescription scene;
    scene.name = "cube";
    const auto material = [](std::uint32_t rgba, Part part) {
        Material m;
        m.rgba = rgba;
        m.part = part;
        return m;
    };
    const Eigen::Vector3d Z = Eigen::Vector3d::UnitZ(), X = Eigen::Vector3d::UnitX();
    AddBox(scene.surfaces, {-0.5, -0.5, -0.5}, {0.5, 0.5, 0.5}, material(PackRgb(120, 170, 230), Part::CubeShell));
    scene.surfaces.push_back(Quad({-0.5, -0.5, 0.0}, {1, 0, 0}, {0, 1, 0}, Z,
                                  material(PackRgb(240, 150, 60), Part::CubePlate)));
    scene.surfaces.push_back(Quad({0.0, -0.5, -0.5}, {0, 1, 0}, {0, 0, 0.5}, X,
                                  material(PackRgb(90, 190, 110), Part::CubeWall)));
    AddBox(scene.surfaces, {-0.2, -0.2, 0.0}, {0.2, 0.2, 0.3}, material(PackRgb(220, 80, 80), Part::CubeInnerBox),
           /*skipBottom=*/true);
    return scene;
}

}  // namespace lucent::scene
