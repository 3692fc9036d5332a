#include "RenderOptions.h"

#include <fmt/core.h>

#include "CliSupport.h"
#include "lucent/shading/Shading.h"

namespace lucent::cli {
namespace {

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
                   "like front-left; world: top bottom +x -x +y -y +z -z). Default: front (view), top (world)");
    cmd.add_option("--light-space", a.lightSpace, "view (turns with the camera) or world (fixed to the scene)")
        ->capture_default_str();
    cmd.add_option("--eye", a.eye, "Camera position x,y,z (default: above one corner of the bounds)");
    cmd.add_option("--look-at", a.lookAt, "Point looked at x,y,z (default: centre of the bounds)");
    cmd.add_option("--up", a.up, "World up direction")->capture_default_str();
    cmd.add_option("--fov", r.fovYDegrees, "Vertical field of view in degrees")->capture_default_str();
    cmd.add_flag("--ortho", r.orthographic, "Orthographic projection");
    cmd.add_option("--ortho-height", r.orthoHeight, "Visible height of the orthographic view, world units");
    cmd.add_option("--opacity", a.opacity,
                   "Target opacity in (0,1) of every surface seen face-on (Eq. 1), reached by drawing each point in "
                   "as many subsets as its local density needs")
        ->capture_default_str();
    cmd.add_flag("--natural-density", a.naturalDensity,
                 "No opacity control: each point in one subset, so opacity follows the scan's own density (Eq. 1)");
    cmd.add_option("--point-size", r.pointSizePx, "Side of a point in pixels at the look-at distance")->capture_default_str();
    cmd.add_flag("--no-shading", [&r](std::int64_t) { r.shading = false; }, "Draw every point with its colour (K = 1)");
    cmd.add_option("--color", a.colour,
                   "Colour points by rgb | intensity | height | class | uniform (default: rgb when the file has "
                   "colour, else intensity, else uniform grey)");
    cmd.add_option("--seed", r.seed, "Random seed (same seed, same image)")->capture_default_str();
    cmd.add_option("--threads", r.threads, "Threads (0: all)")->capture_default_str();
}

std::vector<std::string> ApplySpbrSettings(const io::SpbrSettings& f, RenderOptionArgs& a) {
    auto given = [&](const char* option) { return a.command && a.command->count(option) > 0; };
    auto vec = [](const Eigen::Vector3d& v) { return fmt::format("{:.17g},{:.17g},{:.17g}", v.x(), v.y(), v.z()); };
    auto& r = a.request;
    std::vector<std::string> notes;
    // The file's author set opacity through its point density and repeat level (SPBR's
    // own model), so keep it unless --opacity asks otherwise.
    if (f.repeatLevel && !given("--repeat")) r.repeat = *f.repeatLevel;
    if (f.repeatLevel && !given("--opacity")) a.naturalDensity = true;
    if (f.imageResolutionPx && !given("--size")) a.size = fmt::format("{0}x{0}", *f.imageResolutionPx);
    if (f.background && !given("--bg"))
        a.bg = fmt::format("#{:02x}{:02x}{:02x}", (*f.background)[0], (*f.background)[1], (*f.background)[2]);
    if (f.shading && !*f.shading && !given("--no-shading")) r.shading = false;
    if (f.lambert && !given("--kd")) r.kd = f.lambert->kd;
    if (f.lambert && !given("--ka")) r.ka = f.lambert->ka;
    if (f.phong) notes.emplace_back("#/PhongShading: Lucent shades with Eqs. 6-7 (Lambert); using its kd and ka");
    if (f.phong && !f.lambert && !given("--kd")) r.kd = f.phong->kd;
    if (f.phong && !f.lambert && !given("--ka")) r.ka = f.phong->ka;
    if (f.cameraPosition && !given("--eye")) a.eye = vec(*f.cameraPosition);
    if (f.lookAt && !given("--look-at")) a.lookAt = vec(*f.lookAt);
    if (f.viewAngleDeg && !given("--fov")) r.fovYDegrees = *f.viewAngleDeg;
    if (f.orthographic && !given("--ortho")) r.orthographic = *f.orthographic;
    if (f.cameraZoom) notes.emplace_back("#/CameraZoom is ignored: set --eye or --fov instead");
    return notes;
}

Result<pipelines::RenderRequest> ToRenderRequest(const RenderOptionArgs& a) {
    pipelines::RenderRequest r = a.request;
    LUCENT_TRY(ParseSize(a.size, r.width, r.height));
    auto bg = shading::ParseColour(a.bg);
    LUCENT_TRY(bg);
    r.background = *bg;
    auto space = shading::ParseLightSpace(a.lightSpace);
    LUCENT_TRY(space);
    r.lightSpace = *space;
    r.light = a.light;
    auto up = ParseVec3(a.up, "--up");
    LUCENT_TRY(up);
    r.up = *up;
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
    if (!a.naturalDensity) r.opacity = a.opacity;
    if (!a.colour.empty()) {
        auto mode = ParseColourMode(a.colour);
        LUCENT_TRY(mode);
        r.colour = *mode;
    }
    LUCENT_TRY(pipelines::Validate(r));
    return r;
}

}  // namespace lucent::cli
