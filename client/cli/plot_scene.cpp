#include "client/cli/plot_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "client/cli/svg_writer.hpp"

namespace rhizo::cli {

namespace {

constexpr const char* kOrderColour[] = {"#8c510a", "#1b7837", "#2166ac", "#b2182b", "#762a83"};
constexpr double kArea = 560.0;  ///< longest side of the drawn box [px]

/// The box's vertical plane (axis 0, last axis) mapped to scale into the page.
struct Scene {
    double lo[2], hi[2];  ///< [m]
    double scale = 1.0;   ///< px per m
    double x0 = 90.0, y0 = 50.0;
    double px(double x) const { return x0 + (x - lo[0]) * scale; }
    double py(double y) const { return y0 + (hi[1] - y) * scale; }
    double width() const { return (hi[0] - lo[0]) * scale; }
    double height() const { return (hi[1] - lo[1]) * scale; }
};

Scene sceneOf(double lx, double ly, double hx, double hy) {
    Scene s{{lx, ly}, {hx, hy}};
    if (!(hx > lx)) s.hi[0] = lx + 1e-3;
    if (!(hy > ly)) s.hi[1] = ly + 1e-3;
    s.scale = kArea / std::max(s.hi[0] - s.lo[0], s.hi[1] - s.lo[1]);
    return s;
}

/// The scene of the state's walls' box, or of the roots' extent when there is no state.
Scene sceneFor(const v1::GetTrajectoryResponse& roots, const StateData* state) {
    if (state && state->header.box_lo_m_size() >= 2) {
        const auto& h = state->header;
        const int up = h.box_lo_m_size() - 1;
        return sceneOf(h.box_lo_m(0), h.box_lo_m(up), h.box_hi_m(0), h.box_hi_m(up));
    }
    double lx = std::numeric_limits<double>::infinity(), ly = lx, hx = -lx, hy = -lx;
    for (const auto& r : roots.roots()) {
        for (const auto& n : r.nodes()) {
            const double up = n.z_m() != 0.0 ? n.z_m() : n.y_m();
            lx = std::min(lx, n.x_m() - n.radius_m());
            hx = std::max(hx, n.x_m() + n.radius_m());
            ly = std::min(ly, up - n.radius_m());
            hy = std::max(hy, up + n.radius_m());
        }
    }
    return std::isfinite(lx) ? sceneOf(lx, ly, hx, hy) : sceneOf(0, 0, 1e-3, 1e-3);
}

void drawFrame(SvgWriter& svg, const Scene& s, const std::string& title, int dimension) {
    svg.text(s.x0 + s.width() / 2, 28, title, "title", "middle", 15);
    svg.rect(s.x0, s.y0, s.width(), s.height(), "none", "#222222", "box");
    svg.beginGroup("axis x-axis");
    for (double t : niceTicks(s.lo[0], s.hi[0])) {
        svg.line(s.px(t), s.y0 + s.height(), s.px(t), s.y0 + s.height() + 5, "#444", 1.0);
        svg.text(s.px(t), s.y0 + s.height() + 18, shortNumber(t), "tick", "middle", 11);
    }
    svg.text(s.x0 + s.width() / 2, s.y0 + s.height() + 38, "x [m]", "axis-label", "middle", 13);
    svg.endGroup();
    svg.beginGroup("axis y-axis");
    for (double t : niceTicks(s.lo[1], s.hi[1])) {
        svg.line(s.x0 - 5, s.py(t), s.x0, s.py(t), "#444", 1.0);
        svg.text(s.x0 - 8, s.py(t) + 4, shortNumber(t), "tick", "end", 11);
    }
    svg.text(s.x0 - 62, s.y0 + s.height() / 2, dimension == 3 ? "z [m]" : "y [m]", "axis-label",
             "middle", 13, -90.0);
    svg.endGroup();
}

/// Up coordinate of node n: z in 3D, y in 2D (the trajectory's z is 0 in 2D).
double upOf(const v1::TrajectoryNode& n, int dimension) {
    return dimension == 3 ? n.z_m() : n.y_m();
}

int dimensionOf(const v1::GetTrajectoryResponse& roots, const StateData* state) {
    if (state) return state->dimension();
    for (const auto& r : roots.roots()) {
        for (const auto& n : r.nodes()) {
            if (n.z_m() != 0.0) return 3;
        }
    }
    return 2;
}

void drawRoots(SvgWriter& svg, const Scene& s, const v1::GetTrajectoryResponse& roots,
               int dimension) {
    svg.beginGroup("roots", {{"roots", std::to_string(roots.roots_size())}});
    for (const auto& r : roots.roots()) {
        std::vector<std::pair<double, double>> pts;
        double radius = 0.0;
        for (const auto& n : r.nodes()) {
            pts.emplace_back(s.px(n.x_m()), s.py(upOf(n, dimension)));
            radius = std::max(radius, n.radius_m());
        }
        const char* colour = kOrderColour[std::clamp(r.order(), 0, 4)];
        svg.beginGroup(
            "root-" + std::to_string(r.root()),
            {{"order", std::to_string(r.order())}, {"nodes", std::to_string(r.nodes_size())}});
        svg.polyline(pts, colour, std::max(1.5, 2.0 * radius * s.scale), "root");
        svg.endGroup();
    }
    svg.endGroup();
}

void drawOrderLegend(SvgWriter& svg, const Scene& s, const v1::GetTrajectoryResponse& roots) {
    std::set<int> orders;
    for (const auto& r : roots.roots()) orders.insert(std::clamp(r.order(), 0, 4));
    double y = s.y0 + 10;
    svg.beginGroup("legend");
    for (int o : orders) {
        svg.line(s.x0 + s.width() + 20, y, s.x0 + s.width() + 40, y, kOrderColour[o], 4.0);
        svg.text(s.x0 + s.width() + 46, y + 4, o == 0 ? "primary" : "order " + std::to_string(o),
                 "legend", "start", 11);
        y += 18;
    }
    svg.endGroup();
}

/// The plane y = centre [m] a 3D state is cut by: through the roots' mean y, else the box's
/// middle.
double sectionOf(const StateData& st, const v1::GetTrajectoryResponse& roots) {
    double sum = 0.0;
    int n = 0;
    for (const auto& r : roots.roots()) {
        for (const auto& node : r.nodes()) {
            sum += node.y_m();
            ++n;
        }
    }
    if (n > 0) return sum / n;
    const auto& h = st.header;
    return h.box_lo_m_size() == 3 ? 0.5 * (h.box_lo_m(1) + h.box_hi_m(1)) : 0.0;
}

/// The grains, filled by `fill(k)`: in 2D every disk; in 3D the section of every sphere the
/// plane y = `section` cuts, as a disk of the section's radius.
template <class Fill>
void drawGrains(SvgWriter& svg, const Scene& s, const StateData& st, double section,
                const Fill& fill) {
    const auto d = static_cast<std::size_t>(st.dimension());
    std::vector<std::pair<std::size_t, double>> drawn;  // grain, radius in the plane [m]
    for (std::size_t k = 0; k < st.grains(); ++k) {
        const double r = st.radius[k];
        const double off = d == 3 ? st.position[k * d + 1] - section : 0.0;
        if (std::abs(off) < r) drawn.emplace_back(k, std::sqrt(r * r - off * off));
    }
    svg.beginGroup("grains", {{"points", std::to_string(drawn.size())}});
    for (const auto& [k, r] : drawn) {
        const double x = st.position[k * d], up = st.position[k * d + d - 1];
        svg.circle(s.px(x), s.py(up), std::max(0.4, r * s.scale), fill(k), "grain");
    }
    svg.endGroup();
}

void drawColorbar(SvgWriter& svg, const Scene& s, double maxU) {
    const double x = s.x0 + s.width() + 30, y = s.y0, h = s.height(), w = 16;
    svg.beginGroup("colorbar", {{"max", shortNumber(maxU)}});
    constexpr int kSteps = 32;
    for (int k = 0; k < kSteps; ++k) {
        const double t = (k + 0.5) / kSteps;
        svg.rect(x, y + h * (1.0 - (k + 1.0) / kSteps), w, h / kSteps + 0.5, viridis(t));
    }
    svg.rect(x, y, w, h, "none", "#222222");
    for (double t : niceTicks(0.0, maxU, 4)) {
        const double ty = y + h * (1.0 - t / maxU);
        svg.line(x + w, ty, x + w + 4, ty, "#222", 1.0);
        svg.text(x + w + 7, ty + 4, shortNumber(t), "tick", "start", 10);
    }
    svg.text(x + w + 70, y + h / 2, "|displacement| [m]", "axis-label", "middle", 13, -90.0);
    svg.endGroup();
}

}  // namespace

std::string rootSystemSvg(const v1::GetTrajectoryResponse& roots, const StateData* state,
                          const std::string& title) {
    const Scene s = sceneFor(roots, state);
    const int dimension = dimensionOf(roots, state);
    SvgWriter svg(s.x0 + s.width() + 160, s.y0 + s.height() + 60);
    drawFrame(svg, s, title, dimension);
    if (state) {
        drawGrains(svg, s, *state, sectionOf(*state, roots),
                   [](std::size_t) { return std::string("#e3e3e3"); });
    }
    drawRoots(svg, s, roots, dimension);
    drawOrderLegend(svg, s, roots);
    return svg.finish();
}

std::string displacementSvg(const StateData& state, const v1::GetTrajectoryResponse& roots,
                            const std::string& title) {
    const Scene s = sceneFor(roots, &state);
    double maxU = 0.0;
    for (std::size_t k = 0; k < state.grains(); ++k) {
        maxU = std::max(maxU, state.displacementNorm(k));
    }
    if (!(maxU > 0.0)) maxU = 1e-9;  // an undisplaced state: one colour, a bar still labelled
    SvgWriter svg(s.x0 + s.width() + 160, s.y0 + s.height() + 60);
    drawFrame(svg, s, title, state.dimension());
    drawGrains(svg, s, state, sectionOf(state, roots),
               [&](std::size_t k) { return viridis(state.displacementNorm(k) / maxU); });
    drawRoots(svg, s, roots, state.dimension());
    drawColorbar(svg, s, maxU);
    return svg.finish();
}

}  // namespace rhizo::cli
