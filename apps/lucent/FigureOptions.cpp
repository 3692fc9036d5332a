#include "FigureOptions.h"

namespace lucent::cli {

void AddClipAndEdgeOptions(CLI::App& cmd, pipelines::RenderOptionText& a) {
    auto& r = a.request;
    const auto once = [](CLI::Option* option) { option->allow_extra_args(false); };  // one token per use, repeatable
    once(cmd.add_option("--clip-box", a.clipBoxes,
                        "Keep the points inside xmin,ymin,zmin,xmax,ymax,zmax (world coordinates, as `lucent info` "
                        "prints them); several: their union"));
    once(cmd.add_option("--clip-slab", a.clipSlabs,
                        "Keep OFFSET <= n.p <= OFFSET+THICKNESS, given as AXIS:OFFSET:THICKNESS (AXIS x, y or z, e.g. "
                        "z:0:3 for a storey) or nx,ny,nz:OFFSET:THICKNESS; several: all of them"));
    once(cmd.add_option("--section", a.sections,
                        "Section plane nx,ny,nz:OFFSET (or AXIS:OFFSET): keep n.p <= OFFSET; several: all of them"));
    cmd.add_flag("--clip-invert", r.clip.invert, "Keep what the clip boxes, slabs and sections remove instead");
    cmd.add_flag("--edges", r.edges.enabled,
                 "Highlight sharp features: points of high surface variation (the normal pass's l0/(l0+l1+l2), "
                 "`lucent normals --curvature`) are drawn in more subsets, so edges show through the transparency");
    cmd.add_option("--edge-strength", r.edges.strength,
                   "With --edges: an edge point's multiplicity is raised by a factor up to 1+S (opacity "
                   "1-(1-A)^(1+S) on a face of opacity A)")
        ->capture_default_str();
    cmd.add_option("--edge-threshold", r.edges.threshold,
                   "With --edges: surface variation at which edges begin (full strength at twice it)")
        ->capture_default_str();
    cmd.add_option("--edge-color", a.edgeColour, "With --edges: colour the edges (black | white | #rrggbb | r,g,b)");
    cmd.add_option("--bg-image", a.bgImage,
                   "Background photo (PNG or JPEG): each pixel's C_bg of Eq. 6 comes from it, so the model sits in "
                   "its photographed surroundings (CPU back end)");
    cmd.add_option("--bg-fit", a.bgFit,
                   "How --bg-image fits the image: cover (the default: scaled to cover it, centred, the excess cropped), contain "
                   "(scaled to fit inside, centred, bars of --bg) or stretch (each axis scaled on its own)")
        ->capture_default_str();
    cmd.add_option("--bg-dim", r.bgDim, "Darken --bg-image by F in [0,1]: C_bg = (1 - F) x photo")->capture_default_str();
    cmd.add_option("--tile-size", r.tileSize,
                   "Print export: render in tiles of NxN pixels streamed to the PNG, which allows --size beyond 268M "
                   "pixels (the default there, N = 2048); points are sized on the preview (longer side 1024 px), so "
                   "the print is as opaque as its preview");
}

}  // namespace lucent::cli
