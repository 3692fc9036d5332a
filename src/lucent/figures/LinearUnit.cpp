#include "lucent/figures/LinearUnit.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <string_view>
#include <vector>

namespace lucent::figures {
namespace {

LinearUnit Named(std::string name, double metres) {
    LinearUnit u;
    std::string lower = name;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    u.name = std::move(name);
    u.metres = metres;
    u.fromCrs = true;
    if (std::abs(metres - 1) < 1e-12) u.symbol = "m";
    else if (lower.find("us") != std::string::npos && lower.find("f") != std::string::npos) u.symbol = "ft (US)";
    else if (std::abs(metres - 0.3048) < 1e-9) u.symbol = "ft";
    else if (std::abs(metres - 0.01) < 1e-12) u.symbol = "cm";
    else if (std::abs(metres - 0.001) < 1e-12) u.symbol = "mm";
    else u.symbol = u.name;
    return u;
}

// The first UNIT["name", factor] or LENGTHUNIT[...] directly inside a PROJCS / PROJCRS
// node (or an AXIS of one): the projected CRS's own unit, not its geographic base's
// degrees nor a compound CRS's vertical unit.
std::optional<LinearUnit> WktUnit(std::string_view wkt) {
    std::vector<std::string> stack;  // node keywords from the outside in
    std::string word;
    bool inString = false;
    for (std::size_t i = 0; i < wkt.size(); ++i) {
        const char c = wkt[i];
        if (inString) {
            if (c == '"') inString = false;
            continue;
        }
        if (c == '"') {
            inString = true;
        } else if (std::isalnum((unsigned char)c) || c == '_') {
            word += char(std::toupper((unsigned char)c));
            continue;
        } else if (c == '[' || c == '(') {
            const bool unit = word == "UNIT" || word == "LENGTHUNIT";
            const auto parentIs = [&](std::string_view k) { return !stack.empty() && stack.back() == k; };
            const bool projected = parentIs("PROJCS") || parentIs("PROJCRS") ||
                                   (parentIs("AXIS") && stack.size() >= 2 &&
                                    (stack[stack.size() - 2] == "PROJCRS" || stack[stack.size() - 2] == "PROJCS"));
            if (unit && projected) {
                // UNIT["name", factor, ...]
                const std::size_t q0 = wkt.find('"', i), q1 = q0 == std::string_view::npos ? q0 : wkt.find('"', q0 + 1);
                if (q1 == std::string_view::npos) return std::nullopt;
                const std::size_t comma = wkt.find(',', q1);
                if (comma == std::string_view::npos) return std::nullopt;
                const std::string number(wkt.substr(comma + 1, 40));
                char* end = nullptr;
                const double metres = std::strtod(number.c_str(), &end);
                if (end == number.c_str() || !(metres > 0) || !std::isfinite(metres)) return std::nullopt;
                return Named(std::string(wkt.substr(q0 + 1, q1 - q0 - 1)), metres);
            }
            stack.push_back(word);
        } else if (c == ']' || c == ')') {
            if (!stack.empty()) stack.pop_back();
        }
        word.clear();
    }
    return std::nullopt;
}

std::optional<LinearUnit> GeoKeyUnit(const std::vector<std::uint16_t>& keys) {
    if (keys.size() < 4) return std::nullopt;
    const std::size_t count = std::min<std::size_t>(keys[3], (keys.size() - 4) / 4);
    for (std::size_t k = 0; k < count; ++k) {
        const std::uint16_t* e = &keys[4 + 4 * k];  // id, location, count, value
        if (e[0] != 3076 || e[1] != 0) continue;
        switch (e[3]) {
            case 9001: return Named("metre", 1);
            case 9002: return Named("foot", 0.3048);
            case 9003: return Named("US survey foot", 1200.0 / 3937.0);
            default: return std::nullopt;
        }
    }
    return std::nullopt;
}

}  // namespace

LinearUnit LinearUnitOf(const CoordinateSystem& crs) {
    if (auto u = WktUnit(crs.wkt)) return *u;
    if (auto u = GeoKeyUnit(crs.geoKeys)) return *u;
    return LinearUnit{};
}

}  // namespace lucent::figures
