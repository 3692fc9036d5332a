#include "lucent/pipelines/RenderOptions.h"

#include <charconv>
#include <stdexcept>

#include <fmt/core.h>

#include "lucent/shading/Shading.h"

namespace lucent::pipelines {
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
            return Fail(fmt::format("opacity: expected A or A,B,... (one per input), numbers in (0, 1), got '{}'", text));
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
        return Fail(fmt::format("size: expected WxH such as 1920x1080, got '{}'", text));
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
    return Fail(fmt::format("point_size: expected a side in pixels or auto, got '{}'", text));
}

}  // namespace

Result<Eigen::Vector3d> ParseVec3(std::string_view text, std::string_view field) {
    Eigen::Vector3d v;
    std::string_view rest = text;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = rest.find(',');
        std::string_view item = rest.substr(0, comma);
        while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
        while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
        double value = 0;
        auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
        if (ec != std::errc() || end != item.data() + item.size() || item.empty() || (i < 2 && comma == std::string_view::npos) ||
            (i == 2 && comma != std::string_view::npos))
            return Fail(fmt::format("{}: expected three comma-separated numbers x,y,z, got '{}'", field, text));
        v[i] = value;
        rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
    return v;
}

// "1:N" (or N alone), N > 0.
Result<double> ParseScale(const std::string& text) {
    const std::string number = text.rfind("1:", 0) == 0 ? text.substr(2) : text;
    try {
        std::size_t used = 0;
        const double n = std::stod(number, &used);
        if (used == number.size() && n > 0) return n;
    } catch (const std::exception&) {
    }
    return Fail(fmt::format("scale: expected 1:N such as 1:100, got '{}'", text));
}

namespace {

// The clip tokens into request.clip, the edge colour into request.edges; the edge
// numbers and colour only with edges on.
Result<void> ParseClipAndEdges(const RenderOptionText& a, RenderRequest& r) {
    for (const std::string& text : a.clipBoxes) {
        auto box = ParseClipBox(text);
        LUCENT_TRY(box);
        r.clip.boxes.push_back(*box);
    }
    for (const std::string& text : a.clipSlabs) {
        auto slab = ParseClipSlab(text);
        LUCENT_TRY(slab);
        r.clip.slabs.push_back(*slab);
    }
    for (const std::string& text : a.sections) {
        auto section = ParseSection(text);
        LUCENT_TRY(section);
        r.clip.sections.push_back(*section);
    }
    if (!a.edgeColour.empty()) {
        auto colour = shading::ParseColour(a.edgeColour);
        if (!colour) return Fail("edge_color: " + colour.error().substr(colour.error().find(": ") + 2));
        r.edges.colour = *colour;
    }
    const spbr::EdgeHighlight defaults;
    if (!r.edges.enabled && (r.edges.colour || r.edges.strength != defaults.strength || r.edges.threshold != defaults.threshold))
        return Fail("edges: is off: the edge strength, threshold and colour need it");
    return {};
}

}  // namespace

Result<RenderRequest> ParseRenderOptions(const RenderOptionText& a) {
    RenderRequest r = a.request;
    LUCENT_TRY(ParseSize(a.size, r.width, r.height));
    if (!r.tileSize && (r.width > 32768 || r.height > 32768 || std::int64_t(r.width) * r.height > kMaxUntiledPixels))
        r.tileSize = kDefaultTileSize;
    r.bgImage = a.bgImage;
    auto fit = ParseBackgroundFit(a.bgFit);
    LUCENT_TRY(fit);
    r.bgFit = *fit;
    auto bg = shading::ParseColour(a.bg);
    LUCENT_TRY(bg);
    r.background = *bg;
    if (a.up == "auto") {
        r.upRule = UpRule::Auto;
    } else if (!a.up.empty()) {
        auto up = ParseVec3(a.up, "up");
        LUCENT_TRY(up);
        r.up = *up;
    }
    auto space = shading::ParseLightSpace(a.lightSpace);
    LUCENT_TRY(space);
    // No light given: the space's natural default, front (view) or top (world).
    const std::string lightText = !a.light.empty() ? a.light : *space == shading::LightSpace::View ? "front" : "top";
    auto light = shading::ParseLight(lightText, *space, r.up.value_or(Eigen::Vector3d::UnitZ()));
    LUCENT_TRY(light);
    r.light = *light;
    if (!a.eye.empty()) {
        auto v = ParseVec3(a.eye, "eye");
        LUCENT_TRY(v);
        r.eye = *v;
    }
    if (!a.lookAt.empty()) {
        auto v = ParseVec3(a.lookAt, "look_at");
        LUCENT_TRY(v);
        r.lookAt = *v;
    }
    auto pointSize = ParsePointSize(a.pointSize);
    LUCENT_TRY(pointSize);
    r.pointSizePx = *pointSize;
    if (r.crossSection && r.pointSizePx) return Fail("cross_section: not with point_size (s already sets the size)");
    if (!a.scale.empty()) {
        auto scale = ParseScale(a.scale);
        LUCENT_TRY(scale);
        r.scale = *scale;
    }
    if (!a.viewFrom.empty()) {
        auto view = figures::ParseNamedView(a.viewFrom);
        LUCENT_TRY(view);
        r.viewFrom = *view;
    }
    auto opacities = ParseOpacities(a.opacity);
    LUCENT_TRY(opacities);
    if (opacities->size() > 1 && a.naturalDensity)
        return Fail("natural_density: not with one opacity per input (give one value, or none)");
    if (a.naturalDensity) r.opacity.reset();
    else if (opacities->size() == 1) r.opacity = opacities->front();
    else r.inputOpacity = std::move(*opacities);
    if (!a.opacityBy.empty()) {
        auto by = ParseOpacityBy(a.opacityBy);
        LUCENT_TRY(by);
        r.opacityBy = std::move(*by);
    }
    if (!a.colour.empty()) {
        auto mode = ParseColourMode(a.colour);
        LUCENT_TRY(mode);
        r.colour = *mode;
    }
    LUCENT_TRY(ParseClipAndEdges(a, r));
    LUCENT_TRY(Validate(r));
    return r;
}

}  // namespace lucent::pipelines
