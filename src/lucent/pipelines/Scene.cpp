#include "lucent/pipelines/Scene.h"

#include "lucent/io/FilePaths.h"

namespace lucent::pipelines {

Result<Scene> LoadScene(std::span<const std::filesystem::path> inputs, const io::ReadOptions& options) {
    Scene scene;
    for (const auto& path : inputs) {
        Result<PointCloud> next = Fail("");
        if (io::LowerExtension(path) == ".spbr") {
            auto file = io::ReadSpbrFile(path, options);
            if (!file) return Fail(file.error());
            if (file->settings.forcedColour) {
                const auto& c = *file->settings.forcedColour;
                file->cloud.rgba.assign(file->cloud.Size(), PackRgb(c[0], c[1], c[2]));
            }
            if (!scene.spbr) scene.spbr = file->settings, scene.spbrPath = path;
            next = std::move(file->cloud);
        } else {
            next = io::ReadPointCloud(path, options);
        }
        if (!next) return Fail(next.error());
        if (scene.cloud.Empty() && !scene.cloud.HasColour()) scene.cloud = std::move(*next);
        else scene.cloud.Append(*next);
        scene.inputEnds.push_back(scene.cloud.Size());
    }
    if (scene.cloud.Empty())
        return Fail((inputs.empty() ? std::string("no input") : inputs.front().string()) + ": no points to render");
    return scene;
}

std::vector<std::string> ApplySpbrSettings(const io::SpbrSettings& f, RenderRequest& r,
                                           const std::function<bool(std::string_view)>& givenFn) {
    auto given = [&](std::string_view field) { return givenFn && givenFn(field); };
    std::vector<std::string> notes;
    // The file's author set opacity through its point density and repeat level (SPBR's
    // own model), so keep it unless the user asks for an opacity.
    if (f.repeatLevel && !given("repeat")) r.repeat = *f.repeatLevel;
    if (f.repeatLevel && !given("opacity")) r.opacity.reset();
    if (f.imageResolutionPx && !given("size")) r.width = r.height = *f.imageResolutionPx;
    if (f.background && !given("bg"))
        r.background = Eigen::Vector3f(float((*f.background)[0]), float((*f.background)[1]), float((*f.background)[2])) / 255.f;
    if (f.shading && !*f.shading && !given("shading")) r.shading = false;
    if (f.lambert && !given("kd")) r.kd = f.lambert->kd;
    if (f.lambert && !given("ka")) r.ka = f.lambert->ka;
    if (f.phong) notes.emplace_back("#/PhongShading: Lucent shades with Eqs. 6-7 (Lambert); using its kd and ka");
    if (f.phong && !f.lambert && !given("kd")) r.kd = f.phong->kd;
    if (f.phong && !f.lambert && !given("ka")) r.ka = f.phong->ka;
    if (f.cameraPosition && !given("eye")) r.eye = *f.cameraPosition;
    if (f.lookAt && !given("look_at")) r.lookAt = *f.lookAt;
    if (f.viewAngleDeg && !given("fov")) r.fovYDegrees = *f.viewAngleDeg;
    if (f.orthographic && !given("ortho")) r.orthographic = *f.orthographic;
    if (f.cameraZoom) notes.emplace_back("#/CameraZoom is ignored: set the eye or the field of view instead");
    return notes;
}

}  // namespace lucent::pipelines
