#include "RenderKeywords.h"

#include <algorithm>
#include <functional>
#include <string_view>

#include <fmt/core.h>

#include "Jobs.h"
#include "lucent/pipelines/Scene.h"

namespace py = pybind11;

namespace lucent::python {
namespace {

[[noreturn]] void TypeError(std::string_view keyword, std::string_view expected, const py::handle& value) {
    throw py::type_error(fmt::format("{}: expected {}, got {}", keyword, expected, std::string(py::repr(value))));
}

// A number as the CLI would have it typed: repr() of a float reads back to the same double.
std::string NumberText(std::string_view keyword, const py::handle& v) {
    if (py::isinstance<py::bool_>(v) || !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) ||
                                          py::hasattr(v, "__float__")))
        TypeError(keyword, "a number", v);
    if (py::isinstance<py::int_>(v)) return py::str(v);
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(v)));
}

// str: the CLI's text; a number; or a sequence of numbers, written "a,b,c".
std::string OptionText(std::string_view keyword, const py::handle& v) {
    if (py::isinstance<py::str>(v)) return v.cast<std::string>();
    if (py::isinstance<py::sequence>(v) || py::hasattr(v, "tolist")) {
        const py::object items = py::hasattr(v, "tolist") ? v.attr("tolist")() : py::reinterpret_borrow<py::object>(v);
        if (!py::isinstance<py::sequence>(items)) return NumberText(keyword, items);
        std::string text;
        for (const py::handle item : items) text += (text.empty() ? "" : ",") + NumberText(keyword, item);
        return text;
    }
    return NumberText(keyword, v);
}

// One token or several (a clip box, slab or section each): a str, numbers ("a,b,c"), or a
// list of those.
std::vector<std::string> TokenList(std::string_view keyword, const py::handle& v) {
    if (py::isinstance<py::sequence>(v) && !py::isinstance<py::str>(v)) {
        const auto items = py::reinterpret_borrow<py::sequence>(v);
        const auto isToken = [](const py::handle& item) {
            return py::isinstance<py::str>(item) || py::isinstance<py::sequence>(item) || py::hasattr(item, "tolist");
        };
        if (items.size() > 0 && isToken(items[0])) {
            std::vector<std::string> tokens;
            for (const py::handle item : items) tokens.push_back(OptionText(keyword, item));
            return tokens;
        }
    }
    return {OptionText(keyword, v)};
}

template <class T> T Cast(std::string_view keyword, const py::handle& v, std::string_view expected) {
    if constexpr (std::is_same_v<T, bool>) {
        if (!py::isinstance<py::bool_>(v)) TypeError(keyword, expected, v);
    } else if constexpr (std::is_integral_v<T>) {
        if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v)) TypeError(keyword, expected, v);
    }
    try {
        return v.cast<T>();
    } catch (const py::cast_error&) {
        TypeError(keyword, expected, v);
    }
}

// One keyword: its name, the RenderRequest field it gives (for ApplySpbrSettings), how
// its value is stored.
struct Keyword {
    std::string_view name, field;
    std::function<void(RenderKeywords&, const py::handle&)> set;
};

std::string* TextField(pipelines::RenderOptionText& t, std::string_view name) {
    if (name == "bg") return &t.bg;
    if (name == "light") return &t.light;
    if (name == "light_space") return &t.lightSpace;
    if (name == "eye") return &t.eye;
    if (name == "look_at") return &t.lookAt;
    if (name == "up") return &t.up;
    if (name == "color") return &t.colour;
    if (name == "opacity_by") return &t.opacityBy;
    if (name == "scale") return &t.scale;
    if (name == "view_from") return &t.viewFrom;
    return nullptr;
}

const std::vector<Keyword>& Keywords() {
    static const std::vector<Keyword> table = [] {
        std::vector<Keyword> k;
        for (std::string_view name : {"bg", "light", "light_space", "eye", "look_at", "up", "color", "opacity_by", "scale", "view_from"})
            k.push_back({name, name, [name](RenderKeywords& r, const py::handle& v) {
                             *TextField(r.text, name) = OptionText(name, v);
                         }});
        k.push_back({"size", "size", [](RenderKeywords& r, const py::handle& v) {
                         r.text.size = py::isinstance<py::str>(v) ? v.cast<std::string>() : [&] {
                             const std::string wh = OptionText("size", v);
                             const std::size_t comma = wh.find(',');
                             if (comma == std::string::npos) TypeError("size", "'WxH' or (width, height)", v);
                             return wh.substr(0, comma) + "x" + wh.substr(comma + 1);
                         }();
                     }});
        k.push_back({"point_size", "point_size", [](RenderKeywords& r, const py::handle& v) {
                         r.text.pointSize = v.is_none() ? "auto" : OptionText("point_size", v);
                     }});
        k.push_back({"opacity", "opacity", [](RenderKeywords& r, const py::handle& v) {
                         if (v.is_none()) r.text.naturalDensity = true;
                         else r.text.opacity = OptionText("opacity", v);
                     }});
        k.push_back({"natural_density", "opacity", [](RenderKeywords& r, const py::handle& v) {
                         r.text.naturalDensity = Cast<bool>("natural_density", v, "True or False");
                     }});
        k.push_back({"repeat", "repeat", [](RenderKeywords& r, const py::handle& v) { r.text.request.repeat = Cast<int>("repeat", v, "an integer"); }});
        k.push_back({"kd", "kd", [](RenderKeywords& r, const py::handle& v) { r.text.request.kd = Cast<float>("kd", v, "a number"); }});
        k.push_back({"ka", "ka", [](RenderKeywords& r, const py::handle& v) { r.text.request.ka = Cast<float>("ka", v, "a number"); }});
        k.push_back({"fov", "fov", [](RenderKeywords& r, const py::handle& v) { r.text.request.fovYDegrees = Cast<double>("fov", v, "a number"); }});
        k.push_back({"ortho", "ortho", [](RenderKeywords& r, const py::handle& v) { r.text.request.orthographic = Cast<bool>("ortho", v, "True or False"); }});
        k.push_back({"ortho_height", "ortho_height", [](RenderKeywords& r, const py::handle& v) {
                         if (v.is_none()) r.text.request.orthoHeight.reset();
                         else r.text.request.orthoHeight = Cast<double>("ortho_height", v, "a number or None");
                     }});
        const auto optionalNumber = [](std::string_view name, std::optional<double> pipelines::RenderRequest::*field) {
            return Keyword{name, name, [name, field](RenderKeywords& r, const py::handle& v) {
                               if (v.is_none()) (r.text.request.*field).reset();
                               else r.text.request.*field = Cast<double>(name, v, "a number or None");
                           }};
        };
        k.push_back(optionalNumber("dpi", &pipelines::RenderRequest::dpi));
        k.push_back(optionalNumber("m_per_px", &pipelines::RenderRequest::metresPerPixel));
        k.push_back(optionalNumber("cross_section", &pipelines::RenderRequest::crossSection));
        k.push_back({"scale_bar", "scale_bar", [](RenderKeywords& r, const py::handle& v) { r.text.request.scaleBar = Cast<bool>("scale_bar", v, "True or False"); }});
        k.push_back({"shading", "shading", [](RenderKeywords& r, const py::handle& v) { r.text.request.shading = Cast<bool>("shading", v, "True or False"); }});
        k.push_back({"seed", "seed", [](RenderKeywords& r, const py::handle& v) { r.text.request.seed = Cast<std::uint64_t>("seed", v, "a non-negative integer"); }});
        k.push_back({"clip_box", "clip_box", [](RenderKeywords& r, const py::handle& v) { r.text.clipBoxes = TokenList("clip_box", v); }});
        k.push_back({"clip_slab", "clip_slab", [](RenderKeywords& r, const py::handle& v) { r.text.clipSlabs = TokenList("clip_slab", v); }});
        k.push_back({"section", "section", [](RenderKeywords& r, const py::handle& v) { r.text.sections = TokenList("section", v); }});
        k.push_back({"clip_invert", "clip_invert", [](RenderKeywords& r, const py::handle& v) { r.text.request.clip.invert = Cast<bool>("clip_invert", v, "True or False"); }});
        k.push_back({"edges", "edges", [](RenderKeywords& r, const py::handle& v) { r.text.request.edges.enabled = Cast<bool>("edges", v, "True or False"); }});
        k.push_back({"edge_strength", "edge_strength", [](RenderKeywords& r, const py::handle& v) { r.text.request.edges.strength = Cast<double>("edge_strength", v, "a number"); }});
        k.push_back({"edge_threshold", "edge_threshold", [](RenderKeywords& r, const py::handle& v) { r.text.request.edges.threshold = Cast<double>("edge_threshold", v, "a number"); }});
        k.push_back({"edge_color", "edge_color", [](RenderKeywords& r, const py::handle& v) { r.text.edgeColour = OptionText("edge_color", v); }});
        k.push_back({"bg_image", "bg_image", [](RenderKeywords& r, const py::handle& v) {
                         if (!py::isinstance<py::str>(v) && !py::hasattr(v, "__fspath__")) TypeError("bg_image", "a path", v);
                         r.text.bgImage = py::str(py::module_::import("os").attr("fspath")(v));
                     }});
        k.push_back({"bg_fit", "bg_fit", [](RenderKeywords& r, const py::handle& v) { r.text.bgFit = OptionText("bg_fit", v); }});
        k.push_back({"bg_dim", "bg_dim", [](RenderKeywords& r, const py::handle& v) { r.text.request.bgDim = Cast<double>("bg_dim", v, "a number"); }});
        k.push_back({"threads", "threads", [](RenderKeywords& r, const py::handle& v) { r.text.request.threads = Cast<int>("threads", v, "an integer"); }});
        return k;
    }();
    return table;
}

}  // namespace

std::string RenderKeywordList() {
    std::string names = "width, height";
    for (const auto& k : Keywords()) names += ", " + std::string(k.name);
    return names;
}

RenderKeywords ParseRenderKeywords(const py::dict& keywords) {
    RenderKeywords out;
    std::optional<int> width, height;
    for (const auto& [key, value] : keywords) {
        const std::string name = py::str(key);
        if (name == "width" || name == "height") {
            (name == "width" ? width : height) = Cast<int>(name, value, "an integer");
            out.given.insert("size");
            continue;
        }
        const auto& table = Keywords();
        const auto k = std::find_if(table.begin(), table.end(), [&](const Keyword& w) { return w.name == name; });
        if (k == table.end())
            throw py::type_error(fmt::format("unexpected keyword argument '{}' (render options: {})", name, RenderKeywordList()));
        k->set(out, value);
        out.given.insert(std::string(k->field));
    }
    if (width || height) {
        if (keywords.contains("size")) throw py::type_error("size: give either size or width and height");
        out.text.size = fmt::format("{}x{}", width.value_or(1024), height.value_or(1024));
    }
    return out;
}

pipelines::RenderRequest ToRequest(const RenderKeywords& k, const io::SpbrSettings* spbr) {
    auto request = pipelines::ParseRenderOptions(k.text);
    if (!request) throw py::value_error(request.error());
    if (spbr) {
        const auto given = [&](std::string_view field) { return k.given.contains(std::string(field)); };
        for (const auto& note : pipelines::ApplySpbrSettings(*spbr, *request, given)) IssueWarning(note);
        if (auto valid = pipelines::Validate(*request); !valid) throw py::value_error(valid.error());
    }
    return *request;
}

}  // namespace lucent::python
