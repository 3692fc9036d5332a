#include "FigureOptions.h"

#include "lucent/shading/Shading.h"

namespace lucent::cli {

void AddFigureOptions(CLI::App& cmd, FigureOptionArgs& a) {
    const auto once = [](CLI::Option* option) { option->allow_extra_args(false); };  // one token per use, repeatable
    once(cmd.add_option("--clip-box", a.clipBoxes,
                        "Keep the points inside xmin,ymin,zmin,xmax,ymax,zmax (world coordinates, as `lucent info` "
                        "prints them); several: their union"));
    once(cmd.add_option("--clip-slab", a.clipSlabs,
                        "Keep OFFSET <= n.p <= OFFSET+THICKNESS, given as AXIS:OFFSET:THICKNESS (AXIS x, y or z, e.g. "
                        "z:0:3 for a storey) or nx,ny,nz:OFFSET:THICKNESS; several: all of them"));
    once(cmd.add_option("--section", a.sections,
                        "Section plane nx,ny,nz:OFFSET (or AXIS:OFFSET): keep n.p <= OFFSET; several: all of them"));
    cmd.add_flag("--clip-invert", a.clipInvert, "Keep what the clip boxes, slabs and sections remove instead");
    cmd.add_flag("--edges", a.edges,
                 "Highlight sharp features: points of high surface variation (the normal pass's l0/(l0+l1+l2), "
                 "`lucent normals --curvature`) are drawn in more subsets, so edges show through the transparency");
    cmd.add_option("--edge-strength", a.edgeStrength,
                   "With --edges: an edge point's multiplicity is raised by a factor up to 1+S (opacity "
                   "1-(1-A)^(1+S) on a face of opacity A)")
        ->capture_default_str();
    cmd.add_option("--edge-threshold", a.edgeThreshold,
                   "With --edges: surface variation at which edges begin (full strength at twice it)")
        ->capture_default_str();
    cmd.add_option("--edge-color", a.edgeColour, "With --edges: colour the edges (black | white | #rrggbb | r,g,b)");
}

Result<void> ApplyFigureOptions(const FigureOptionArgs& a, pipelines::RenderRequest& r) {
    for (const std::string& text : a.clipBoxes) {
        auto box = pipelines::ParseClipBox(text);
        LUCENT_TRY(box);
        r.clip.boxes.push_back(*box);
    }
    for (const std::string& text : a.clipSlabs) {
        auto slab = pipelines::ParseClipSlab(text);
        LUCENT_TRY(slab);
        r.clip.slabs.push_back(*slab);
    }
    for (const std::string& text : a.sections) {
        auto section = pipelines::ParseSection(text);
        LUCENT_TRY(section);
        r.clip.sections.push_back(*section);
    }
    r.clip.invert = a.clipInvert;
    r.edges.enabled = a.edges;
    r.edges.strength = a.edgeStrength;
    r.edges.threshold = a.edgeThreshold;
    if (!a.edgeColour.empty()) {
        auto colour = shading::ParseColour(a.edgeColour);
        if (!colour) return Fail("edge_color: " + colour.error().substr(colour.error().find(": ") + 2));
        r.edges.colour = *colour;
    }
    if (!a.edges && (!a.edgeColour.empty() || a.edgeStrength != spbr::EdgeHighlight{}.strength ||
                     a.edgeThreshold != spbr::EdgeHighlight{}.threshold))
        return Fail("edges: --edge-strength, --edge-threshold and --edge-color need --edges");
    return {};
}

}  // namespace lucent::cli
