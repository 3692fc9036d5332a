#include "lucent/shading/Shading.h"

#include <charconv>

#include <fmt/core.h>

namespace lucent::shading {

Result<std::string> ValidateCoefficients(float kd, float ka) {
    if (!(kd >= 0.f && kd <= 1.f)) return Fail(fmt::format("kd: must lie in [0, 1], got {}", kd));
    if (!(ka >= 0.f && ka <= 1.f)) return Fail(fmt::format("ka: must lie in [0, 1], got {}", ka));
    if (kd + ka > 1.f)
        return fmt::format("kd + ka = {} > 1: K saturates at 1 where L.n is large (Eq. 3 would clip per channel instead)",
                           kd + ka);
    return std::string();
}

Result<Eigen::Vector3f> ParseColour(std::string_view text) {
    if (text == "black") return Eigen::Vector3f(0, 0, 0);
    if (text == "white") return Eigen::Vector3f(1, 1, 1);
    if (text.size() == 7 && text[0] == '#') {
        Eigen::Vector3f c;
        for (int i = 0; i < 3; ++i) {
            unsigned value = 0;
            const char* begin = text.data() + 1 + 2 * i;
            auto [end, ec] = std::from_chars(begin, begin + 2, value, 16);
            if (ec != std::errc() || end != begin + 2) return Fail(fmt::format("bg: bad hex colour '{}'", text));
            c[i] = float(value) / 255.f;
        }
        return c;
    }
    Eigen::Vector3f c;
    std::string_view rest = text;
    for (int i = 0; i < 3; ++i) {
        const std::size_t comma = rest.find(',');
        if ((comma == std::string_view::npos) != (i == 2))
            return Fail(fmt::format("bg: expected black, white, #rrggbb or r,g,b, got '{}'", text));
        const std::string_view item = rest.substr(0, comma);
        float value = 0;
        auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), value);
        if (ec != std::errc() || end != item.data() + item.size() || item.empty())
            return Fail(fmt::format("bg: expected black, white, #rrggbb or r,g,b, got '{}'", text));
        if (!(value >= 0.f && value <= 1.f))
            return Fail(fmt::format("bg: components are floats in [0, 1], got {}", value));
        c[i] = value;
        rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
    return c;
}

}  // namespace lucent::shading
