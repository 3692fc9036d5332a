#pragma once
// The render options as text, the one parser behind `lucent render` / `lucent view`
// (whose flags fill it) and the Python bindings (whose keywords do): sizes "WxH",
// colours, lights, "x,y,z" vectors, "auto" point size, "A,B,..." opacities. Numbers
// that need no parsing (repeat, kd, fov, seed, ...) go straight into `request`.
//
// Errors name the RenderRequest field in snake_case ("size: expected WxH ..."), which
// the CLI turns into its flag (--size) and Python leaves as the keyword.
//
// Stable API: RenderOptionText, ParseRenderOptions, ParseVec3.
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "lucent/core/Result.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {

struct RenderOptionText {
    std::string size = "1024x1024", bg = "black", lightSpace = "view", light;  // light empty: front (view), top (world)
    std::string eye, lookAt, up, colour, pointSize = "auto";  // up: empty (the default rule), auto or x,y,z
    std::string opacity = "0.25", opacityBy;                  // opacity: A or A,B,... (one per input)
    std::string scale, viewFrom;                              // 1:N; top | bottom | front | back | left | right
    bool naturalDensity = false;
    // Clip tokens, each one box, slab or section as Clipping.h writes them (clip_box,
    // clip_slab, section); clip_invert and the edges' flag and numbers are request fields.
    std::vector<std::string> clipBoxes, clipSlabs, sections;
    std::string edgeColour;  // edge_color, as bg
    std::string bgImage, bgFit = "cover";  // bg_image (a path; empty: none), bg_fit (PhotoBackground.h)
    RenderRequest request;  // the numeric fields, parsed by the caller
};

// The tile side of a print whose size is beyond one image (kMaxUntiledPixels, or a side
// over 32768) when tile_size is not given: its sums take 64 MiB per tile.
inline constexpr int kDefaultTileSize = 2048;

// The request the text options describe, validated (Validate); a size beyond one image
// renders in tiles of kDefaultTileSize unless tile_size says otherwise.
Result<RenderRequest> ParseRenderOptions(const RenderOptionText& text);

// "x,y,z" (spaces around the numbers allowed) -> vector; the error names `field`.
Result<Eigen::Vector3d> ParseVec3(std::string_view text, std::string_view field);

}  // namespace lucent::pipelines
