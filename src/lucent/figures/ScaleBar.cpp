#include "lucent/figures/ScaleBar.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <cairo.h>
#include <fmt/core.h>

namespace lucent::figures {

ScaleBarLength ChooseScaleBar(double worldPerPixel, double maxPixels, const LinearUnit& unit) {
    ScaleBarLength best;
    const double maxUnits = maxPixels * worldPerPixel;
    double decade = std::pow(10.0, std::floor(std::log10(maxUnits)));
    for (const double step : {5.0, 2.0, 1.0}) {
        if (step * decade <= maxUnits * (1 + 1e-12)) {
            best.units = step * decade;
            best.segments = step == 2.0 ? 4 : 5;
            break;
        }
    }
    best.pixels = best.units / worldPerPixel;
    best.label = fmt::format("{:.6g} {}", best.units, unit.symbol);
    return best;
}

namespace {

struct CairoFree {
    void operator()(cairo_t* c) const { cairo_destroy(c); }
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};

// Draws `text` with its baseline's start at (x, y), ink over a halo.
void Label(cairo_t* cr, const std::string& text, double x, double y, double halo, const Eigen::Vector3d& ink,
           const Eigen::Vector3d& back) {
    cairo_move_to(cr, x, y);
    cairo_text_path(cr, text.c_str());
    cairo_set_source_rgb(cr, back.x(), back.y(), back.z());
    cairo_set_line_width(cr, halo);
    cairo_stroke_preserve(cr);
    cairo_set_source_rgb(cr, ink.x(), ink.y(), ink.z());
    cairo_fill(cr);
}

double TextWidth(cairo_t* cr, const std::string& text) {
    cairo_text_extents_t e;
    cairo_text_extents(cr, text.c_str(), &e);
    return e.x_advance;
}

}  // namespace

void DrawScaleBar(ImageRGB& image, const MapScale& scale, const std::optional<Eigen::Vector2d>& north,
                  const Eigen::Vector3f& background) {
    DrawScaleBar(image, 0, 0, image.width, image.height, scale, north, background);
}

void DrawScaleBar(ImageRGB& image, int windowX, int windowY, int w, int h, const MapScale& scale,
                  const std::optional<Eigen::Vector2d>& north, const Eigen::Vector3f& background) {
    std::unique_ptr<cairo_surface_t, CairoFree> surface(
        cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width, image.height));
    std::unique_ptr<cairo_t, CairoFree> cr(cairo_create(surface.get()));
    cairo_t* c = cr.get();
    cairo_translate(c, -windowX, -windowY);  // whole pixels: the same coverage per pixel
    const double lum = 0.2126 * background.x() + 0.7152 * background.y() + 0.0722 * background.z();
    const Eigen::Vector3d ink = lum < 0.5 ? Eigen::Vector3d(1, 1, 1) : Eigen::Vector3d(0, 0, 0);
    const Eigen::Vector3d back = Eigen::Vector3d::Ones() - ink;
    const double font = std::clamp(std::min(w, h) / 40.0, 10.0, 96.0);
    const double margin = font, barHeight = 0.5 * font, halo = std::max(1.0, font / 6);
    cairo_select_font_face(c, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(c, font);

    const ScaleBarLength bar = ChooseScaleBar(scale.worldPerPixel, std::max(1.0, 0.25 * w), scale.unit);
    const double x0 = margin, y1 = h - margin, y0 = y1 - barHeight;
    // The segments alternating ink and background, then an ink outline one pixel wide
    // around the whole bar so the background-coloured segments show.
    const double segment = bar.pixels / bar.segments;
    for (int k = 0; k < bar.segments; ++k) {
        const Eigen::Vector3d& fill = k % 2 == 0 ? ink : back;
        cairo_set_source_rgb(c, fill.x(), fill.y(), fill.z());
        cairo_rectangle(c, x0 + k * segment, y0, segment, barHeight);
        cairo_fill(c);
    }
    cairo_set_line_width(c, 1);
    cairo_set_source_rgb(c, ink.x(), ink.y(), ink.z());
    cairo_rectangle(c, x0 - 0.5, y0 - 0.5, bar.pixels + 1, barHeight + 1);  // on pixel centres: crisp
    cairo_stroke(c);
    const double textY = y0 - 0.4 * font;
    Label(c, "0", x0 - 0.5 * TextWidth(c, "0"), textY, halo, ink, back);
    Label(c, bar.label, x0 + bar.pixels - 0.5 * TextWidth(c, bar.label), textY, halo, ink, back);
    if (scale.denominator)
        Label(c, fmt::format("1:{:.6g}", *scale.denominator), x0, textY - 1.3 * font, halo, ink, back);

    if (north) {
        // An arrow from the centre of a circle of radius r toward north, "N" beyond its tip.
        const double r = 1.6 * font, cx = w - margin - r, cy = margin + 1.6 * font + r;
        const Eigen::Vector2d d = north->normalized(), n(-d.y(), d.x());
        const Eigen::Vector2d tip = Eigen::Vector2d(cx, cy) + r * d, tail = Eigen::Vector2d(cx, cy) - r * d;
        const Eigen::Vector2d left = tail + 0.45 * r * n - 0.2 * r * d, right = tail - 0.45 * r * n - 0.2 * r * d;
        cairo_move_to(c, tip.x(), tip.y());
        cairo_line_to(c, left.x(), left.y());
        cairo_line_to(c, cx, cy);
        cairo_line_to(c, right.x(), right.y());
        cairo_close_path(c);
        cairo_set_source_rgb(c, back.x(), back.y(), back.z());
        cairo_set_line_width(c, halo);
        cairo_stroke_preserve(c);
        cairo_set_source_rgb(c, ink.x(), ink.y(), ink.z());
        cairo_fill(c);
        const Eigen::Vector2d at = Eigen::Vector2d(cx, cy) + (r + 0.9 * font) * d;
        Label(c, "N", at.x() - 0.5 * TextWidth(c, "N"), at.y() + 0.5 * font * 0.72, halo, ink, back);
    }

    // Over the linear image: out = image * (1 - alpha) + premultiplied colour.
    cairo_surface_flush(surface.get());
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    for (int y = 0; y < image.height; ++y) {
        const auto* row = reinterpret_cast<const std::uint32_t*>(data + std::ptrdiff_t(y) * stride);
        for (int x = 0; x < image.width; ++x) {
            const std::uint32_t p = row[x];
            const float a = float(p >> 24) / 255.f;
            if (a == 0.f) continue;
            float* px = &image.rgb[(std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * 3];
            const float premultiplied[3] = {float((p >> 16) & 255) / 255.f, float((p >> 8) & 255) / 255.f,
                                            float(p & 255) / 255.f};
            for (int ch = 0; ch < 3; ++ch) px[ch] = px[ch] * (1 - a) + premultiplied[ch];
        }
    }
}

}  // namespace lucent::figures
