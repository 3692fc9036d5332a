// The Clip panel (a box, a section plane, a slab, "slab = this storey") and the edge
// widgets of the Points panel, with the test actions that set them.
#include <algorithm>
#include <cmath>

#include <imgui.h>

#include <fmt/core.h>

#include "lucent/pipelines/StoreySlab.h"
#include "lucent/viewer/ViewerApp.h"

namespace lucent::viewer {
namespace {

// The first item of a list, taken out of it into `first` (the panel edits it).
template <class T>
bool TakeFirst(std::vector<T>& list, T& first) {
    if (list.empty()) return false;
    first = list.front();
    list.erase(list.begin());
    return true;
}

// A normal edited as three floats, with buttons for the axes and the view direction.
bool NormalWidgets(const char* id, Eigen::Vector3f& n, const camera::Camera& camera) {
    ImGui::PushID(id);
    bool changed = false;
    const char* axes[] = {"x", "y", "z"};
    for (int d = 0; d < 3; ++d) {
        if (d) ImGui::SameLine();
        if (ImGui::SmallButton(axes[d])) n = Eigen::Vector3f::Unit(d), changed = true;
    }
    ImGui::SameLine();
    if (ImGui::SmallButton("facing me")) {  // keeps the far side: the cut faces the camera
        n = (camera.eye - camera.lookAt).normalized().cast<float>();
        changed = true;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("the plane faces the camera: the part nearer the eye is cut away");
    ImGui::SameLine();
    if (ImGui::SmallButton("flip")) n = -n, changed = true;
    ImGui::SetNextItemWidth(200);
    if (ImGui::InputFloat3("normal", n.data(), "%.3f")) changed = n.norm() > 0;
    ImGui::PopID();
    return changed;
}

}  // namespace

void App::ClipEdit::Describe(const PointCloud& whole, const Eigen::Vector3d& up) {
    bounds = ComputeBounds(whole);
    if (bounds.Empty()) bounds.Extend(Eigen::Vector3f::Zero());
    boxMin = bounds.min, boxMax = bounds.max;
    slabNormal = up.cast<float>();
    sectionNormal = Eigen::Vector3f::UnitX();
    const auto [lo, hi] = OffsetRange(sectionNormal);
    sectionOffset = 0.5f * (lo + hi);
    const auto [slabLo, slabHi] = OffsetRange(slabNormal);
    slabOffset = slabLo, slabThickness = slabHi - slabLo;
}

std::pair<float, float> App::ClipEdit::OffsetRange(const Eigen::Vector3f& n) const {
    float lo = std::numeric_limits<float>::max(), hi = -lo;
    for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3f p((corner & 1 ? bounds.max : bounds.min).x(), (corner & 2 ? bounds.max : bounds.min).y(),
                                (corner & 4 ? bounds.max : bounds.min).z());
        lo = std::min(lo, n.dot(p)), hi = std::max(hi, n.dot(p));
    }
    return {lo, hi};
}

void App::ClipEdit::Read(const pipelines::ClipRegion& clip, const Eigen::Vector3d& origin) {
    extra = clip;
    pipelines::ClipBox box;
    if ((boxOn = TakeFirst(extra.boxes, box)))
        boxMin = (box.min - origin).cast<float>(), boxMax = (box.max - origin).cast<float>();
    pipelines::ClipSection section;
    if ((sectionOn = TakeFirst(extra.sections, section)))
        sectionNormal = section.normal.cast<float>(), sectionOffset = float(section.offset - section.normal.dot(origin));
    pipelines::ClipSlab slab;
    if ((slabOn = TakeFirst(extra.slabs, slab)))
        slabNormal = slab.normal.cast<float>(), slabOffset = float(slab.offset - slab.normal.dot(origin)),
        slabThickness = float(slab.thickness);
    invert = clip.invert;
    extra.invert = false;
}

pipelines::ClipRegion App::ClipEdit::Region(const Eigen::Vector3d& origin) const {
    pipelines::ClipRegion r;
    if (boxOn) r.boxes.push_back({origin + boxMin.cast<double>(), origin + boxMax.cast<double>()});
    r.boxes.insert(r.boxes.end(), extra.boxes.begin(), extra.boxes.end());
    if (slabOn) {
        const Eigen::Vector3d n = slabNormal.cast<double>();
        r.slabs.push_back({n, double(slabOffset) + n.dot(origin), double(std::max(slabThickness, 0.f))});
    }
    r.slabs.insert(r.slabs.end(), extra.slabs.begin(), extra.slabs.end());
    if (sectionOn) {
        const Eigen::Vector3d n = sectionNormal.cast<double>();
        r.sections.push_back({n, double(sectionOffset) + n.dot(origin)});
    }
    r.sections.insert(r.sections.end(), extra.sections.begin(), extra.sections.end());
    r.invert = invert && r.Active();
    return r;
}

Result<void> App::ClipWholeCloud() {
    if (!request_.clip.Active()) {
        clipped_.reset();
        return {};
    }
    const pipelines::JobControl job{warn_, options_.progress, nullptr, log_};
    auto clipped = pipelines::ClipPreparedCloud(cloud_, request_.clip, request_.threads, job);
    if (!clipped) return Fail(clipped.error());
    clipped_ = std::move(*clipped);
    return {};
}

void App::ApplyClipEdit() {
    clip_.pending = false;
    const pipelines::ClipRegion previous = request_.clip;
    request_.clip = clip_.Region(cloud_.cloud.origin);
    if (request_.clip == previous) return;
    if (auto ok = ClipWholeCloud(); !ok) {  // keeps nothing, say: the last clip stays
        Note(ok.error());
        request_.clip = previous;
        clip_.Read(previous, cloud_.cloud.origin);
        return;
    }
    Note(fmt::format("clip: kept {} of {} points", Shown().cloud.Size(), cloud_.cloud.Size()));
    points_.pending = true, points_.keepS = true;
}

void App::StoreySlab() {
    if (!cloud_.orientations) return Note("slab = this storey: the scan has no orientations (no normals)");
    const auto slab = pipelines::StoreySlab(*cloud_.orientations, camera_.lookAt);
    if (!slab) return Note("slab = this storey: fewer than two horizontal planes were found");
    const Eigen::Vector3d& origin = cloud_.cloud.origin;
    clip_.slabOn = true;
    clip_.slabNormal = slab->normal.cast<float>();
    clip_.slabOffset = float(slab->offset - slab->normal.dot(origin));
    clip_.slabThickness = float(slab->thickness);
    clip_.pending = true;
}

void App::ClipPanel() {
    if (!ImGui::CollapsingHeader("Clip (rebuilds the buffer)")) return;
    ClipEdit& c = clip_;
    const auto edited = [&] {
        if (ImGui::IsItemDeactivatedAfterEdit()) c.pending = true;
    };
    if (ImGui::Checkbox("box", &c.boxOn)) c.pending = true;
    const char* axes[] = {"x##box", "y##box", "z##box"};
    for (int d = 0; d < 3 && c.boxOn; ++d) {
        ImGui::SetNextItemWidth(220);
        ImGui::DragFloatRange2(axes[d], &c.boxMin[d], &c.boxMax[d], 0.002f * (c.bounds.max[d] - c.bounds.min[d]),
                               c.bounds.min[d], c.bounds.max[d], "%.3f");
        edited();
    }
    if (ImGui::Checkbox("section plane", &c.sectionOn)) c.pending = true;
    if (c.sectionOn) {
        if (NormalWidgets("section", c.sectionNormal, camera_)) c.pending = true;
        const auto [lo, hi] = c.OffsetRange(c.sectionNormal);
        ImGui::SetNextItemWidth(220);
        ImGui::SliderFloat("offset##section", &c.sectionOffset, lo, hi, "%.3f");
        edited();
        ImGui::TextDisabled("keeps n.p <= offset");
    }
    if (ImGui::Checkbox("slab", &c.slabOn)) c.pending = true;
    ImGui::SameLine();
    if (ImGui::Button("slab = this storey")) StoreySlab();
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("from the floor below the look-at point to just under the ceiling above it (lucent planes)");
    if (c.slabOn) {
        if (NormalWidgets("slab", c.slabNormal, camera_)) c.pending = true;
        const auto [lo, hi] = c.OffsetRange(c.slabNormal);
        ImGui::SetNextItemWidth(220);
        ImGui::SliderFloat("bottom##slab", &c.slabOffset, lo, hi, "%.3f");
        edited();
        ImGui::SetNextItemWidth(220);
        ImGui::SliderFloat("thickness##slab", &c.slabThickness, 0.f, hi - lo, "%.3f");
        edited();
    }
    if (ImGui::Checkbox("invert", &c.invert)) c.pending = true;
    if (!c.extra.Active()) return;
    ImGui::TextDisabled("and %zu more boxes, %zu slabs, %zu sections from the command line", c.extra.boxes.size(),
                        c.extra.slabs.size(), c.extra.sections.size());
}

void App::EdgesWidgets() {
    spbr::EdgeHighlight& e = request_.edges;
    if (ImGui::Checkbox("edges", &e.enabled)) points_.pending = true, points_.keepS = true;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("raise the opacity of sharp features (as --edges)");
    if (!e.enabled) return;
    float strength = float(e.strength), threshold = float(e.threshold);
    ImGui::SetNextItemWidth(160);
    if (ImGui::SliderFloat("edge strength", &strength, 0.f, 16.f, "%.1f")) e.strength = strength;
    if (ImGui::IsItemDeactivatedAfterEdit()) points_.pending = true, points_.keepS = true;
    ImGui::SetNextItemWidth(160);
    if (ImGui::SliderFloat("edge threshold", &threshold, 0.005f, 0.15f, "%.3f")) e.threshold = threshold;
    if (ImGui::IsItemDeactivatedAfterEdit()) points_.pending = true, points_.keepS = true;
    ImGui::TextDisabled("%zu edge points", prepared_.report.edgePoints);
}

Result<void> App::ClipAction(std::string_view action) {
    const std::size_t colon = action.find(':');
    const std::string_view name = action.substr(0, colon), value = colon == action.npos ? "" : action.substr(colon + 1);
    pipelines::ClipRegion region = request_.clip;
    if (name == "clip-box") {
        auto box = pipelines::ParseClipBox(value);
        LUCENT_TRY(box);
        region.boxes.insert(region.boxes.begin(), *box);
    } else if (name == "section") {
        auto section = pipelines::ParseSection(value);
        LUCENT_TRY(section);
        region.sections.insert(region.sections.begin(), *section);
    } else if (name == "clip-slab") {
        auto slab = pipelines::ParseClipSlab(value);
        LUCENT_TRY(slab);
        region.slabs.insert(region.slabs.begin(), *slab);
    } else if (name == "clip-invert") {
        region.invert = !region.invert;
    } else if (name == "edges") {
        request_.edges.enabled = true;
        points_.pending = true, points_.keepS = true;
        return {};
    } else {
        return Fail("unknown auto action '" + std::string(action) + "'");
    }
    clip_.Read(region, cloud_.cloud.origin);
    ApplyClipEdit();
    return {};
}

}  // namespace lucent::viewer
