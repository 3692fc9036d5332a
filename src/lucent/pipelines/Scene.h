#pragma once
// A scene as the user names it: one or more files rendered together as one cloud, and
// the render settings an SPBR file's header carries (#/RepeatLevel, #/CameraPosition,
// ...), which become the defaults of the fields the user did not set. One call for
// `lucent render`, `lucent view` and library callers alike.
// Stable API: Scene, LoadScene, SceneBuilder, ApplySpbrSettings.
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"
#include "lucent/io/ReadPointCloud.h"
#include "lucent/io/SpbrReader.h"
#include "lucent/pipelines/RenderPipeline.h"

namespace lucent::pipelines {

struct Scene {
    PointCloud cloud;                       // every input appended, in order
    std::vector<std::size_t> inputEnds;     // one per input: its last point's index + 1 (for PrepareCloud)
    std::optional<io::SpbrSettings> spbr;   // the first SPBR input's header settings
    std::filesystem::path spbrPath;         // ... and its file
};

// Reads the inputs one by one (an SPBR file's #/ColorRGB colours its points); fails on
// the first unreadable file or when there are no points at all.
//
// `colour` is the render's colour mode. Unset (the default rules), each input is judged
// on its own before it is appended, as a scan's columns are written by its own scanner:
// a colour or intensity column that is the same at every point of the input is dropped
// from it (one warning through options.warn naming the file, the column and the mode
// used instead), and where the inputs then differ in what colours them (one has RGB,
// another only intensity or nothing), each input's points get their own default colour
// in rgba (intensity stretched over that input's points, else uniform grey), so the
// whole scene's default mode is rgb. A #/ColorRGB input keeps its colour. With a mode
// given, nothing is dropped or coloured here.
Result<Scene> LoadScene(std::span<const std::filesystem::path> inputs, const io::ReadOptions& options = {},
                        std::optional<ColourMode> colour = std::nullopt);

// The columns a render of `request` uses besides the positions, for ReadOptions::fields:
// colour and intensity under the default colour rules (which look at both), else the
// one the colour mode names; the --opacity-by attribute; normals and curvature where a
// file stores them. `viewer`: also the classification, whose classes the viewer lists
// for per-class opacity. A layered LAZ read then skips every other layer.
io::PointFields FieldsToRender(const RenderRequest& request, bool viewer = false);

// Colours an SPBR file's points with its #/ColorRGB, if it has one (what LoadScene does
// to such an input); returns whether it did.
bool ApplyForcedColour(io::SpbrFile& file);

// LoadScene's rules for inputs already in memory (the Python bindings' clouds): each
// input judged and appended in turn (the input consumed; pass a copy to keep it).
class SceneBuilder {
public:
    SceneBuilder(const io::ReadOptions& options, std::optional<ColourMode> colour) : options_(options), colour_(colour) {}
    // `name` is for the warnings; forcedColour: the input's colour is its #/ColorRGB.
    Result<void> Add(PointCloud input, const std::filesystem::path& name, bool forcedColour = false);
    // The scene; fails when there are no points at all (the error names `firstName`).
    Result<Scene> Finish(const std::string& firstName);

    struct InputRange {
        std::size_t first = 0, count = 0;
        ColourMode colour = ColourMode::Rgb;
    };

private:
    io::ReadOptions options_;
    std::optional<ColourMode> colour_;
    Scene scene_;
    std::vector<InputRange> ranges_;
};

// Applies SPBR header settings to `request`, except to the fields `given` says the user
// set (named as in RenderRequest's errors: "repeat", "opacity", "size", "bg", "kd", "ka",
// "shading", "eye", "look_at", "fov", "ortho", "color"). Returns notes on directives Lucent does
// not use.
std::vector<std::string> ApplySpbrSettings(const io::SpbrSettings& settings, RenderRequest& request,
                                           const std::function<bool(std::string_view field)>& given = {});

}  // namespace lucent::pipelines
