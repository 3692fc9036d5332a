#pragma once
// Target opacity per input and per class (RenderRequest::inputOpacity and opacityBy):
// which points share a target, and so a density estimate.
//
// Points with the same target form one group, whatever input or class they come from:
// two scans of one site fused at one target are one surface, whose density is that of
// their union, and one target for every point is exactly the single-group render of
// before. Each group's area per point is estimated among its own points only, so a
// statue standing on a floor reaches its target and the floor its own even where they
// touch (estimated together, each would count the other's points near the junction as
// its own density there, and be drawn too thinly).
//
// A point's group depends only on its input (a range of global ids) and its own
// attribute value, never on which part of a cloud holds it.
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "lucent/core/PointCloud.h"
#include "lucent/core/Result.h"

namespace lucent::pipelines {

// Target opacity by a per-point integer attribute (LAS classification, a generated
// scene's part): points whose value is listed take its target, 0 leaving them out of
// every subset; the others keep the opacity of their input.
struct OpacityByAttribute {
    std::string attribute;                   // as in PointCloud::attributes; "class" names "classification"
    std::map<std::int64_t, double> opacity;  // value -> target in [0, 1)
    bool operator==(const OpacityByAttribute&) const = default;
};

// "class=2:0.8,6:0" (the token of --opacity-by) and back, so that the equivalent command
// gives the same request. Errors name the field: "opacity_by: ...".
Result<OpacityByAttribute> ParseOpacityBy(std::string_view text);
std::string FormatOpacityBy(const OpacityByAttribute& by);

// Targets in [0, 1) and a non-empty attribute name.
Result<void> ValidateOpacityBy(const OpacityByAttribute& by);

// The integer attribute `name` names ("class" also finds "classification"); errors name
// the field opacity_by and list the attributes there are.
Result<const Attribute*> FindOpacityAttribute(const PointCloud& cloud, std::string_view name);

// The distinct values of an integer attribute with their point counts, ascending (the
// viewer's table of sliders).
std::vector<std::pair<std::int64_t, std::size_t>> CountAttributeValues(const Attribute& attribute);

struct OpacityGroups {
    std::vector<std::optional<double>> target;  // per group, ascending: unset (natural density) first, 0 hides
    std::vector<std::size_t> points;            // per group, each > 0
    std::vector<std::uint16_t> groupOfPoint;    // per point; empty when there is a single group
};

// Groups the points of `cloud` by target. Input k holds the points before inputEnds[k]
// and from inputEnds[k - 1] on (empty: one input) and has target inputTarget[k] (unset:
// natural density); `by` (may be null) overrides the targets of its listed values.
Result<OpacityGroups> GroupPointsByOpacity(const PointCloud& cloud, std::span<const std::size_t> inputEnds,
                                           std::span<const std::optional<double>> inputTarget,
                                           const OpacityByAttribute* by);

}  // namespace lucent::pipelines
