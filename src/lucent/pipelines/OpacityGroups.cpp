#include "lucent/pipelines/OpacityGroups.h"

#include <algorithm>
#include <charconv>
#include <limits>

#include <fmt/core.h>

#include "lucent/core/Check.h"

namespace lucent::pipelines {
namespace {

constexpr std::string_view kSyntax = "expected ATTR=VALUE:OPACITY,... such as class=2:0.8,6:0";

template <class T>
bool ParseWhole(std::string_view text, T& value) {
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    return ec == std::errc() && ptr == end;
}

// The attribute's values as int64, by type, without a per-point type check.
template <class F>
void VisitIntegerValues(const Attribute& a, F&& visit) {
    std::visit([&](const auto& values) { visit(std::span(values)); }, a.values);
}

}  // namespace

Result<OpacityByAttribute> ParseOpacityBy(std::string_view text) {
    const std::size_t equals = text.find('=');
    if (equals == std::string_view::npos || equals == 0 || equals + 1 == text.size())
        return Fail(fmt::format("opacity_by: {}, got '{}'", kSyntax, text));
    OpacityByAttribute by;
    by.attribute = std::string(text.substr(0, equals));
    std::string_view rest = text.substr(equals + 1);
    while (true) {
        const std::size_t comma = rest.find(',');
        const std::string_view entry = rest.substr(0, comma);
        const std::size_t colon = entry.find(':');
        if (colon == std::string_view::npos)
            return Fail(fmt::format("opacity_by: expected VALUE:OPACITY, got '{}' in '{}'", entry, text));
        std::int64_t value = 0;
        double opacity = 0;
        if (!ParseWhole(entry.substr(0, colon), value))
            return Fail(fmt::format("opacity_by: value '{}' is not an integer, in '{}'", entry.substr(0, colon), text));
        if (!ParseWhole(entry.substr(colon + 1), opacity))
            return Fail(fmt::format("opacity_by: opacity '{}' of value {} is not a number", entry.substr(colon + 1), value));
        if (!by.opacity.emplace(value, opacity).second)
            return Fail(fmt::format("opacity_by: value {} is given twice", value));
        if (comma == std::string_view::npos) break;
        rest = rest.substr(comma + 1);
    }
    LUCENT_TRY(ValidateOpacityBy(by));
    return by;
}

std::string FormatOpacityBy(const OpacityByAttribute& by) {
    std::string text = by.attribute + "=";
    for (const auto& [value, opacity] : by.opacity)
        text += fmt::format("{}{}:{}", text.back() == '=' ? "" : ",", value, opacity);
    return text;
}

Result<void> ValidateOpacityBy(const OpacityByAttribute& by) {
    if (by.attribute.empty()) return Fail("opacity_by: no attribute named");
    if (by.opacity.empty()) return Fail(fmt::format("opacity_by: no VALUE:OPACITY given for '{}'", by.attribute));
    for (const auto& [value, opacity] : by.opacity)
        if (!(opacity >= 0 && opacity < 1))
            return Fail(fmt::format("opacity_by: opacity of value {} must lie in [0, 1) (0 hides), got {}", value, opacity));
    return {};
}

Result<const Attribute*> FindOpacityAttribute(const PointCloud& cloud, std::string_view name) {
    const Attribute* a = cloud.FindAttribute(name);
    if (!a && name == "class") a = cloud.FindAttribute("classification");
    if (!a) {
        std::string present;
        for (const auto& each : cloud.attributes) present += (present.empty() ? "" : ", ") + each.name;
        return Fail(fmt::format("opacity_by: no attribute '{}' in the cloud (it has: {})", name,
                                present.empty() ? "none" : present));
    }
    if (IsFloatingPoint(a->Type()))
        return Fail(fmt::format("opacity_by: attribute '{}' holds {} values, not integer classes", a->name, Name(a->Type())));
    return a;
}

std::vector<std::pair<std::int64_t, std::size_t>> CountAttributeValues(const Attribute& attribute) {
    std::map<std::int64_t, std::size_t> counts;
    VisitIntegerValues(attribute, [&](auto values) {
        for (const auto v : values) ++counts[std::int64_t(v)];
    });
    return {counts.begin(), counts.end()};
}

Result<OpacityGroups> GroupPointsByOpacity(const PointCloud& cloud, std::span<const std::size_t> inputEnds,
                                           std::span<const std::optional<double>> inputTarget,
                                           const OpacityByAttribute* by) {
    const std::size_t n = cloud.Size();
    const std::size_t inputs = std::max<std::size_t>(inputEnds.size(), 1);
    LUCENT_CHECK(inputTarget.size() == inputs);
    LUCENT_CHECK(inputEnds.empty() || inputEnds.back() == n);
    const Attribute* attribute = nullptr;
    if (by) {
        auto found = FindOpacityAttribute(cloud, by->attribute);
        if (!found) return Fail(found.error());
        attribute = *found;
    }
    // Cells: (input, listed value or none). Each cell's target, and the groups: the
    // distinct targets, ascending with unset first (std::optional's order).
    const std::size_t listed = by ? by->opacity.size() : 0;
    const std::size_t cellsPerInput = listed + 1;  // the last: values not listed
    std::vector<std::optional<double>> cellTarget(inputs * cellsPerInput);
    for (std::size_t k = 0; k < inputs; ++k) {
        std::size_t c = k * cellsPerInput;
        if (by)
            for (const auto& entry : by->opacity) cellTarget[c++] = entry.second;
        cellTarget[c] = inputTarget[k];
    }
    std::vector<std::optional<double>> targets = cellTarget;
    std::sort(targets.begin(), targets.end());
    targets.erase(std::unique(targets.begin(), targets.end()), targets.end());
    if (targets.size() > std::numeric_limits<std::uint16_t>::max())
        return Fail(fmt::format("opacity_by: {} distinct targets, at most 65535", targets.size()));
    std::vector<std::uint16_t> groupOfCell(cellTarget.size());
    for (std::size_t c = 0; c < cellTarget.size(); ++c)
        groupOfCell[c] = std::uint16_t(std::lower_bound(targets.begin(), targets.end(), cellTarget[c]) - targets.begin());

    OpacityGroups groups;
    if (targets.size() == 1) {  // one target for every point: no per-point pass
        groups.target = targets;
        groups.points = {n};
        return groups;
    }
    std::vector<std::uint16_t> groupOfPoint(n);
    const std::vector<std::int64_t> listedValues = [&] {
        std::vector<std::int64_t> v;
        if (by)
            for (const auto& entry : by->opacity) v.push_back(entry.first);
        return v;
    }();
    for (std::size_t k = 0; k < inputs; ++k) {
        const std::size_t begin = k == 0 ? 0 : inputEnds[k - 1], end = inputEnds.empty() ? n : inputEnds[k];
        const std::uint16_t* cellGroup = groupOfCell.data() + k * cellsPerInput;
        if (!attribute) {
            std::fill(groupOfPoint.begin() + std::ptrdiff_t(begin), groupOfPoint.begin() + std::ptrdiff_t(end), cellGroup[0]);
            continue;
        }
        VisitIntegerValues(*attribute, [&](auto values) {
            for (std::size_t i = begin; i < end; ++i) {
                const auto v = std::int64_t(values[i]);
                const auto at = std::lower_bound(listedValues.begin(), listedValues.end(), v);
                const std::size_t cell = at != listedValues.end() && *at == v ? std::size_t(at - listedValues.begin()) : listed;
                groupOfPoint[i] = cellGroup[cell];
            }
        });
    }
    // Only the groups that hold points, renumbered in the same order.
    std::vector<std::size_t> count(targets.size(), 0);
    for (const std::uint16_t g : groupOfPoint) ++count[g];
    std::vector<std::uint16_t> renumbered(targets.size(), 0);
    for (std::size_t g = 0; g < targets.size(); ++g) {
        if (!count[g]) continue;
        renumbered[g] = std::uint16_t(groups.target.size());
        groups.target.push_back(targets[g]);
        groups.points.push_back(count[g]);
    }
    if (groups.target.size() > 1) {
        for (std::uint16_t& g : groupOfPoint) g = renumbered[g];
        groups.groupOfPoint = std::move(groupOfPoint);
    }
    return groups;
}

}  // namespace lucent::pipelines
