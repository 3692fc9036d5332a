#include "RenderOptions.h"

#include <fmt/core.h>

#include "CliSupport.h"
#include "lucent/shading/Shading.h"

namespace lucent::cli {
namespace {

// "A" or "A,B,...": numbers only; their ranges are the request's to check.
Result<std::vector<double>> ParseOpacities(const std::string& text) {
    std::vector<double> values;
    std::size_t begin = 0;
    while (true) {
        const std::size_t comma = std::min(text.find(',', begin), text.size());
        const std::string item = text.substr(begin, comma - begin);
        try {
            std::size_t used = 0;
            values.push_back(std::stod(item, &used));
            if (used != item.size()) throw std::invalid_argument(item);
        } catch (const std::exception&) {
            return Fail(fmt::format("--opacity: expected A or A,B,... (one per input), numbers in (0, 1), got '{}'", text));
        }
        if (comma == text.size()) return values;
        begin = comma + 1;
    }
}

Result<void> ParseSize(const std::string& text, int& width, int& height) {
    const std::size_t x = text.find('x');
    try {
        std::size_t used = 0;
        if (x == std::string::npos) throw std::invalid_argument(text);
        width = std::stoi(text.substr(0, x), &used);
        if (used != x) throw std::invalid_argument(text);
        height = std::stoi(text.substr(x + 1), &used);
        if (used != text.size() - x - 1) throw std::invalid_argument(text);
    } catch (const std::exception&) {
        return Fail(fmt::format("--size: expected WxH such as 1920x1080, got '{}'", text));
    }
    return {};
}

Result<std::optional<double>> ParsePointSize(const std::string& text) {
    if (text == "auto") return std::optional<double>();
    try {
        std::size_t used = 0;
        const double px = std::stod(text, &used);
        if (used == text.size()) return std::optional<double>(px);
    } catch (const std::exception&) {
    }
    return Fail(fmt::format("--point-size: expected a side in pixels or auto, got '{}'", text));
}

}  // namespace

void AddRenderOptions(CLI::App& cmd, RenderOptionArgs& a) {
    auto& r = a.request;
    a.command = &cmd;
    cmd.add_option("--size", a.size, "Image size WxH")->capture_default_str();
    cmd.add_option("--repeat", r.repeat, "L_R, the number of random subsets averaged")->capture_default_str();
    cmd.add_option("--bg", a.bg, "Background: black | white | #rrggbb | r,g,b (floats in [0,1])")->capture_default_str();
    cmd.add_option("--kd", r.kd, "Diffuse coefficient k_d in [0,1]")->capture_default_str();
    cmd.add_option("--ka", r.ka, "Ambient coefficient k_a in [0,1]")->capture_default_str();
    cmd.add_option("--light", a.light,
                   "Direction toward the light, x,y,z or a preset (view: front back left right top bottom and sums "
                   "like front-left; world: top bottom +x -x +y -y +z -z), or a part of the scan, in world space "
                   "whatever --light-space says: floors ceilings walls walls-1 walls-2 roof dir:N (see `lucent "
                   "planes`). Default: front (view), top (world)");
    cmd.add_option("--light-space", a.lightSpace, "view (turns with the camera) or world (fixed to the scene)")
        ->capture_default_str();
    cmd.add_option("--eye", a.eye, "Camera position x,y,z (default: above one corner of the bounds)");
    cmd.add_option("--look-at", a.lookAt, "Point looked at x,y,z (default: centre of the bounds)");
    cmd.add_option("--up", a.up,
                   "World up: x,y,z, or auto (read from the normals: floors and ground). Default: auto when the "
                   "normals are at hand (in the file or estimated for shading), else +Z (-Y for depth-camera PCDs)");
    cmd.add_option("--fov", r.fovYDegrees, "Vertical field of view in degrees")->capture_default_str();
    cmd.add_flag("--ortho", r.orthographic, "Orthographic projection");
    cmd.add_option("--ortho-height", r.orthoHeight, "Visible height of the orthographic view, world units");
    cmd.add_option("--opacity", a.opacity,
                   "Target opacity in (0,1) of every surface seen face-on (Eq. 1), reached by drawing each point in "
                   "as many subsets as its local density needs; A,B,... gives one per input, in order")
        ->capture_default_str();
    cmd.add_option("--opacity-by", a.opacityBy,
                   "Target opacity by an integer attribute, ATTR=VALUE:A,VALUE:A,... (e.g. class=2:0.8,6:0; 0 hides "
                   "those points; unlisted values keep --opacity); density is estimated within each target's points");
    cmd.add_flag("--natural-density", a.naturalDensity,
                 "No opacity control: each point in one subset, so opacity follows the scan's own density (Eq. 1)");
    cmd.add_option("--point-size", a.pointSize,
                   "Side of a point in pixels at the look-at distance, or auto: with --opacity the smallest of 1, "
                   "1.25, 1.5, 2, 3, 4, 6, 8 at which at most 1% of the surface area stays below the target (1 "
                   "for dense clouds)")
        ->capture_default_str();
    cmd.add_flag("--no-shading", [&r](std::int64_t) { r.shading = false; }, "Draw every point with its colour (K = 1)");
    cmd.add_option("--color", a.colour,
                   "Colour points by rgb | intensity | height | class | uniform (default: rgb when the file has "
                   "colour, else intensity, else uniform grey)");
    cmd.add_option("--seed", r.seed, "Random seed (same seed, same image)")->capture_default_str();
    cmd.add_option("--threads", r.threads, "Threads (0: all)")->capture_default_str();
    AddFigureOptions(cmd, a.figures);
}

namespace {

// RenderRequest field names (as library errors and the Python keywords say them) and the
// flag each comes from where it is not "--" + the name with hyphens: the one field the
// CLI sets through a negative flag.
struct FieldFlag {
    std::string_view field, flag;
};
constexpr FieldFlag kFieldFlags[] = {{"shading", "--no-shading"}};

std::string FlagOf(std::string_view field) {
    for (const auto& f : kFieldFlags)
        if (f.field == field) return std::string(f.flag);
    std::string flag = "--" + std::string(field);
    for (char& c : flag) c = c == '_' ? '-' : c;
    return flag;
}

}  // namespace

std::string FlagError(std::string_view message) {
    const std::size_t colon = message.find(": ");
    if (colon == std::string_view::npos) return std::string(message);
    const std::string_view field = message.substr(0, colon);
    const bool isField = !field.empty() && field.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") == std::string_view::npos;
    if (!isField) return std::string(message);
    return FlagOf(field) + std::string(message.substr(colon));
}

bool GivenOnCommandLine(const RenderOptionArgs& a, std::string_view field) {
    if (!a.command) return false;
    const std::string flag = FlagOf(field);
    if (field == "opacity") return a.command->count("--opacity") > 0 || a.command->count("--natural-density") > 0;
    return a.command->count(flag) > 0;
}

Result<pipelines::Scene> LoadSceneFor(const std::vector<std::filesystem::path>& inputs, const RenderOptionArgs& a,
                                      pipelines::RenderRequest& request, bool quiet) {
    // The count of --opacity values is known before any file is read.
    if (auto counted = pipelines::ValidateInputCount(request, inputs.size()); !counted) return Fail(FlagError(counted.error()));
    io::ReadOptions readOptions;
    readOptions.warn = [](std::string_view w) { Warn(w); };
    readOptions.progress = TerminalProgress(quiet);
    auto scene = pipelines::LoadScene(inputs, readOptions, request.colour);
    if (!scene) return Fail(scene.error());
    if (scene->spbr) {
        const auto given = [&](std::string_view field) { return GivenOnCommandLine(a, field); };
        for (const auto& note : pipelines::ApplySpbrSettings(*scene->spbr, request, given))
            Warn(scene->spbrPath.string() + ": " + note);
    }
    if (auto valid = pipelines::Validate(request); !valid) return Fail(FlagError(valid.error()));
    return scene;
}

Result<pipelines::RenderRequest> ToRenderRequest(const RenderOptionArgs& a) {
    pipelines::RenderRequest r = a.request;
    LUCENT_TRY(ParseSize(a.size, r.width, r.height));
    auto bg = shading::ParseColour(a.bg);
    if (!bg) return Fail(FlagError(bg.error()));
    r.background = *bg;
    if (a.up == "auto") {
        r.upRule = pipelines::UpRule::Auto;
    } else if (!a.up.empty()) {
        auto up = ParseVec3(a.up, "--up");
        LUCENT_TRY(up);
        r.up = *up;
    }
    auto space = shading::ParseLightSpace(a.lightSpace);
    if (!space) return Fail(FlagError(space.error()));
    // No --light: the space's natural default, front (view) or top (world).
    const std::string lightText = !a.light.empty() ? a.light : *space == shading::LightSpace::View ? "front" : "top";
    auto light = shading::ParseLight(lightText, *space, r.up.value_or(Eigen::Vector3d::UnitZ()));
    if (!light) return Fail(FlagError(light.error()));
    r.light = *light;
    if (!a.eye.empty()) {
        auto v = ParseVec3(a.eye, "--eye");
        LUCENT_TRY(v);
        r.eye = *v;
    }
    if (!a.lookAt.empty()) {
        auto v = ParseVec3(a.lookAt, "--look-at");
        LUCENT_TRY(v);
        r.lookAt = *v;
    }
    auto pointSize = ParsePointSize(a.pointSize);
    LUCENT_TRY(pointSize);
    r.pointSizePx = *pointSize;
    auto opacities = ParseOpacities(a.opacity);
    LUCENT_TRY(opacities);
    if (opacities->size() > 1 && a.naturalDensity)
        return Fail("--natural-density: not with one --opacity per input (give one value, or none)");
    if (a.naturalDensity) r.opacity.reset();
    else if (opacities->size() == 1) r.opacity = opacities->front();
    else r.inputOpacity = std::move(*opacities);
    if (!a.opacityBy.empty()) {
        auto by = pipelines::ParseOpacityBy(a.opacityBy);
        if (!by) return Fail(FlagError(by.error()));
        r.opacityBy = std::move(*by);
    }
    if (!a.colour.empty()) {
        auto mode = ParseColourMode(a.colour);
        if (!mode) return Fail(FlagError(mode.error()));
        r.colour = *mode;
    }
    if (auto figures = ApplyFigureOptions(a.figures, r); !figures) return Fail(FlagError(figures.error()));
    if (auto valid = pipelines::Validate(r); !valid) return Fail(FlagError(valid.error()));
    return r;
}

}  // namespace lucent::cli
