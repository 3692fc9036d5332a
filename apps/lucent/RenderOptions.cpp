#include "RenderOptions.h"

#include <fmt/core.h>

#include "CliSupport.h"
#include "FigureOptions.h"

namespace lucent::cli {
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
    cmd.add_option("--scale", a.scale,
                   "Orthographic print scale 1:N (e.g. 1:100) at --dpi, in the CRS's unit (metres if it names none), "
                   "in place of --ortho-height");
    cmd.add_option("--dpi", r.dpi, "Print resolution for --scale (default 300), written into the PNG (pHYs)");
    cmd.add_option("--m-per-px", r.metresPerPixel, "Orthographic scale as metres per pixel, in place of --ortho-height");
    cmd.add_option("--view-from", a.viewFrom,
                   "Named view: top (plan) | bottom | front | back | left | right, elevations square to the dominant "
                   "walls (from the normals; see `lucent planes`)");
    cmd.add_flag("--scale-bar", r.scaleBar,
                 "Draw a scale bar (1-2-5 lengths in the cloud's unit) and, for a plan with a CRS, a north arrow "
                 "(needs --ortho)");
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
    cmd.add_option("--cross-section", r.crossSection,
                   "The point cross-section s itself, world units squared, in place of --point-size: keeps the "
                   "opacity of a view fixed whatever its camera (animate and the viewer's copied commands write it)");
    cmd.add_flag("--no-shading", [&r](std::int64_t) { r.shading = false; }, "Draw every point with its colour (K = 1)");
    cmd.add_option("--color", a.colour,
                   "Colour points by rgb | intensity | height | class | uniform (default: rgb when the file has "
                   "colour, else intensity, else uniform grey)");
    cmd.add_option("--seed", r.seed, "Random seed (same seed, same image)")->capture_default_str();
    cmd.add_option("--threads", r.threads, "Threads (0: all)")->capture_default_str();
    AddClipAndEdgeOptions(cmd, a);
}

namespace {

// RenderRequest field names (as library errors and the Python keywords say them) and the
// flag each comes from where it is not "--" + the name with hyphens: the one field the
// CLI sets through a negative flag.
struct FieldFlag {
    std::string_view field, flag;
};
constexpr FieldFlag kFieldFlags[] = {{"shading", "--no-shading"}, {"metres_per_pixel", "--m-per-px"}};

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
                                      pipelines::RenderRequest& request, bool quiet, bool viewer) {
    // The count of --opacity values is known before any file is read.
    if (auto counted = pipelines::ValidateInputCount(request, inputs.size()); !counted) return Fail(FlagError(counted.error()));
    io::ReadOptions readOptions;
    readOptions.warn = [](std::string_view w) { Warn(w); };
    readOptions.progress = TerminalProgress(quiet);
    readOptions.fields = pipelines::FieldsToRender(request, viewer);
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
    auto request = pipelines::ParseRenderOptions(a);
    if (!request) return Fail(FlagError(request.error()));
    return request;
}

}  // namespace lucent::cli
