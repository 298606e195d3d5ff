#include "client/cli/plot_chart.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rhizo::cli {

namespace {

constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};

struct Range {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    void add(double v) {
        if (!std::isfinite(v)) return;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    /// Widened to a non-empty range with a little margin.
    Range padded() const {
        Range r = *this;
        if (!std::isfinite(r.lo)) return {0.0, 1.0};
        if (r.hi - r.lo <= 1e-12 * std::max(1.0, std::abs(r.hi))) {
            const double d = r.lo == 0.0 ? 1.0 : 0.1 * std::abs(r.lo);
            return {r.lo - d, r.hi + d};
        }
        const double m = 0.04 * (r.hi - r.lo);
        return {r.lo - m, r.hi + m};
    }
};

/// Data → pixel mapping of one panel's plot area.
struct Frame {
    double x0, y0, w, h;
    Range xr, yr;
    double px(double x) const { return x0 + (x - xr.lo) / (xr.hi - xr.lo) * w; }
    double py(double y) const { return y0 + h - (y - yr.lo) / (yr.hi - yr.lo) * h; }
};

Frame frameOf(const ChartPanel& panel, double x, double y, double w, double h) {
    Range xr, yr;
    for (const auto& s : panel.series) {
        for (std::size_t k = 0; k < s.points.size(); ++k) {
            xr.add(s.points[k].first);
            const double e = k < s.errors.size() ? s.errors[k] : 0.0;
            yr.add(s.points[k].second - e);
            yr.add(s.points[k].second + e);
        }
    }
    return {x + 80.0, y + 36.0, w - 110.0, h - 86.0, xr.padded(), yr.padded()};
}

void drawAxes(SvgWriter& svg, const Frame& f, const ChartPanel& panel) {
    svg.rect(f.x0, f.y0, f.w, f.h, "none", "#444444", "plot-area");
    svg.beginGroup("axis x-axis");
    for (double t : niceTicks(f.xr.lo, f.xr.hi)) {
        svg.line(f.px(t), f.y0 + f.h, f.px(t), f.y0 + f.h + 5, "#444444", 1.0, "tick-mark");
        svg.text(f.px(t), f.y0 + f.h + 18, shortNumber(t), "tick", "middle", 11);
    }
    svg.text(f.x0 + f.w / 2, f.y0 + f.h + 38, panel.xLabel, "axis-label", "middle", 13);
    svg.endGroup();
    svg.beginGroup("axis y-axis");
    for (double t : niceTicks(f.yr.lo, f.yr.hi)) {
        svg.line(f.x0 - 5, f.py(t), f.x0, f.py(t), "#444444", 1.0, "tick-mark");
        svg.text(f.x0 - 8, f.py(t) + 4, shortNumber(t), "tick", "end", 11);
    }
    svg.text(f.x0 - 62, f.y0 + f.h / 2, panel.yLabel, "axis-label", "middle", 13, -90.0);
    svg.endGroup();
}

void drawSeries(SvgWriter& svg, const Frame& f, const ChartSeries& s, const char* colour) {
    svg.beginGroup("series", {{"name", s.name}, {"points", std::to_string(s.points.size())}});
    std::vector<std::pair<double, double>> px;
    for (const auto& [x, y] : s.points) px.emplace_back(f.px(x), f.py(y));
    svg.polyline(px, colour, 1.8, "curve");
    if (s.markers) {
        for (std::size_t k = 0; k < s.points.size(); ++k) {
            const double e = k < s.errors.size() ? s.errors[k] : 0.0;
            const double x = px[k].first;
            svg.line(x, f.py(s.points[k].second - e), x, f.py(s.points[k].second + e), colour, 1.2,
                     "error-bar");
            svg.circle(x, px[k].second, 3.5, colour, "point");
        }
    }
    svg.endGroup();
}

}  // namespace

std::string axisLabel(const std::string& name, const std::string& unit) {
    std::string n = name;
    std::replace(n.begin(), n.end(), '_', ' ');
    if (unit.empty()) return n;
    return n + " [" + (unit == "1" ? "-" : unit) + "]";
}

void drawChart(SvgWriter& svg, const ChartPanel& panel, double x, double y, double w, double h) {
    const Frame f = frameOf(panel, x, y, w, h);
    svg.beginGroup("chart", {{"title", panel.title}});
    svg.text(x + w / 2, y + 22, panel.title, "title", "middle", 15);
    drawAxes(svg, f, panel);
    for (std::size_t k = 0; k < panel.series.size(); ++k) {
        const char* colour = kPalette[k % std::size(kPalette)];
        drawSeries(svg, f, panel.series[k], colour);
        if (panel.series.size() > 1) {
            const double ly = f.y0 + 14 + 16.0 * static_cast<double>(k);
            svg.line(f.x0 + f.w - 150, ly - 4, f.x0 + f.w - 130, ly - 4, colour, 2.0, "legend");
            svg.text(f.x0 + f.w - 125, ly, panel.series[k].name, "legend", "start", 11);
        }
    }
    svg.endGroup();
}

std::string chartsSvg(const std::vector<ChartPanel>& panels) {
    constexpr double kWidth = 720.0, kPanel = 420.0;
    SvgWriter svg(kWidth, kPanel * static_cast<double>(std::max<std::size_t>(1, panels.size())));
    for (std::size_t k = 0; k < panels.size(); ++k) {
        drawChart(svg, panels[k], 0.0, kPanel * static_cast<double>(k), kWidth, kPanel);
    }
    return svg.finish();
}

}  // namespace rhizo::cli
