// The ImGui panel: light, shading, points (rebuilds), camera and files (the Clip panel: ClipPanel.cpp).
#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <fmt/core.h>

#include "lucent/viewer/HighlightList.h"
#include "lucent/viewer/ViewerApp.h"

namespace lucent::viewer {
namespace {

constexpr const char* kViewPresets[] = {"front", "back", "left", "right", "top", "bottom",
                                        "front-left", "front-right", "front-top", "top-left", "top-right"};
constexpr const char* kWorldPresets[] = {"top", "bottom", "+x", "-x", "+y", "-y", "+z", "-z"};

}  // namespace

// One click lights a part of the scan by what it is (HighlightList.h); planes are listed
// under their direction's row, which opens them.
void App::HighlightPanel() {
    if (!cloud_.orientations || !ImGui::CollapsingHeader("Highlight", ImGuiTreeNodeFlags_DefaultOpen)) return;
    const auto rows = HighlightRows(*cloud_.orientations);
    bool open = true;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const HighlightRow& row = rows[i];
        const bool direction = row.light.rfind("dir:", 0) == 0 && !row.plane;
        if (direction) {
            ImGui::SetNextItemOpen(false, ImGuiCond_Once);
            open = ImGui::TreeNodeEx(row.label.c_str(), ImGuiTreeNodeFlags_SpanAvailWidth, "%s  %.0f%%", row.label.c_str(),
                                     100 * row.fraction);
            if (ImGui::IsItemClicked(ImGuiMouseButton_Right)) Highlight(row);
            // The direction's planes follow; close its node after them.
            std::size_t end = i + 1;
            while (end < rows.size() && rows[end].plane) ++end;
            if (open) {
                for (std::size_t k = i + 1; k < end; ++k) {
                    ImGui::PushID(int(k));
                    if (ImGui::Selectable(fmt::format("{}  {:.1f}%", rows[k].label, 100 * rows[k].fraction).c_str()))
                        Highlight(rows[k]);
                    ImGui::PopID();
                }
                ImGui::TreePop();
            }
            i = end - 1;
            continue;
        }
        ImGui::PushID(int(i));
        if (ImGui::Selectable(fmt::format("{}  {:.0f}% of the surface", row.label, 100 * row.fraction).c_str())) Highlight(row);
        ImGui::PopID();
    }
    ImGui::TextDisabled("right-click a direction to light it whole");
}

void App::Highlight(const HighlightRow& row) {
    auto d = HighlightDirection(row, *cloud_.orientations, camera_);
    if (!d) return Note(d.error());
    request_.light.space = shading::LightSpace::World;
    request_.light.sceneName.clear();
    lightDir_ = *d;
    Note(fmt::format("light {}: {:.4f},{:.4f},{:.4f} (world)", row.label, d->x() + 0.0, d->y() + 0.0, d->z() + 0.0));
}

void App::Panel() {
    // A strip at the left, the image beside it (see kPanelWidth); it scrolls if the window is short.
    ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(float(kPanelWidth), ImGui::GetIO().DisplaySize.y), ImGuiCond_Always);
    ImGui::Begin("Lucent", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::Text("%s back end (%s)", backend_->Name(), window_.glRenderer.c_str());
    ImGui::Text("%zu points, %d / %d subsets", prepared_.report.points, backend_->SubsetsDone(), request_.repeat);
    ImGui::ProgressBar(float(backend_->SubsetsDone()) / float(std::max(request_.repeat, 1)));
    ImGui::Text("%.1f ms per subset, %.0f fps", image_.msPerSubset, double(ImGui::GetIO().Framerate));

    if (ImGui::CollapsingHeader("Light", ImGuiTreeNodeFlags_DefaultOpen)) {
        LightWidget();
        int space = request_.light.space == shading::LightSpace::View ? 0 : 1;
        ImGui::SameLine();
        ImGui::BeginGroup();
        if (ImGui::RadioButton("view space", &space, 0) || ImGui::RadioButton("world space", &space, 1)) {
            const Eigen::Vector3d v = LightInView();  // keep the lighting, change what it follows
            request_.light.space = space == 0 ? shading::LightSpace::View : shading::LightSpace::World;
            SetLightFromView(v);
        }
        const bool view = request_.light.space == shading::LightSpace::View;
        if (ImGui::BeginCombo("preset", "choose")) {
            const auto* presets = view ? kViewPresets : kWorldPresets;
            const std::size_t n = view ? std::size(kViewPresets) : std::size(kWorldPresets);
            for (std::size_t i = 0; i < n; ++i)
                if (ImGui::Selectable(presets[i]))
                    if (auto l = shading::ParseLight(presets[i], request_.light.space, camera_.up)) lightDir_ = l->direction;
            ImGui::EndCombo();
        }
        ImGui::EndGroup();
        ImGui::Checkbox("sweep", &sweep_.live);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(120);
        ImGui::SliderFloat("deg/s", &sweep_.degreesPerSecond, -180, 180, "%.0f");
        ImGui::SetNextItemWidth(120);
        ImGui::SliderInt("frames", &sweep_.frames, 8, 360);
        ImGui::SameLine();
        if (ImGui::Button("export sweep")) ExportSweep();
        if (!pick_.result.layers.empty())
            ImGui::TextWrapped("Ctrl+click: pick; again or Ctrl+wheel: layer %d of %zu", pick_.layer + 1,
                               pick_.result.layers.size());
        else ImGui::TextDisabled("Ctrl+click a surface to light it");
    }
    HighlightPanel();
    ClipPanel();
    if (ImGui::CollapsingHeader("Shading", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::SliderFloat("k_d", &request_.kd, 0, 1);
        ImGui::SliderFloat("k_a", &request_.ka, 0, 1);
        ImGui::Checkbox("shading", &request_.shading);
        ImGui::ColorEdit3("background", request_.background.data());
        ImGui::SameLine();
        if (ImGui::SmallButton("B")) request_.background = {0, 0, 0};
        ImGui::SameLine();
        if (ImGui::SmallButton("W")) request_.background = {1, 1, 1};
    }
    if (ImGui::CollapsingHeader("Points (rebuilds the buffer)", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::SliderInt("L_R", &points_.repeat, 1, 1000);
        if (ImGui::IsItemDeactivatedAfterEdit()) points_.pending = true, points_.keepS = true;
        ImGui::Checkbox("##opacityOn", &points_.opacityOn);
        if (ImGui::IsItemDeactivatedAfterEdit()) points_.pending = true, points_.keepS = true;
        ImGui::SameLine();
        ImGui::SliderFloat("opacity", &points_.opacity, 0.01f, 0.99f);
        if (ImGui::IsItemDeactivatedAfterEdit()) points_.pending = true, points_.keepS = true;
        if (points_.opacityOn && points_.inputOpacity.size() > 1) {
            ImGui::TextDisabled("per input (each from its own density)");
            for (std::size_t k = 0; k < points_.inputOpacity.size(); ++k) {
                if (!points_.perInput) points_.inputOpacity[k] = points_.opacity;  // they follow it until moved
                ImGui::PushID(int(k));
                ImGui::SetNextItemWidth(120);
                ImGui::SliderFloat("##input", &points_.inputOpacity[k], 0.01f, 0.99f);
                if (ImGui::IsItemDeactivatedAfterEdit()) points_.perInput = points_.pending = true, points_.keepS = true;
                ImGui::SameLine();
                ImGui::Text("input %zu: %zu points", k + 1, points_.inputPoints[k]);
                ImGui::PopID();
            }
        }
        if (!points_.classes.empty()) {
            // A moved slider lists its value (its own target); the box unlists it again.
            ImGui::TextDisabled("by %s (0 hides; unticked follow the opacity above)", points_.classAttribute.c_str());
            for (std::size_t i = 0; i < points_.classes.size(); ++i) {
                auto& row = points_.classes[i];
                if (!row.own) row.opacity = points_.opacity;
                ImGui::PushID(int(i));
                ImGui::Checkbox("##own", &row.own);
                if (ImGui::IsItemDeactivatedAfterEdit()) points_.pending = true, points_.keepS = true;
                ImGui::SameLine();
                ImGui::SetNextItemWidth(100);
                ImGui::SliderFloat("##class", &row.opacity, 0.f, 0.99f, row.opacity == 0.f ? "hidden" : "%.2f");
                if (ImGui::IsItemDeactivatedAfterEdit()) row.own = points_.pending = true, points_.keepS = true;
                ImGui::SameLine();
                ImGui::Text("%lld: %zu points", static_cast<long long>(row.value), row.points);
                ImGui::PopID();
            }
        }
        if (ImGui::Checkbox("##pointSizeAuto", &points_.pointSizeAuto)) points_.pending = true, points_.keepS = false;
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("auto: the smallest side that closes the surfaces (as --point-size auto)");
        ImGui::SameLine();
        ImGui::SliderFloat("point size", &points_.pointSizePx, 0.25f, 16.f, points_.pointSizeAuto ? "auto: %.2f px" : "%.2f px");
        if (ImGui::IsItemDeactivatedAfterEdit()) points_.pending = true, points_.keepS = false, points_.pointSizeAuto = false;
        EdgesWidgets();
        ImGui::TextDisabled("s = %.3g (fixed while zooming)", prepared_.frame.crossSection);
    }
    if (ImGui::CollapsingHeader("Camera & output", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (ImGui::Checkbox("orthographic", &camera_.orthographic) && camera_.orthographic)
            camera_.orthoHeight = 2 * camera_.LookAtDistance() * std::tan(0.5 * camera_.fovYDegrees * std::numbers::pi / 180);
        float fov = float(camera_.fovYDegrees);
        if (!camera_.orthographic && ImGui::SliderFloat("fov", &fov, 5, 120)) camera_.fovYDegrees = fov;
        if (ImGui::Button("reset view")) camera_ = prepared_.report.camera;
        ImGui::SetNextItemWidth(80);
        ImGui::Combo("##scale", &panel_.screenshotScale, "1x\0002x\0003x\0004x\0");
        ImGui::SameLine();
        if (ImGui::Button("screenshot")) Screenshot(panel_.screenshotScale + 1);
        ImGui::SameLine();
        if (ImGui::Button("copy as command")) {
            const std::string command = Command();
            glfwSetClipboardString(window_.handle, command.c_str());  // GLFW keeps a copy
            Note(command);
        }
        ImGui::InputText("view file", panel_.viewPath, sizeof panel_.viewPath);
        if (ImGui::Button("save view"))
            if (auto ok = SaveViewFile(); !ok) Note(ok.error());
        ImGui::SameLine();
        if (ImGui::Button("load view"))
            if (auto ok = LoadViewFile(); !ok) Note(ok.error());
    }
    if (!panel_.status.empty()) ImGui::TextWrapped("%s", panel_.status.c_str());
    ImGui::End();
}

void App::LightWidget() {
    const float size = 120;
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##light", ImVec2(size, size));
    const ImVec2 c(origin.x + size / 2, origin.y + size / 2);
    const float r = size / 2 - 4;
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddCircleFilled(c, r, IM_COL32(50, 50, 60, 255), 48);
    dl->AddCircle(c, r, IM_COL32(160, 160, 170, 255), 48);
    const Eigen::Vector3d v = LightInView();
    const ImVec2 dot(c.x + float(v.x()) * r, c.y - float(v.y()) * r);
    dl->AddCircleFilled(dot, 5, v.z() >= 0 ? IM_COL32(255, 230, 120, 255) : IM_COL32(120, 110, 60, 255));
    if (ImGui::IsItemActive()) {
        const ImVec2 m = ImGui::GetIO().MousePos;
        SetLightFromView(SpherePoint((m.x - c.x) / r, -(m.y - c.y) / r));
        image_.moving = true;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("drag: light direction (view space: x right, y up, z toward you)");
}

}  // namespace lucent::viewer
