#include "lucent/viewer/ViewState.h"

#include <fstream>

#include <nlohmann/json.hpp>

#include "lucent/io/AtomicFile.h"

namespace lucent::viewer {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json Vec(const Eigen::Vector3f& v) { return json::array({v.x(), v.y(), v.z()}); }

template <class V>
bool ReadVec(const json& j, const char* key, V& out) {
    if (!j.contains(key)) return true;
    const json& a = j[key];
    if (!a.is_array() || a.size() != 3) return false;
    for (int d = 0; d < 3; ++d) {
        if (!a[std::size_t(d)].is_number()) return false;
        out[d] = a[std::size_t(d)].get<typename V::Scalar>();
    }
    return true;
}

template <class T>
bool ReadNumber(const json& j, const char* key, T& out) {
    if (!j.contains(key)) return true;
    if (!j[key].is_number()) return false;
    out = j[key].get<T>();
    return true;
}

}  // namespace

Result<void> SaveView(const ViewState& v, const std::filesystem::path& path) {
    const auto& r = v.request;
    json j;
    j["eye"] = Vec(v.camera.eye);
    j["lookAt"] = Vec(v.camera.lookAt);
    j["up"] = Vec(v.camera.up);
    j["fovYDegrees"] = v.camera.fovYDegrees;
    j["orthographic"] = v.camera.orthographic;
    j["orthoHeight"] = v.camera.orthoHeight;
    j["light"] = shading::FormatLight(r.light, v.camera.up);
    j["lightSpace"] = r.light.space == shading::LightSpace::View ? "view" : "world";
    j["kd"] = r.kd;
    j["ka"] = r.ka;
    j["repeat"] = r.repeat;
    if (r.opacity) j["opacity"] = *r.opacity;
    if (!r.inputOpacity.empty()) j["inputOpacity"] = r.inputOpacity;
    if (r.opacityBy) j["opacityBy"] = pipelines::FormatOpacityBy(*r.opacityBy);
    if (r.pointSizePx) j["pointSizePx"] = *r.pointSizePx;
    else j["pointSizePx"] = "auto";
    j["shading"] = r.shading;
    j["background"] = Vec(r.background);
    j["seed"] = r.seed;
    const std::string text = j.dump(2) + "\n";
    auto file = io::AtomicFile::Create(path);
    if (!file) return Fail(file.error());
    LUCENT_TRY(file->Write(text));
    return file->Commit();
}

Result<ViewState> LoadView(const std::filesystem::path& path, const ViewState& defaults) {
    std::ifstream in(path);
    if (!in) return Fail(path.string() + ": cannot open the view file");
    const json j = json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object()) return Fail(path.string() + ": not a JSON object");
    ViewState v = defaults;
    auto& r = v.request;
    bool ok = ReadVec(j, "eye", v.camera.eye) && ReadVec(j, "lookAt", v.camera.lookAt) && ReadVec(j, "up", v.camera.up) &&
              ReadNumber(j, "fovYDegrees", v.camera.fovYDegrees) && ReadNumber(j, "orthoHeight", v.camera.orthoHeight) &&
              ReadNumber(j, "kd", r.kd) && ReadNumber(j, "ka", r.ka) && ReadNumber(j, "repeat", r.repeat) &&
              ReadVec(j, "background", r.background) &&
              ReadNumber(j, "seed", r.seed);
    if (!ok) return Fail(path.string() + ": a field has the wrong type (numbers, or arrays of 3 numbers)");
    if (j.contains("orthographic") && j["orthographic"].is_boolean()) v.camera.orthographic = j["orthographic"].get<bool>();
    if (j.contains("shading") && j["shading"].is_boolean()) r.shading = j["shading"].get<bool>();
    if (j.contains("lightSpace") && j["lightSpace"].is_string()) {
        auto space = shading::ParseLightSpace(j["lightSpace"].get<std::string>());
        if (!space) return Fail(path.string() + ": " + space.error());
        r.light.space = *space;
    }
    if (j.contains("light") && j["light"].is_string()) {
        auto light = shading::ParseLight(j["light"].get<std::string>(), r.light.space, v.camera.up);
        if (!light) return Fail(path.string() + ": " + light.error());
        r.light = *light;
    }
    if (j.contains("pointSizePx") && j["pointSizePx"] == "auto") {
        r.pointSizePx.reset();
    } else if (j.contains("pointSizePx")) {
        double px = 0;
        if (!ReadNumber(j, "pointSizePx", px)) return Fail(path.string() + ": pointSizePx must be a number or \"auto\"");
        r.pointSizePx = px;
    }
    if (j.contains("opacity")) {
        double o = 0;
        if (!ReadNumber(j, "opacity", o)) return Fail(path.string() + ": opacity must be a number");
        r.opacity = o;
    }
    if (j.contains("inputOpacity")) {
        if (!j["inputOpacity"].is_array()) return Fail(path.string() + ": inputOpacity must be an array of numbers");
        r.inputOpacity.clear();
        for (const auto& a : j["inputOpacity"]) {
            if (!a.is_number()) return Fail(path.string() + ": inputOpacity must be an array of numbers");
            r.inputOpacity.push_back(a.get<double>());
        }
    }
    if (j.contains("opacityBy")) {
        if (!j["opacityBy"].is_string()) return Fail(path.string() + ": opacityBy must be a string such as class=2:0.8,6:0");
        auto by = pipelines::ParseOpacityBy(j["opacityBy"].get<std::string>());
        if (!by) return Fail(path.string() + ": " + by.error());
        r.opacityBy = std::move(*by);
    }
    r.eye = v.camera.eye, r.lookAt = v.camera.lookAt, r.up = v.camera.up;
    r.fovYDegrees = v.camera.fovYDegrees, r.orthographic = v.camera.orthographic, r.orthoHeight = v.camera.orthoHeight;
    if (auto valid = pipelines::Validate(r); !valid) return Fail(path.string() + ": " + valid.error());
    return v;
}

}  // namespace lucent::viewer
