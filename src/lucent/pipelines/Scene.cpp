#include "lucent/pipelines/Scene.h"

#include <algorithm>

#include "lucent/io/FilePaths.h"

namespace lucent::pipelines {
namespace {

// The default colour rules for one input before it joins the scene: a constant column
// is treated as absent (dropped). Returns the input's default mode afterwards.
ColourMode SetAsideConstantColumns(PointCloud& input, const std::filesystem::path& path, const io::ReadOptions& options) {
    const ColourStats stats = MeasureColour(input);
    const ColourMode mode = DefaultColourMode(stats);
    const std::string note = ConstantColumnsNote(stats);
    if (note.empty()) return mode;
    if (stats.hasRgb && !stats.RgbVaries()) input.rgba.clear();
    if (!stats.RgbVaries() && stats.hasIntensity && !stats.IntensityVaries())
        std::erase_if(input.attributes, [](const Attribute& a) { return a.name == "intensity"; });
    if (options.warn)
        options.warn(path.string() + ": " + note + ": colouring by " +
                     (mode == ColourMode::Uniform ? std::string("uniform grey") : std::string(Name(mode))) +
                     " (--color to choose)");
    return mode;
}

using InputRange = SceneBuilder::InputRange;

// Where the inputs' default modes differ, one mode for the merged cloud would colour
// some inputs by what they lack (mid grey, or intensity 0: black); colour each input's
// points by its own mode instead, so rgba is the scene's default colour everywhere.
Result<void> ColourInputsByTheirOwnModes(PointCloud& cloud, std::span<const InputRange> inputs) {
    const auto differs = [&](const InputRange& r) { return r.colour != inputs.front().colour; };
    if (inputs.empty() || std::none_of(inputs.begin(), inputs.end(), differs)) return {};
    for (const InputRange& r : inputs)
        if (r.colour != ColourMode::Rgb) LUCENT_TRY(Colourize(cloud, r.colour, r.first, r.count));
    return {};
}

}  // namespace

Result<void> SceneBuilder::Add(PointCloud next, const std::filesystem::path& path, bool forcedColour) {
    if (!colour_ && !next.Empty()) {
        const ColourMode mode = forcedColour ? ColourMode::Rgb : SetAsideConstantColumns(next, path, options_);
        ranges_.push_back({scene_.cloud.Size(), next.Size(), mode});
    }
    if (scene_.cloud.Empty() && !scene_.cloud.HasColour()) scene_.cloud = std::move(next);
    else scene_.cloud.Append(next);
    scene_.inputEnds.push_back(scene_.cloud.Size());
    return {};
}

Result<Scene> SceneBuilder::Finish(const std::string& firstName) {
    if (scene_.cloud.Empty()) return Fail(firstName + ": no points to render");
    LUCENT_TRY(ColourInputsByTheirOwnModes(scene_.cloud, ranges_));
    return std::move(scene_);
}

Result<Scene> LoadScene(std::span<const std::filesystem::path> inputs, const io::ReadOptions& options,
                        std::optional<ColourMode> colour) {
    SceneBuilder builder(options, colour);
    std::optional<io::SpbrSettings> spbr;
    std::filesystem::path spbrPath;
    for (const auto& path : inputs) {
        bool forcedColour = false;
        Result<PointCloud> next = Fail("");
        if (io::LowerExtension(path) == ".spbr") {
            auto file = io::ReadSpbrFile(path, options);
            if (!file) return Fail(file.error());
            forcedColour = ApplyForcedColour(*file);
            if (!spbr) spbr = file->settings, spbrPath = path;
            next = std::move(file->cloud);
        } else {
            next = io::ReadPointCloud(path, options);
        }
        if (!next) return Fail(next.error());
        LUCENT_TRY(builder.Add(std::move(*next), path, forcedColour));
    }
    auto scene = builder.Finish(inputs.empty() ? std::string("no input") : inputs.front().string());
    if (!scene) return Fail(scene.error());  // not LUCENT_TRY: it would copy
    scene->spbr = std::move(spbr);
    scene->spbrPath = std::move(spbrPath);
    return scene;
}

io::PointFields FieldsToRender(const RenderRequest& request, bool viewer) {
    io::PointFields f = io::PointFields::None();
    f.normals = true;
    const ColourMode mode = request.colour.value_or(ColourMode::Rgb);
    f.colour = !request.colour || mode == ColourMode::Rgb;
    f.intensity = !request.colour || mode == ColourMode::Intensity;
    f.classification = mode == ColourMode::Class || viewer;
    if (request.opacityBy && !f.Add(request.opacityBy->attribute)) return {};  // not a LAS column: read everything
    return f;
}

bool ApplyForcedColour(io::SpbrFile& file) {
    if (!file.settings.forcedColour) return false;
    const auto& c = *file.settings.forcedColour;
    file.cloud.rgba.assign(file.cloud.Size(), PackRgb(c[0], c[1], c[2]));
    return true;
}

std::vector<std::string> ApplySpbrSettings(const io::SpbrSettings& f, RenderRequest& r,
                                           const std::function<bool(std::string_view)>& givenFn) {
    auto given = [&](std::string_view field) { return givenFn && givenFn(field); };
    std::vector<std::string> notes;
    // The file's author set opacity through its point density and repeat level (SPBR's
    // own model), so keep it unless the user asks for an opacity.
    if (f.repeatLevel && !given("repeat")) r.repeat = *f.repeatLevel;
    // #/ColorRGB is the author's colour, one for every point: not a constant column to
    // set aside (LoadScene keeps it too).
    if (f.forcedColour && !given("color")) r.colour = ColourMode::Rgb;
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
